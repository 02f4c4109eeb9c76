// The view renderer leaves out the faces a solid's other faces hide (render/draw_chunks.h
// SidedDraws, ViewRendererOptions::solid_culling): the same pixels as drawing both faces of an
// open part, on a made open part holding a closed ball and an inside-out box (a cavity's shell)
// over an open sheet, from outside, from inside the ball, with the near plane cutting into it
// and with a section through it; and on the real ToyCar (a 89k-triangle open body of 47 shells,
// 13 of them closed), where it does leave faces out, and on the SheenChair and the milk truck,
// up to pixels where two faces round to one depth.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include "geometry/io/scene_io.h"
#include "geometry/mesh_builders.h"
#include "geometry/mesh_topology.h"
#include "geometry/scene.h"
#include "render/draw_chunks.h"
#include "render/gl_context.h"
#include "render/renderer.h"
#include "render/view_renderer.h"
#include "tests/no_display.h"

using namespace ofs;

namespace {

using ofs::headless::kNoDisplay;

Mesh append(Mesh a, const Mesh& b, const glm::dvec3& shift) {
  const auto base = static_cast<std::uint32_t>(a.vertices.size());
  for (const glm::dvec3& v : b.vertices) a.vertices.push_back(v + shift);
  for (const glm::uvec3& t : b.triangles) a.triangles.push_back(t + glm::uvec3(base));
  return a;
}

// Part 0: an open sheet (y = -1), a closed ball of radius 1 at the origin and an inside-out box
// at x = 3, in one open mesh; part 1: a closed box.
Scene made_scene() {
  std::vector<glm::dvec2> profile;
  for (int k = 0; k <= 24; ++k) {
    const double a = -M_PI / 2 + M_PI * k / 24;
    profile.push_back({k == 0 || k == 24 ? 0.0 : std::cos(a), std::sin(a)});
  }
  Mesh sheet;
  sheet.vertices = {{-6, -1, -6}, {6, -1, -6}, {6, -1, 6}, {-6, -1, 6}};
  sheet.triangles = {{0, 2, 1}, {0, 3, 2}};
  Mesh inside_out = make_box({-0.6, -0.6, -0.6}, {0.6, 0.6, 0.6});
  for (glm::uvec3& t : inside_out.triangles) std::swap(t.y, t.z);
  Mesh open = append(append(sheet, make_lathe(profile, unit_circle(32)), {0, 0, 0}), inside_out, {3, 0, 0});
  Scene s;
  Part a;
  a.name = "open";
  a.mesh = open;
  a.info = compute_mesh_info(a.mesh);
  s.parts.push_back(a);
  Part b;
  b.name = "box";
  b.mesh = make_box({-3.5, -1, -0.5}, {-2.5, 0, 0.5});
  b.info = compute_mesh_info(b.mesh);
  s.parts.push_back(b);
  s.finalize();
  return s;
}

Camera looking(const glm::dvec3& eye, const glm::dvec3& target, double znear = 0.05) {
  Camera c;
  c.eye = eye;
  c.target = target;
  c.up = {0, 1, 0};
  c.fov_deg = 50;
  c.znear = znear;
  c.zfar = 60;
  return c;
}

// Pixels that differ between two images, and of those, the ones whose colours are not of one
// hue (not the same part, shaded from another face of it).
struct Differences {
  std::size_t pixels = 0, other_part = 0;
};

void compare(const ImageRGBA& a, const ImageRGBA& b, Differences& d) {
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const std::uint8_t *p = a.at(x, y), *q = b.at(x, y);
      if (p[0] == q[0] && p[1] == q[1] && p[2] == q[2] && p[3] == q[3]) continue;
      ++d.pixels;
      const glm::dvec3 u(p[0], p[1], p[2]), v(q[0], q[1], q[2]);
      if (!(glm::dot(glm::normalize(u), glm::normalize(v)) > 0.995)) ++d.other_part;
    }
}

// The views of `scene` from each camera (with and without `section`), drawn with and without
// solid culling, compared.
Differences differences(const Scene& scene, const std::vector<Camera>& cameras, const Viewport& vp,
                        const SectionPlane& section) {
  Renderer renderer(scene);
  ViewRendererOptions on, off;
  on.samples = off.samples = 0;
  off.solid_culling = false;
  ViewRenderer with(renderer, scene, on), without(renderer, scene, off);
  Differences d;
  for (const Camera& c : cameras)
    for (bool cut : {false, true}) {
      ViewStyle style;
      style.edges = true;
      if (cut) style.section = section;
      with.draw(0, scene, c, vp, style);
      without.draw(0, scene, c, vp, style);
      compare(with.read(0), without.read(0), d);
    }
  return d;
}

TEST(ViewSolids, AnOpenPartsSolidShellsDrawTheSamePixelsFromEverywhere) {
  ASSERT_TRUE(kNoDisplay);
  GlContext::shared_headless();
  const Scene scene = made_scene();
  ASSERT_EQ(shell_solid_sides(scene.parts[0].mesh, scene.parts[0].info), (std::vector<int>{0, 1, -1}))
      << "the sheet open, the ball a solid, the box inside out";
  std::vector<Camera> cameras;
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 6; ++k) {
    const glm::dvec3 dir = glm::normalize(glm::dvec3(u(rng), 0.2 + 0.5 * (u(rng) + 1.0), u(rng)));
    cameras.push_back(looking(dir * (4.0 + 4.0 * (u(rng) + 1.0)), {u(rng), 0.0, u(rng)}));
  }
  cameras.push_back(looking({0.1, 0.2, 0.3}, {2, 0, -1}));      // inside the ball
  cameras.push_back(looking({0.0, 0.3, 1.4}, {0, 0, 0}, 0.6));  // the near plane cuts into it
  cameras.push_back(looking({3.2, 0.1, 0.2}, {0, 0, 0}));       // inside the inside-out box
  cameras.push_back(looking({3.0, 0.0, 3.0}, {3, 0, 0}, 2.5));  // the near plane cuts into the box
  const SectionPlane through_ball{{1, 0, 0}, 0.3};
  // (Up to a pixel where the ball's far side and its near side round to one depth, at its
  // silhouette: 1 of 640k here.)
  const Differences d0 = differences(scene, cameras, Viewport{200, 160}, through_ball);
  EXPECT_LE(d0.pixels, 4u);
  EXPECT_EQ(d0.other_part, 0u);

  // It does leave faces out: from outside, the ball is drawn with its back faces culled.
  Renderer renderer(scene);
  const Camera c = cameras[0];
  const Viewport vp{200, 160};
  SidedDraws d;
  visible_sided_chunks(*renderer.part_mesh(0).chunks, glm::dmat4(renderer.modelview(c, 0, glm::dvec3(0.0))),
                       glm::dmat4(renderer.projection(c, vp)), c.znear, glm::dvec4(0, 0, 0, 1), d);
  EXPECT_GT(d.cull_back.triangles, 0u);
  EXPECT_GT(d.cull_front.triangles, 0u) << "the inside-out box, its front faces";
}

TEST(ViewSolids, TheToyCarDrawsTheSamePixelsWithFewerFaces) {
  ASSERT_TRUE(kNoDisplay);
  GlContext::shared_headless();
  const Scene car = load_scene(std::string(OFS_SHARED_DIR) + "/data/gltf/ToyCar/glTF/ToyCar.gltf");
  ASSERT_FALSE(car.cameras.empty());
  const Bounds b = car.bounds();
  std::vector<Camera> cameras;
  Camera file = car.cameras[0];
  const double fd = glm::length(file.eye - b.center());
  file.znear = std::max(fd - 2.0 * b.radius(), fd * 1e-3);
  file.zfar = fd + 2.0 * b.radius();
  cameras.push_back(file);
  for (int k = 0; k < 4; ++k) {
    const double a = 2.0 * M_PI * (k + 0.3) / 4;
    const glm::dvec3 eye = b.center() + glm::dvec3(std::cos(a), 0.5, std::sin(a)) * (1.6 * b.radius());
    Camera c = looking(eye, b.center(), 1e-3 * b.radius());
    c.zfar = 5.0 * b.radius();
    cameras.push_back(c);
  }
  // The same pixels but where a solid's face and a face behind it round to one depth (at its
  // silhouette, or flush with another shell): 2 of 2.3M here, each the same part shaded from
  // another of its faces.
  const Differences d0 = differences(car, cameras, Viewport{600, 380}, SectionPlane{{1, 0, 0}, b.center().x});
  EXPECT_LE(d0.pixels, 10u);
  EXPECT_EQ(d0.other_part, 0u);

  const std::size_t body = car.part_index("ToyCar");
  Renderer renderer(car);
  const Viewport vp{600, 380};
  SidedDraws d;
  visible_sided_chunks(*renderer.part_mesh(body).chunks,
                       glm::dmat4(renderer.modelview(file, body, car.parts[body].translation)),
                       glm::dmat4(renderer.projection(file, vp)), file.znear, glm::dvec4(0, 0, 0, 1), d);
  EXPECT_GT(d.cull_back.triangles, 30000u) << "most of the body's closed shells cull their back faces";
  EXPECT_GT(d.both.triangles, 40000u) << "its open shells draw both";
}

// Other real models made by others, open parts with closed shells among their open ones (the
// SheenChair's fabric, the milk truck's body), and CAD solids from STEP (occt-misc's linkrods
// and screw: closed parts, their back faces culled as before), from the four sides and above:
// the same pixels up to depth-rounding ties.
TEST(ViewSolids, OtherRealModelsDrawTheSamePixels) {
  ASSERT_TRUE(kNoDisplay);
  GlContext::shared_headless();
  const std::string gltf = std::string(OFS_SHARED_DIR) + "/data/gltf/", occt = "/usr/share/opencascade/data/step/";
  for (const std::string& file :
       {gltf + "SheenChair/glTF/SheenChair.gltf", gltf + "CesiumMilkTruck/glTF/CesiumMilkTruck.gltf",
        occt + "linkrods.step", occt + "screw.step"}) {
    if (file.rfind(occt, 0) == 0 && !std::filesystem::exists(file)) {
      std::printf("(%s missing: occt-misc is not installed)\n", file.c_str());  // as tests/test_cad_load.cpp
      continue;
    }
    const Scene s = load_scene(file);
    std::size_t solid_shells = 0;
    for (const Part& p : s.parts)
      for (int side : shell_solid_sides(p.mesh, p.info)) solid_shells += side != 0;
    EXPECT_GT(solid_shells, 0u) << file;
    const Bounds b = s.bounds();
    std::vector<Camera> cameras;
    for (int k = 0; k < 5; ++k) {
      const double a = 2.0 * M_PI * (k + 0.2) / 4;
      const glm::dvec3 dir = k == 4 ? glm::dvec3(0.1, 1.0, 0.2) : glm::dvec3(std::cos(a), 0.4, std::sin(a));
      Camera c = looking(b.center() + glm::normalize(dir) * (2.2 * b.radius()), b.center(), 1e-3 * b.radius());
      c.zfar = 6.0 * b.radius();
      cameras.push_back(c);
    }
    const Differences d = differences(s, cameras, Viewport{400, 300}, SectionPlane{{0, 0, 1}, b.center().z});
    EXPECT_LE(d.pixels, 10u) << file;
    EXPECT_EQ(d.other_part, 0u) << file;
  }
}

}  // namespace
