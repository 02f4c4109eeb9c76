// Exact face-flush turning (src/core/flush_turn.h).
#include "src/core/flush_turn.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "geometry/error.h"
#include "geometry/exact/exact.h"
#include "geometry/tolerance.h"

namespace ofs {

glm::dquat rotation_between(const glm::dvec3& a, const glm::dvec3& b) {
  const double c = glm::dot(a, b);
  if (c < -1.0 + 1e-12) {
    // Opposite: a half turn about the axis perpendicular to a nearest to a coordinate axis.
    const glm::dvec3 aa = glm::abs(a);
    const glm::dvec3 e = aa.x <= aa.y && aa.x <= aa.z ? glm::dvec3(1, 0, 0)
                         : aa.y <= aa.z               ? glm::dvec3(0, 1, 0)
                                                      : glm::dvec3(0, 0, 1);
    const glm::dvec3 axis = glm::normalize(glm::cross(a, e));
    return glm::dquat(0.0, axis.x, axis.y, axis.z);
  }
  // q = (1 + a.b, a x b) normalised: the half-angle form, no trigonometry.
  const glm::dvec3 v = glm::cross(a, b);
  return glm::normalize(glm::dquat(1.0 + c, v.x, v.y, v.z));
}

std::uint32_t face_to_turn(const Scene& scene, std::size_t part, std::uint32_t onto) {
  const auto target = face_plane(scene, onto);
  if (!target) throw Error("turn: face " + std::to_string(onto) + " is degenerate (no plane)");
  const Part& p = scene.parts.at(part);
  std::uint32_t best = 0;
  double most = -2.0, nearest = INFINITY;
  for (std::uint32_t t = 0; t < p.mesh.triangles.size(); ++t) {
    const auto plane = face_plane(scene, p.first_face + t);
    if (!plane) continue;
    const double anti = -glm::dot(plane->normal, target->normal);
    double gap = INFINITY;
    for (int k = 0; k < 3; ++k)
      gap = std::min(gap, std::abs(glm::dot(target->normal, p.world_vertex(p.mesh.triangles[t][k]) - target->point)));
    if (anti > most + 1e-9 || (anti > most - 1e-9 && gap < nearest))
      most = std::max(most, anti), nearest = gap, best = t;
  }
  return best;
}

std::optional<std::uint32_t> resting_face(const Scene& scene, std::size_t part, double tolerance) {
  const std::vector<std::size_t> others = scene.other_parts(part);
  if (others.empty()) return std::nullopt;
  ExactStatic statics(scene, others);
  statics.set_tolerance(tolerance);
  const Part& p = scene.parts.at(part);
  const ClosestPoints c = closest_points(ExactMover(p), p.translation, statics);
  const Bounds b = scene.part_bounds(part);
  const double size = b.empty ? 1.0 : glm::length(b.max - b.min);
  if (!(c.distance <= 1e-6 * size)) return std::nullopt;
  return c.static_face;
}

namespace {

std::string face_text(const Scene& s, std::uint32_t global) {
  const FaceRef r = s.face(global);
  return "face " + std::to_string(r.triangle) + " of '" + s.parts[r.part].name + "'";
}

// The world corners of triangle `tri` of part p at translation t.
std::vector<glm::dvec3> corners(const Part& p, std::uint32_t tri, const glm::dvec3& t) {
  std::vector<glm::dvec3> out;
  for (int k = 0; k < 3; ++k)
    out.push_back(glm::dvec3(p.transform * glm::dvec4(p.mesh.vertices[p.mesh.triangles[tri][k]], 1.0)) + t);
  return out;
}

}  // namespace

FlushTurn flush_turn(const Scene& scene, std::size_t part, std::uint32_t face, std::uint32_t onto, double tolerance) {
  if (part >= scene.parts.size()) throw Error("turn: part index " + std::to_string(part) + " is out of range");
  const Part& p = scene.parts[part];
  if (face >= p.mesh.triangles.size())
    throw Error("turn: part '" + p.name + "' has no face " + std::to_string(face) + " (it has " +
                std::to_string(p.mesh.triangles.size()) + ")");
  if (onto >= scene.face_count()) throw Error("turn: the scene has no face " + std::to_string(onto));
  const FaceRef target = scene.face(onto);
  if (target.part == part) throw Error("turn: " + face_text(scene, onto) + " is the turned part's own");
  const std::uint32_t own = p.first_face + face;
  const auto from_plane = face_plane(scene, own);
  if (!from_plane) throw Error("turn: " + face_text(scene, own) + " is degenerate (no plane)");
  const auto to_plane = face_plane(scene, onto);
  if (!to_plane) throw Error("turn: " + face_text(scene, onto) + " is degenerate (no plane)");
  const glm::dvec3 n = to_plane->normal;  // the target's outward normal: the part ends on that side

  const std::vector<std::size_t> others = scene.other_parts(part);
  ExactStatic statics(scene, others);
  statics.set_tolerance(tolerance);

  FlushTurn out;
  out.rotation = rotation_between(from_plane->normal, -n);
  out.angle_deg = glm::degrees(2.0 * std::acos(std::min(1.0, std::abs(out.rotation.w))));
  out.pivot = closest_points(ExactMover(p), p.translation, statics, onto).on_mover;
  // world' = R (world - pivot) + pivot, with world = translation + transform v: the turn goes into
  // the transform, the translation stays (as the viewer's quarter turns).
  const glm::dmat3 r = glm::mat3_cast(out.rotation);
  const glm::dvec3 c = out.pivot - p.translation;
  out.transform = glm::dmat4(r) * p.transform;
  out.transform[3] += glm::dvec4(c - r * c, 0.0);
  Part turned = p;
  turned.transform = out.transform;

  // Flush: the face's plane onto the target's, along the target's normal; lifted a little and
  // settled back exactly.
  const double h = glm::dot(n, to_plane->point);
  double reach = -INFINITY;
  for (const glm::dvec3& v : corners(turned, face, p.translation)) reach = std::max(reach, glm::dot(n, v));
  const Bounds b = scene.part_bounds(part);
  const double size = b.empty ? 1.0 : std::max(glm::length(b.max - b.min), 1e-9);
  const double lift = 1e-6 * size;
  const glm::dvec3 start = p.translation + (h - reach + lift) * n;
  const ExactMover mover(turned);
  const std::string what = "turn: '" + p.name + "' turned flush onto " + face_text(scene, onto);
  if (classify(mover, start, statics) == Relation::Penetrating) {
    for (const PartContact& pc : part_contacts(mover, start, statics))
      if (pc.relation == Relation::Penetrating)
        throw Error(what + " would interpenetrate '" + scene.parts[pc.scene_part].name + "'; not turned");
    throw Error(what + " would interpenetrate its neighbours; not turned");
  }
  const Impact imp = time_of_impact(mover, start, -n, 0.0, 3.0 * lift, statics, ImpactUntil::FirstPenetration);
  if (!imp.hit) throw Error(what + " does not rest on it (the face's plane, not the face, is under it); not turned");
  // Stopped by the target (the impact's face is one of its faces), not by a part in between.
  if (scene.face(imp.static_face).part != target.part)
    throw Error(what + " meets '" + scene.parts[scene.face(imp.static_face).part].name + "' first; not turned");
  out.translation = imp.translation;
  for (const glm::dvec3& v : corners(turned, face, out.translation))
    out.flatness = std::max(out.flatness, std::abs(glm::dot(n, v) - h));
  // (A max-norm tolerance lets a part settle up to tolerance |n|_1 into what it rests on.)
  if (out.flatness > tolerance_along(tolerance, n) + 1e-9 * size)
    throw Error(what + " is not flush: a corner " + std::to_string(out.flatness) + " m off its plane; not turned");
  return out;
}

}  // namespace ofs
