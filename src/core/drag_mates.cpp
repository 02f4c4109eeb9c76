// A drag's mates (issue 16; geometry/mate.h): the mate a drag ends in, read from its exact
// contact, and the constraint a recorded mate puts on the next drag of the part until the user
// pulls it out (tuning::kBreakawayPx).
#include <algorithm>
#include <cmath>

#include "geometry/tolerance.h"
#include "src/core/drag_mates.h"
#include "src/core/drag_tuning.h"
#include "src/core/guided_slide.h"

namespace ofs {

using namespace tuning;

// At the press: the scene's mate of the part (the last recorded), if mates are on. Axial: the
// fit's line is the channel the drag starts in (the tight-fit guide's follow_channel keeps the
// part on it and lets it go at the breakaway); pocket: held (hold); planar: kept to the plane
// while it rests on the other part (planar_step).
DragMates::DragMates(DragContext& c) : c_(c) {
  if (!c_.options.mates) return;
  const std::vector<std::size_t> own = mates_of(c_.scene.mates, c_.scene.parts[c_.part].name);
  if (own.empty()) return;
  const Mate& m = c_.scene.mates[own.back()];
  const auto other = c_.scene.find_part(m.other);
  if (!other) return;
  if (m.kind == MateKind::Planar) {
    // The other part's index in the static set (not the mover, nor one of its riders).
    const auto at = std::find(c_.static_parts.begin(), c_.static_parts.end(), *other);
    if (at == c_.static_parts.end()) return;
    const std::size_t k = static_cast<std::size_t>(at - c_.static_parts.begin());
    if (m.other_face >= c_.scene.parts[*other].mesh.triangles.size()) return;
    // A mate that no longer holds (the other part moved away since) constrains nothing.
    if (classify_part(*c_.exact_mover, c_.translation, *c_.exact_static, k) == Relation::Separate) return;
    other_k_ = k;
    face_ = c_.scene.parts[*other].first_face + m.other_face;
  }
  at_press_ = m;
}

std::optional<glm::dvec3> DragMates::axial_channel() const {
  if (at_press_ && !released_ && at_press_->kind == MateKind::Axial) return at_press_->axis;
  return std::nullopt;
}

// A planar mate at the press: the part keeps to the mate's plane, on the other part's face,
// while it still touches that part; a move that would penetrate stops at the obstacle (no
// pop, no change of surface). The mate is released when the cursor is kBreakawayPx from the
// grab point (the user pulls it off) or the part no longer touches the other part (slid off
// its edge): that step and the rest take the usual rules.
std::optional<DragStep> DragMates::planar_step(const Ray& ray, const PopRules& pop) {
  if (!at_press_ || released_ || at_press_->kind != MateKind::Planar) return std::nullopt;
  const glm::dvec3 n = at_press_->axis;
  const auto t1 = c_.move_on_plane(n, ray);
  if (!t1 || std::abs(glm::dot(n, ray.direction)) < kGrazing) return std::nullopt;  // edge-on: the usual rules
  DragStep step;
  step.mode = StepMode::Surface;
  step.moves = {Move::MatePlane};
  glm::dvec3 t2 = *t1;
  if (c_.move_blocked(c_.translation, t2)) {
    t2 = pop.stop_at_obstacle(c_.translation, t2, n);
    step.moves.push_back(Move::Stopped);
  }
  const bool touching = classify_part(*c_.exact_mover, t2, *c_.exact_static, other_k_) != Relation::Separate;
  const bool pulled = glm::length(ray_offset(ray, c_.grab_point(t2))) > kBreakawayPx * c_.pixel_size_at(t2, ray);
  if (!touching || pulled) {
    released_ = true;
    return std::nullopt;
  }
  step.surface_face = c_.current_face = face_;
  step.translation = t2;
  return step;
}

// A pocket mate holds the part while the cursor stays within kBreakawayPx of its grab point;
// beyond that it is released and the usual rules take over. An axial mate is released when the
// channel lets the part go (pulled off its line, or out of the fit).
bool DragMates::hold(const Ray& ray, bool in_channel) {
  if (!at_press_ || released_ || at_press_->kind == MateKind::Planar) return false;
  if (at_press_->kind == MateKind::Axial) {
    if (!in_channel) released_ = true;
    return false;
  }
  const glm::dvec3 g = c_.grab_point(c_.translation);
  if (glm::length(ray_offset(ray, g)) <= kBreakawayPx * c_.pixel_size_at(c_.translation, ray)) return true;
  released_ = true;
  return false;
}

std::optional<Mate> DragMates::mate_now(const std::optional<glm::dvec3>& channel, bool pinned) const {
  const Part& p = c_.scene.parts[c_.part];
  glm::dvec3 centre = 0.5 * (c_.rest_box.min + c_.rest_box.max) + (c_.translation - c_.start_translation);
  // The part it is mated to: the nearest (touching, or across a loose fit's gap).
  const ClosestPoints c = closest_points(*c_.exact_mover, c_.translation, *c_.exact_static);
  if (!std::isfinite(c.distance)) return std::nullopt;
  Mate m;
  m.part = p.name;
  m.other = c_.scene.parts[c_.scene.face(c.static_face).part].name;
  m.clearance = c.distance;
  if (channel) {
    m.kind = MateKind::Axial;
    m.axis = *channel;
    m.point = centre;
    return m;
  }
  if (pinned) {
    // A pocket is one part's: pinned by three or more contacts all of one other part (a bolt
    // seated in a blind hole); a part stopped among several (a tray against a cabinet on a
    // table) is not mated.
    std::size_t touching = 0;
    for (const PartContact& pc : part_contacts(*c_.exact_mover, c_.translation, *c_.exact_static))
      if (pc.relation != Relation::Separate) ++touching, m.other = c_.scene.parts[pc.scene_part].name;
    if (touching != 1) return std::nullopt;
    m.kind = MateKind::Pocket;
    m.point = centre;
    return m;
  }
  // Planar: resting in contact on the movement surface with a face flush on its plane.
  if (c_.last_relation != Relation::Contact || !c_.current_face) return std::nullopt;
  const auto plane = face_plane(c_.scene, *c_.current_face);
  if (!plane) return std::nullopt;
  const glm::dvec3 n = plane->normal;
  const double size = glm::length(c_.rest_box.max - c_.rest_box.min);
  const double slack = tolerance_along(c_.tolerance, n) + 1e-9 * size;
  const glm::dvec3 t = c_.translation - c_.start_translation;
  for (std::uint32_t f = 0; f < p.mesh.triangles.size(); ++f) {
    const auto own = face_plane(c_.scene, p.first_face + f);
    if (!own || glm::dot(own->normal, n) > -1.0 + 1e-9) continue;
    bool flush = true;
    for (int k = 0; k < 3 && flush; ++k)
      flush = std::abs(glm::dot(n, p.world_vertex(p.mesh.triangles[f][k]) + t - plane->point)) <= slack;
    if (!flush) continue;
    m.kind = MateKind::Planar;
    m.axis = n;
    m.point = plane->point;
    m.part_face = f;
    const FaceRef on = c_.scene.face(*c_.current_face);
    m.other = c_.scene.parts[on.part].name;
    m.other_face = on.triangle;
    m.clearance = 0.0;
    return m;
  }
  return std::nullopt;
}

}  // namespace ofs
