// Camera: a perspective view (eye, target, up, vertical fov) and the pixel <-> ray maths that
// every room shares. Pixels have their origin at the top-left, x right, y down; a pixel's
// centre is (x + 0.5, y + 0.5). Only GL code flips y.
// Every function here is O(1) (the parsers: in the text's length); only validate() and the
// parsers throw. A camera that would fail validate() (eye == target, up along the view) or a
// viewport with a side below 1 gives NaN or infinite results, not an error: validate cameras
// from outside (parse_camera does).
#pragma once
#include <string>

#include <glm/glm.hpp>

namespace ofs {

struct Viewport {
  int width = 800;  // pixels; the maths below need both >= 1 (parse_size checks)
  int height = 600;
};

struct Ray {
  glm::dvec3 origin;
  glm::dvec3 direction;  // unit length
};

struct Camera {
  glm::dvec3 eye{0.0, 0.0, 5.0};
  glm::dvec3 target{0.0};
  glm::dvec3 up{0.0, 1.0, 0.0};  // need not be unit nor orthogonal to the view direction
  double fov_deg = 45.0;         // vertical field of view
  // Clip distances along forward(); only projection() uses them (needs 0 < znear < zfar).
  double znear = 0.01;
  double zfar = 1000.0;
  std::string name;  // a label: a glTF camera's (or its node's) name, "default" for built-in scenes

  // Throws ofs::Error if eye == target, fov is not in (0, 180) (NaN included), up is zero or
  // parallel to the view direction (|(target - eye) x up| <= 1e-12 |target - eye| |up|), or
  // eye, target or up has a non-finite coordinate. Does not check znear and zfar.
  void validate() const;
  glm::dvec3 forward() const;  // unit view direction: normalize(target - eye)
  glm::dmat4 view() const;     // world -> eye (glm::lookAt: right-handed, looking down -z)
  // eye -> clip (glm::perspective: OpenGL conventions, clip z in [-1, 1] from znear to zfar,
  // aspect width / height).
  glm::dmat4 projection(const Viewport& vp) const;
  // The ray from the eye through a (fractional) top-left-origin pixel position: origin = eye
  // (not on the near plane), unit direction; project() of a point on it gives the pixel back
  // (to rounding). (0, 0) and (width, height) are the viewport's corners (the frustum's edges).
  // A pixel outside the viewport gives the ray through the image plane extended, unclamped
  // (beyond ~1e156 pixels the direction overflows to zero).
  Ray ray(const Viewport& vp, glm::dvec2 pixel) const;
  // Projects a world point to a top-left-origin pixel position; z = linear eye depth
  // (eye_depth). Unclipped: points off-screen or nearer than znear or beyond zfar project too.
  // Behind the eye (z < 0) x, y are those of the point mirrored through the eye (reflected
  // through the viewport's centre), not a visible position: test z > 0 first. On the eye's
  // plane (z = 0) x, y are infinite or NaN.
  glm::dvec3 project(const Viewport& vp, const glm::dvec3& world) const;
  // Linear eye-space depth of a world point: distance along forward() from the eye (negative
  // behind it).
  double eye_depth(const glm::dvec3& world) const;
  // World size of one pixel at linear eye depth `depth` (vertical field of view over the
  // viewport's height; a viewport height below 1 counts as 1). Linear in depth.
  double pixel_size(const Viewport& vp, double depth) const;
};

// Parses "eye=X,Y,Z target=X,Y,Z up=X,Y,Z fov=DEG" (any order, whitespace-separated; all four
// keys required; a repeated key: the last wins). Output: a validated camera with znear, zfar =
// 1e-3, 1e3 x |target - eye| and no name. Throws ofs::Error naming the bad token (not
// KEY=VALUE, an unknown key, not three finite numbers, fov not a number), the text when a key
// is missing, or validate()'s error.
Camera parse_camera(const std::string& text);
// Parses "WxH" (x or X; 1..16384 each; surrounding whitespace allowed). Throws ofs::Error naming
// the text.
Viewport parse_size(const std::string& text);
// The automatic view: azimuth 30 deg, elevation 30 deg around the bounds' centre (the eye on
// the +X, +Y, +Z side, up +Y), at a distance d where the bounding sphere fits the vertical and
// horizontal field of view; znear = min(max(d - 2 radius, 1e-3 d), 0.1 d), zfar = d + 2 radius.
// A radius <= 0 or NaN counts as 1. fov_deg and vp are not checked: a fov of 0 or a viewport
// width of 0 gives an infinitely far eye (the result then fails validate()). Never throws.
Camera auto_camera(const glm::dvec3& center, double radius, const Viewport& vp, double fov_deg = 45.0);

}  // namespace ofs
