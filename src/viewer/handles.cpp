// Axis handles: geometry, picking, drawing and constrained motion.
#include "src/viewer/handles.h"

#include <algorithm>
#include <cmath>

#include <imgui.h>

#include "geometry/raycast.h"

namespace ofs::viewer {

const char* to_string(Handle h) {
  switch (h) {
    case Handle::None: return "none";
    case Handle::X: return "X";
    case Handle::Y: return "Y";
    case Handle::Z: return "Z";
    case Handle::XY: return "XY";
    case Handle::YZ: return "YZ";
    case Handle::XZ: return "XZ";
  }
  return "?";
}

namespace {

glm::dvec3 axis_dir(int a) { return a == 0 ? glm::dvec3(1, 0, 0) : a == 1 ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1); }
Handle arrow_handle(int a) { return a == 0 ? Handle::X : a == 1 ? Handle::Y : Handle::Z; }
// Planes: XY (axes 0,1), YZ (1,2), XZ (0,2).
struct PlaneDef {
  Handle h;
  int a, b;
};
constexpr PlaneDef kPlanes[3] = {{Handle::XY, 0, 1}, {Handle::YZ, 1, 2}, {Handle::XZ, 0, 2}};

ImU32 colour_of(Handle h, bool bright) {
  const int a = bright ? 255 : 200;
  switch (h) {
    case Handle::X: return IM_COL32(220, 40, 40, a);
    case Handle::Y: return IM_COL32(40, 170, 40, a);
    case Handle::Z: return IM_COL32(40, 80, 230, a);
    case Handle::XY: return IM_COL32(230, 200, 40, bright ? 200 : 120);
    case Handle::YZ: return IM_COL32(40, 200, 220, bright ? 200 : 120);
    case Handle::XZ: return IM_COL32(210, 60, 210, bright ? 200 : 120);
    default: return IM_COL32(255, 255, 255, a);
  }
}

// The square of plane handle (a, b): corners at 0.25 and 0.5 of the arrow length.
void square_corners(const HandleFrame& h, int a, int b, glm::dvec3 out[4]) {
  const double s0 = 0.25 * h.length, s1 = 0.5 * h.length;
  out[0] = h.origin + s0 * axis_dir(a) + s0 * axis_dir(b);
  out[1] = h.origin + s1 * axis_dir(a) + s0 * axis_dir(b);
  out[2] = h.origin + s1 * axis_dir(a) + s1 * axis_dir(b);
  out[3] = h.origin + s0 * axis_dir(a) + s1 * axis_dir(b);
}

bool in_front(const Camera& c, const glm::dvec3& p) { return c.eye_depth(p) > c.znear; }

double segment_distance(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b) {
  const glm::dvec2 ab = b - a;
  const double len2 = glm::dot(ab, ab);
  const double t = len2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  return glm::length(p - (a + t * ab));
}

bool in_quad(glm::dvec2 p, const glm::dvec2 q[4]) {
  // Convex quad, either winding: p is inside if it is on the same side of all four edges.
  int pos = 0, neg = 0;
  for (int i = 0; i < 4; ++i) {
    const glm::dvec2 e = q[(i + 1) % 4] - q[i], w = p - q[i];
    const double c = e.x * w.y - e.y * w.x;
    pos += c > 0, neg += c < 0;
  }
  return pos == 0 || neg == 0;
}

}  // namespace

HandleFrame handle_frame(const glm::dvec3& origin, const Camera& camera, const Viewport& vp) {
  HandleFrame h;
  h.origin = origin;
  const double depth = std::max(camera.eye_depth(origin), 1e-6);
  h.length = 90.0 * camera.pixel_size(vp, depth);
  return h;
}

Handle pick_handle(const HandleFrame& h, const Camera& camera, const Viewport& vp, glm::dvec2 p) {
  if (!in_front(camera, h.origin)) return Handle::None;
  const glm::dvec2 o(camera.project(vp, h.origin));
  for (const PlaneDef& pl : kPlanes) {
    glm::dvec3 c[4];
    square_corners(h, pl.a, pl.b, c);
    glm::dvec2 q[4];
    bool ok = true;
    for (int k = 0; k < 4; ++k) {
      ok = ok && in_front(camera, c[k]);
      q[k] = glm::dvec2(camera.project(vp, c[k]));
    }
    if (ok && in_quad(p, q)) return pl.h;
  }
  Handle best = Handle::None;
  double bd = 7.0;
  for (int a = 0; a < 3; ++a) {
    const glm::dvec3 tip = h.origin + h.length * axis_dir(a);
    if (!in_front(camera, tip)) continue;
    const double d = segment_distance(p, o, glm::dvec2(camera.project(vp, tip)));
    if (d < bd) bd = d, best = arrow_handle(a);
  }
  return best;
}

void draw_handles(ImDrawList* list, const HandleFrame& h, const Camera& camera, const Viewport& vp,
                  glm::dvec2 view_origin, Handle held, Handle hovered) {
  if (!in_front(camera, h.origin)) return;
  auto scr = [&](const glm::dvec3& w) {
    const glm::dvec3 s = camera.project(vp, w);
    return ImVec2(float(s.x + view_origin.x), float(s.y + view_origin.y));
  };
  const ImVec2 o = scr(h.origin);
  for (const PlaneDef& pl : kPlanes) {
    if (held != Handle::None && held != pl.h) continue;
    glm::dvec3 c[4];
    square_corners(h, pl.a, pl.b, c);
    bool ok = true;
    for (auto& k : c) ok = ok && in_front(camera, k);
    if (!ok) continue;
    list->AddQuadFilled(scr(c[0]), scr(c[1]), scr(c[2]), scr(c[3]), colour_of(pl.h, hovered == pl.h || held == pl.h));
  }
  for (int a = 0; a < 3; ++a) {
    const Handle ah = arrow_handle(a);
    if (held != Handle::None && held != ah) continue;
    const glm::dvec3 tipw = h.origin + h.length * axis_dir(a);
    if (!in_front(camera, tipw)) continue;
    const ImVec2 tip = scr(tipw);
    const bool hot = hovered == ah || held == ah;
    const ImU32 col = colour_of(ah, hot);
    list->AddLine(o, tip, col, hot ? 4.0f : 3.0f);
    // Arrow head: a triangle at the tip, 12 px long.
    const glm::dvec2 d(tip.x - o.x, tip.y - o.y);
    const double len = glm::length(d);
    if (len > 1.0) {
      const glm::dvec2 u = d / len, n(-u.y, u.x);
      const glm::dvec2 t(tip.x, tip.y), base = t - 12.0 * u;
      list->AddTriangleFilled(tip, ImVec2(float(base.x + 5 * n.x), float(base.y + 5 * n.y)),
                              ImVec2(float(base.x - 5 * n.x), float(base.y - 5 * n.y)), col);
    }
  }
  list->AddCircleFilled(o, 4.0f, IM_COL32(255, 255, 255, 230));
}

std::optional<glm::dvec3> handle_point(Handle held, const HandleFrame& h, const Ray& ray) {
  for (const PlaneDef& pl : kPlanes) {
    if (pl.h != held) continue;
    const glm::dvec3 n = glm::cross(axis_dir(pl.a), axis_dir(pl.b));
    if (std::abs(glm::dot(n, ray.direction)) < 1e-6) return std::nullopt;
    auto s = ray_plane(ray, n, h.origin);
    if (!s || *s <= 0.0) return std::nullopt;
    // Exactly in the plane: the coordinate along its normal is the origin's, so a plane
    // drag leaves that coordinate of the part's translation exactly unchanged.
    glm::dvec3 p = ray.origin + *s * ray.direction;
    const int normal_axis = 3 - pl.a - pl.b;
    p[normal_axis] = h.origin[normal_axis];
    return p;
  }
  int a = held == Handle::X ? 0 : held == Handle::Y ? 1 : held == Handle::Z ? 2 : -1;
  if (a < 0) return std::nullopt;
  // The point of the axis line nearest the ray: the press's grab point (the drag is the axis
  // technique from there, DragOptions::grab).
  const glm::dvec3 ax = axis_dir(a), w = h.origin - ray.origin;
  const double b = glm::dot(ax, ray.direction), d = glm::dot(ax, w), e = glm::dot(ray.direction, w);
  const double den = 1.0 - b * b;
  if (den < 1e-9) return std::nullopt;
  return h.origin + ((b * e - d) / den) * ax;
}

Technique handle_technique(Handle h) {
  Technique t;
  t.kind = TechniqueKind::Axis;
  t.axis_x = h == Handle::X || h == Handle::XY || h == Handle::XZ;
  t.axis_y = h == Handle::Y || h == Handle::XY || h == Handle::YZ;
  t.axis_z = h == Handle::Z || h == Handle::YZ || h == Handle::XZ;
  return t;
}

}  // namespace ofs::viewer
