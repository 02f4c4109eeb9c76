// Camera: a perspective view (eye, target, up, vertical fov) and the pixel <-> ray maths that
// every room shares. Pixels have their origin at the top-left, x right, y down; a pixel's
// centre is (x + 0.5, y + 0.5). Only GL code flips y.
#pragma once
#include <string>

#include <glm/glm.hpp>

namespace ofs {

struct Viewport {
  int width = 800;
  int height = 600;
};

struct Ray {
  glm::dvec3 origin;
  glm::dvec3 direction;  // unit length
};

struct Camera {
  glm::dvec3 eye{0.0, 0.0, 5.0};
  glm::dvec3 target{0.0};
  glm::dvec3 up{0.0, 1.0, 0.0};
  double fov_deg = 45.0;  // vertical field of view
  double znear = 0.01;
  double zfar = 1000.0;
  std::string name;

  // Throws ofs::Error if eye == target, up is parallel to the view direction, or fov is
  // not in (0, 180).
  void validate() const;
  glm::dvec3 forward() const;  // unit view direction
  glm::dmat4 view() const;     // world -> eye (right-handed, looking down -z)
  glm::dmat4 projection(const Viewport& vp) const;  // eye -> clip (OpenGL conventions)
  // The ray from the eye through a (fractional) top-left-origin pixel position.
  Ray ray(const Viewport& vp, glm::dvec2 pixel) const;
  // Projects a world point to a top-left-origin pixel position; z = linear eye depth.
  glm::dvec3 project(const Viewport& vp, const glm::dvec3& world) const;
  // Linear eye-space depth of a world point: distance along forward() from the eye.
  double eye_depth(const glm::dvec3& world) const;
  // World size of one pixel at linear eye depth `depth` (vertical field of view over the
  // viewport's height; a viewport height below 1 counts as 1).
  double pixel_size(const Viewport& vp, double depth) const;
};

// Parses "eye=X,Y,Z target=X,Y,Z up=X,Y,Z fov=DEG" (any order; all four keys required).
// Throws ofs::Error naming the bad token.
Camera parse_camera(const std::string& text);
// Parses "WxH" (1..16384 each). Throws ofs::Error naming the text.
Viewport parse_size(const std::string& text);
// The automatic view: azimuth 30 deg, elevation 30 deg around the bounds' centre, at a
// distance where the bounding sphere fits the vertical and horizontal field of view.
Camera auto_camera(const glm::dvec3& center, double radius, const Viewport& vp, double fov_deg = 45.0);

}  // namespace ofs
