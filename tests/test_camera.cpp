// Camera maths and option parsing.
#include <gtest/gtest.h>

#include "geometry/camera.h"
#include "geometry/error.h"

using namespace ofs;

TEST(Camera, CentrePixelRayIsForward) {
  Camera c = parse_camera("eye=0,0,5 target=0,0,0 up=0,1,0 fov=60");
  Viewport vp{800, 600};
  Ray r = c.ray(vp, {400.0, 300.0});
  EXPECT_NEAR(r.direction.z, -1.0, 1e-15);
  glm::dvec3 p = c.project(vp, {0.0, 1.0, 0.0});
  EXPECT_NEAR(p.x, 400.0, 1e-9);
  EXPECT_LT(p.y, 300.0);  // up in the world is up on screen (smaller y)
  EXPECT_NEAR(p.z, 5.0, 1e-12);
}

TEST(Camera, RayAndProjectAreInverse) {
  Camera c = parse_camera("eye=3,4,5 target=0,0.5,0 up=0,1,0 fov=40");
  Viewport vp{640, 480};
  Ray r = c.ray(vp, {123.25, 400.5});
  glm::dvec3 p = c.project(vp, r.origin + 7.0 * r.direction);
  EXPECT_NEAR(p.x, 123.25, 1e-9);
  EXPECT_NEAR(p.y, 400.5, 1e-9);
}

TEST(Camera, MalformedOptionsAreNamed) {
  EXPECT_THROW(parse_camera("eye=0,0 target=0,0,0 up=0,1,0 fov=60"), Error);
  EXPECT_THROW(parse_camera("eye=0,0,0 target=0,0,0 up=0,1,0 fov=60"), Error);
  EXPECT_THROW(parse_camera("eye=0,0,5 target=0,0,0 up=0,0,1 fov=60"), Error);
  EXPECT_THROW(parse_camera("eye=0,0,5 target=0,0,0 up=0,1,0"), Error);
  EXPECT_THROW(parse_camera("eye=0,0,5 target=0,0,0 up=0,1,0 fov=abc"), Error);
  EXPECT_THROW(parse_size("800"), Error);
  EXPECT_THROW(parse_size("0x600"), Error);
  EXPECT_THROW(parse_size("800x600x"), Error);
  EXPECT_EQ(parse_size("320x240").width, 320);
  try {
    parse_camera("eye=0,0,0 target=0,0,0 up=0,1,0 fov=60");
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "camera: eye equals target");
  }
}
