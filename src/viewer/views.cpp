// View layouts and camera moves.
#include "src/viewer/views.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>

#include "src/cli/cli_common.h"

namespace ofs::viewer {

const char* to_string(ViewKind k) {
  switch (k) {
    case ViewKind::Top: return "top";
    case ViewKind::Front: return "front";
    case ViewKind::Side: return "side";
    case ViewKind::Perspective: return "perspective";
  }
  return "?";
}

namespace {

// Distance at which a sphere of radius r fits the vertical and horizontal field of view.
double fit_distance(double r, double fov_deg, const Viewport& vp) {
  const double fy = glm::radians(fov_deg) * 0.5;
  const double fx = std::atan(std::tan(fy) * double(vp.width) / std::max(vp.height, 1));
  return std::max(r, 1e-6) / std::sin(std::min(fx, fy)) * 1.05;
}

Camera axis_camera(const Bounds& b, const glm::dvec3& toward_eye, const glm::dvec3& up, const Viewport& vp) {
  Camera c;
  c.fov_deg = 30.0;
  c.target = b.empty ? glm::dvec3(0.0) : b.center();
  c.eye = c.target + toward_eye * fit_distance(b.empty ? 1.0 : b.radius(), c.fov_deg, vp);
  c.up = up;
  return c;
}

}  // namespace

void reset_cameras(Layout& layout, const Scene& scene, const std::optional<Camera>& given, const Viewport& window) {
  const Bounds b = scene.bounds();
  const Viewport quarter{std::max(window.width / 2, 1), std::max(window.height / 2, 1)};
  layout.views[0].kind = ViewKind::Top;
  layout.views[0].camera = axis_camera(b, {0, 1, 0}, {0, 0, -1}, quarter);
  layout.views[1].kind = ViewKind::Front;
  layout.views[1].camera = axis_camera(b, {0, 0, 1}, {0, 1, 0}, quarter);
  layout.views[2].kind = ViewKind::Side;
  layout.views[2].camera = axis_camera(b, {1, 0, 0}, {0, 1, 0}, quarter);
  layout.views[3].kind = ViewKind::Perspective;
  layout.views[3].camera = cli::camera_for_parsed(scene, given, window);
}

void place_views(Layout& layout, int w, int h) {
  for (auto& v : layout.views) v.rect = {};
  if (!layout.four) {
    layout.views[layout.single].rect = {0, 0, w, h};
    return;
  }
  const int hw = w / 2, hh = h / 2;
  layout.views[0].rect = {0, 0, hw, hh};            // top
  layout.views[3].rect = {hw, 0, w - hw, hh};       // perspective
  layout.views[1].rect = {0, hh, hw, h - hh};       // front
  layout.views[2].rect = {hw, hh, w - hw, h - hh};  // side
}

std::vector<int> shown_views(const Layout& layout) {
  if (!layout.four) return {layout.single};
  return {0, 1, 2, 3};
}

int view_at(const Layout& layout, glm::dvec2 p) {
  for (int i : shown_views(layout)) {
    const PixelRect& r = layout.views[i].rect;
    if (!r.empty() && p.x >= r.x0 && p.y >= r.y0 && p.x < r.x0 + r.width && p.y < r.y0 + r.height) return i;
  }
  return -1;
}

Camera view_camera(const View& view, const Scene& scene) {
  Camera c = view.camera;
  cli::fit_depth_range(c, scene);
  return c;
}

Camera hold_depth_range(std::optional<DepthRange>& held, Camera fitted) {
  if (!held) held = DepthRange{0.5 * fitted.znear, 1.5 * fitted.zfar};
  if (held->znear > fitted.znear) held->znear = 0.5 * fitted.znear;  // only the side the part left
  if (held->zfar < fitted.zfar) held->zfar = 1.5 * fitted.zfar;
  fitted.znear = held->znear;
  fitted.zfar = held->zfar;
  return fitted;
}

void orbit(Camera& c, double dx, double dy) {
  const glm::dvec3 f = glm::normalize(c.target - c.eye);
  const glm::dvec3 right = glm::normalize(glm::cross(f, c.up));
  const glm::dmat4 yaw = glm::rotate(glm::dmat4(1.0), -dx * 0.008, glm::dvec3(0, 1, 0));
  const glm::dmat4 pitch = glm::rotate(glm::dmat4(1.0), -dy * 0.008, right);
  const glm::dmat3 r = glm::dmat3(yaw * pitch);
  const glm::dvec3 off = r * (c.eye - c.target);
  const glm::dvec3 up = glm::normalize(r * glm::normalize(glm::cross(right, f)));
  if (!(glm::length(off) > 0.0) || !std::isfinite(up.x)) return;
  c.eye = c.target + off;
  c.up = up;
}

void pan(Camera& c, const Viewport& vp, double dx, double dy) {
  const glm::dvec3 f = glm::normalize(c.target - c.eye);
  const glm::dvec3 right = glm::normalize(glm::cross(f, c.up));
  const glm::dvec3 up = glm::cross(right, f);
  const double dist = glm::length(c.target - c.eye);
  const double per_pixel = c.pixel_size(vp, dist);
  const glm::dvec3 move = (-dx * right + dy * up) * per_pixel;
  c.eye += move;
  c.target += move;
}

void zoom(Camera& c, double steps) {
  const glm::dvec3 off = c.eye - c.target;
  const double k = std::clamp(std::pow(0.9, steps), 1e-3, 1e3);
  const glm::dvec3 n = off * k;
  if (glm::length(n) > 1e-9) c.eye = c.target + n;
}

void frame(Camera& c, const Bounds& b, const Viewport& vp) {
  if (b.empty) return;
  const glm::dvec3 f = glm::normalize(c.target - c.eye);
  c.target = b.center();
  c.eye = c.target - f * fit_distance(b.radius(), c.fov_deg, vp);
}

std::string camera_text(const Camera& c) {
  char buf[512];
  std::snprintf(buf, sizeof buf, "eye=%.17g,%.17g,%.17g target=%.17g,%.17g,%.17g up=%.17g,%.17g,%.17g fov=%.17g",
                c.eye.x, c.eye.y, c.eye.z, c.target.x, c.target.y, c.target.z, c.up.x, c.up.y, c.up.z, c.fov_deg);
  return buf;
}

}  // namespace ofs::viewer
