// make_turned_fit (geometry/builtin/turned.h): a pin-in-hole fit turned off every axis and
// rounded to float32 world coordinates.
#include "geometry/builtin/turned.h"

#include <cmath>

#include "geometry/builtin/float32.h"
#include "geometry/error.h"
#include "geometry/mesh_builders.h"

namespace ofs {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kR = 0.005, kChamfer = 0.001, kShaft = 0.03, kHeadR = 0.008, kHeadH = 0.006;
constexpr double kHalf = 0.04, kThick = 0.02, kPinAt = 0.025;

// A circle of `segments` directions with a phase that puts no vertex on a coordinate axis.
UnitCircle circle_of(int segments, double phase) { return unit_circle(segments, phase); }

Mesh block_mesh(double hole_r, const UnitCircle& c, bool chamfer) {
  // The outer square as a loop on the same directions as the hole (a loft needs equal counts):
  // the square's corners fall between directions, so the outline is an inscribed polygon of the
  // square at those directions, which is what polygon_loop gives when the corners are merged in.
  const std::vector<glm::dvec2> square{{kHalf, kHalf}, {-kHalf, kHalf}, {-kHalf, -kHalf}, {kHalf, -kHalf}};
  const UnitCircle cs = merge_polygon_angles(c, square);
  std::vector<std::vector<glm::dvec3>> loops{polygon_loop(cs, square, 0.0), polygon_loop(cs, square, kThick)};
  if (chamfer) {
    loops.push_back(circle_loop(cs, hole_r + kChamfer, kThick));
    loops.push_back(circle_loop(cs, hole_r, kThick - kChamfer));
  } else {
    loops.push_back(circle_loop(cs, hole_r, kThick));
  }
  loops.push_back(circle_loop(cs, hole_r, 0.0));
  return make_loft(loops, /*closed=*/true);
}

Mesh pin_mesh(const UnitCircle& c, bool chamfer) {
  std::vector<std::vector<glm::dvec3>> loops{{glm::dvec3(0.0)}};
  if (chamfer) {
    loops.push_back(circle_loop(c, kR - kChamfer, 0.0));
    loops.push_back(circle_loop(c, kR, kChamfer));
  } else {
    loops.push_back(circle_loop(c, kR, 0.0));
  }
  loops.push_back(circle_loop(c, kR, kShaft));
  loops.push_back(circle_loop(c, kHeadR, kShaft));
  loops.push_back(circle_loop(c, kHeadR, kShaft + kHeadH));
  loops.push_back({glm::dvec3(0.0, kShaft + kHeadH, 0.0)});
  return make_loft(loops);
}

glm::dmat3 rotation(glm::dvec3 axis, double deg) {
  const double len = glm::length(axis);
  if (!(len > 0) || !std::isfinite(len)) throw Error("turned fit: the turn axis must be a non-zero vector");
  axis /= len;
  const double a = deg * kPi / 180.0, c = std::cos(a), s = std::sin(a);
  const glm::dmat3 K(0, axis.z, -axis.y, -axis.z, 0, axis.x, axis.y, -axis.x, 0);  // columns
  return glm::dmat3(1.0) + s * K + (1.0 - c) * (K * K);
}

void add_turned(Scene& s, const std::string& name, const Mesh& local, const glm::dvec3& at, const glm::dmat3& R) {
  Part p;
  p.name = name;
  p.mesh = local;
  for (glm::dvec3& v : p.mesh.vertices) {
    const glm::dvec3 w = R * (v + at);
    v = to_float32(w);
  }
  s.parts.push_back(std::move(p));
}

}  // namespace

Scene make_turned_fit(const TurnedFitParams& prm, TurnedFitInfo* info) {
  if (!(prm.clearance > -0.5 && prm.clearance < 0.5))
    throw Error("turned fit: clearance must be in (-0.5, 0.5) of the pin radius");
  if (prm.hole_segments < 8 || prm.pin_segments < 8) throw Error("turned fit: needs at least 8 segments");
  const glm::dmat3 R = rotation(prm.turn_axis, prm.turn_deg);
  const double hole_r = kR * (1.0 + prm.clearance);
  // Phases off the axes, and different for the two polygons (separately tessellated).
  const UnitCircle hc = circle_of(prm.hole_segments, 0.013), pc = circle_of(prm.pin_segments, 0.071);
  Scene s;
  s.source = "builtin:turned-fit";
  add_turned(s, "block", block_mesh(hole_r, hc, prm.chamfer), glm::dvec3(0.0), R);
  const glm::dvec3 pin_at = prm.seated ? glm::dvec3(0.0, kThick - kShaft, 0.0) : glm::dvec3(kPinAt, kThick, 0.0);
  add_turned(s, "pin", pin_mesh(pc, prm.chamfer), pin_at, R);
  if (prm.wall)
    add_turned(s, "wall", make_box({-0.048, kThick, -0.03}, {-0.028, kThick + 0.03, 0.03}), glm::dvec3(0.0), R);
  finish_float32_scene(s);
  if (info) {
    info->rotation = R;
    info->axis = R * glm::dvec3(0, 1, 0);
    info->hole_top = R * glm::dvec3(0, kThick, 0);
    info->pin_tip = R * pin_at;
    info->seat_translation = R * (glm::dvec3(0.0, kThick - kShaft, 0.0) - pin_at);
    info->pin_radius = kR;
    info->hole_radius = hole_r;
    info->shaft_length = kShaft;
  }
  return s;
}

Scene make_turned_assembly(int fits, const glm::dvec3& turn_axis, double turn_deg, TurnedFitInfo* info) {
  if (fits < 1) throw Error("turned assembly: needs at least one fit");
  const glm::dmat3 R = rotation(turn_axis, turn_deg);
  const UnitCircle hc = circle_of(96, 0.013), pc = circle_of(89, 0.071);
  Scene s;
  s.source = "builtin:turned-assembly";
  const double spacing = 0.1, x_end = spacing * (fits - 1);
  // The floor plate lies below the blocks, clear of the seated pin's tip (1 mm below it).
  const double floor_top = kThick - kShaft - 0.001;
  add_turned(s, "floor", make_box({-0.06, floor_top - 0.01, -0.06}, {x_end + 0.06, floor_top, 0.06}), glm::dvec3(0.0),
             R);
  for (int k = 0; k < fits; ++k) {
    const glm::dvec3 at(spacing * k, 0.0, 0.0);
    const bool seated = k == 0;
    const double clearance = seated ? -0.002 : 0.003;
    add_turned(s, "block-" + std::to_string(k + 1), block_mesh(kR * (1.0 + clearance), hc, true), at, R);
    const glm::dvec3 pin_at = at + (seated ? glm::dvec3(0.0, kThick - kShaft, 0.0) : glm::dvec3(kPinAt, kThick, 0.0));
    add_turned(s, "pin-" + std::to_string(k + 1), pin_mesh(pc, true), pin_at, R);
    if (seated && info) {
      info->rotation = R;
      info->axis = R * glm::dvec3(0, 1, 0);
      info->hole_top = R * (at + glm::dvec3(0, kThick, 0));
      info->pin_tip = R * pin_at;
      info->seat_translation = glm::dvec3(0.0);
      info->pin_radius = kR;
      info->hole_radius = kR * (1.0 + clearance);
      info->shaft_length = kShaft;
    }
  }
  finish_float32_scene(s);
  return s;
}

}  // namespace ofs
