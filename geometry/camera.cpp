// Camera maths shared by every room: view/projection matrices, pixel rays, option parsing.
#include "geometry/camera.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>

#include "geometry/error.h"

namespace ofs {

void Camera::validate() const {
  glm::dvec3 f = target - eye;
  if (glm::length(f) == 0.0) throw Error("camera: eye equals target");
  if (!(fov_deg > 0.0 && fov_deg < 180.0)) throw Error("camera: fov must be in (0, 180) degrees");
  if (glm::length(glm::cross(f, up)) <= 1e-12 * glm::length(f) * glm::length(up))
    throw Error("camera: up is parallel to the view direction");
  for (const auto& v : {eye, target, up})
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) throw Error("camera: non-finite coordinate");
}

glm::dvec3 Camera::forward() const { return glm::normalize(target - eye); }

glm::dmat4 Camera::view() const { return glm::lookAt(eye, target, up); }

glm::dmat4 Camera::projection(const Viewport& vp) const {
  return glm::perspective(glm::radians(fov_deg), double(vp.width) / double(vp.height), znear, zfar);
}

Ray Camera::ray(const Viewport& vp, glm::dvec2 pixel) const {
  glm::dvec3 f = forward();
  glm::dvec3 r = glm::normalize(glm::cross(f, up));
  glm::dvec3 u = glm::cross(r, f);
  double th = std::tan(glm::radians(fov_deg) * 0.5);
  double aspect = double(vp.width) / double(vp.height);
  double nx = (2.0 * pixel.x / vp.width - 1.0) * th * aspect;
  double ny = (1.0 - 2.0 * pixel.y / vp.height) * th;
  return Ray{eye, glm::normalize(f + nx * r + ny * u)};
}

glm::dvec3 Camera::project(const Viewport& vp, const glm::dvec3& world) const {
  glm::dvec4 c = projection(vp) * view() * glm::dvec4(world, 1.0);
  glm::dvec3 ndc = glm::dvec3(c) / c.w;
  return {(ndc.x + 1.0) * 0.5 * vp.width, (1.0 - ndc.y) * 0.5 * vp.height, eye_depth(world)};
}

double Camera::eye_depth(const glm::dvec3& world) const { return glm::dot(world - eye, forward()); }

double Camera::pixel_size(const Viewport& vp, double depth) const {
  return 2.0 * depth * std::tan(glm::radians(fov_deg) * 0.5) / std::max(vp.height, 1);
}

namespace {

glm::dvec3 parse_vec3(const std::string& key, const std::string& value) {
  glm::dvec3 v;
  char c1 = 0, c2 = 0;
  std::istringstream in(value);
  if (!(in >> v.x >> c1 >> v.y >> c2 >> v.z) || c1 != ',' || c2 != ',' || !(in >> std::ws).eof() ||
      !std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
    throw Error("--camera: '" + key + "=" + value + "' is not three finite numbers X,Y,Z");
  return v;
}

}  // namespace

Camera parse_camera(const std::string& text) {
  Camera cam;
  bool have_eye = false, have_target = false, have_up = false, have_fov = false;
  std::istringstream in(text);
  std::string token;
  while (in >> token) {
    auto eq = token.find('=');
    if (eq == std::string::npos) throw Error("--camera: token '" + token + "' is not KEY=VALUE");
    std::string key = token.substr(0, eq), value = token.substr(eq + 1);
    if (key == "eye")
      cam.eye = parse_vec3(key, value), have_eye = true;
    else if (key == "target")
      cam.target = parse_vec3(key, value), have_target = true;
    else if (key == "up")
      cam.up = parse_vec3(key, value), have_up = true;
    else if (key == "fov") {
      std::istringstream fv(value);
      if (!(fv >> cam.fov_deg) || !(fv >> std::ws).eof()) throw Error("--camera: 'fov=" + value + "' is not a number");
      have_fov = true;
    } else {
      throw Error("--camera: unknown key '" + key + "' (expected eye, target, up, fov)");
    }
  }
  if (!have_eye || !have_target || !have_up || !have_fov)
    throw Error("--camera: '" + text + "' needs all of eye=X,Y,Z target=X,Y,Z up=X,Y,Z fov=DEG");
  cam.validate();
  double dist = glm::length(cam.target - cam.eye);
  cam.znear = dist * 1e-3;
  cam.zfar = dist * 1e3;
  return cam;
}

Viewport parse_size(const std::string& text) {
  Viewport vp;
  char x = 0;
  std::istringstream in(text);
  if (!(in >> vp.width >> x >> vp.height) || (x != 'x' && x != 'X') || !(in >> std::ws).eof() || vp.width < 1 ||
      vp.height < 1 || vp.width > 16384 || vp.height > 16384)
    throw Error("--size: '" + text + "' is not WxH with 1..16384 pixels each");
  return vp;
}

Camera auto_camera(const glm::dvec3& center, double radius, const Viewport& vp, double fov_deg) {
  if (!(radius > 0.0)) radius = 1.0;
  Camera cam;
  cam.fov_deg = fov_deg;
  double az = glm::radians(30.0), el = glm::radians(30.0);
  glm::dvec3 dir{std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az)};
  double half_v = glm::radians(fov_deg) * 0.5;
  double half_h = std::atan(std::tan(half_v) * double(vp.width) / double(vp.height));
  double dist = radius / std::sin(std::min(half_v, half_h));
  cam.target = center;
  cam.eye = center + dir * dist;
  cam.up = {0.0, 1.0, 0.0};
  cam.znear = std::max(dist - radius * 2.0, dist * 1e-3);
  cam.zfar = dist + radius * 2.0;
  cam.znear = std::min(cam.znear, dist * 0.1);
  return cam;
}

}  // namespace ofs
