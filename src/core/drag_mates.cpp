// DragSession's mates (issue 16; geometry/mate.h): the mate a drag ends in, read from its exact
// contact, and the constraint a recorded mate puts on the next drag of the part until the user
// pulls it out (tuning::kBreakawayPx).
#include <algorithm>
#include <cmath>

#include "geometry/tolerance.h"
#include "src/core/drag_session.h"
#include "src/core/drag_tuning.h"
#include "src/core/guided_slide.h"

namespace ofs {

using namespace tuning;

// At the press: the scene's mate of the part (the last recorded), if mates are on. Axial: the
// fit's line is the channel the drag starts in (follow_channel keeps the part on it and lets it
// go at the breakaway); pocket: held (hold_by_mate); planar: kept to the plane while it rests
// on the other part (planar_mate_step).
void DragSession::apply_mate_at_press() {
  if (!options_.mates) return;
  const std::vector<std::size_t> own = mates_of(scene_.mates, scene_.parts[part_].name);
  if (own.empty()) return;
  const Mate& m = scene_.mates[own.back()];
  const auto other = scene_.find_part(m.other);
  if (!other) return;
  if (m.kind == MateKind::Planar) {
    // The other part's index in the static set (not the mover, nor one of its riders).
    const auto at = std::find(static_parts_.begin(), static_parts_.end(), *other);
    if (at == static_parts_.end()) return;
    const std::size_t k = static_cast<std::size_t>(at - static_parts_.begin());
    if (m.other_face >= scene_.parts[*other].mesh.triangles.size()) return;
    // A mate that no longer holds (the other part moved away since) constrains nothing.
    if (classify_part(*exact_mover_, translation_, *exact_static_, k) == Relation::Separate) return;
    mate_other_k_ = k;
    mate_face_ = scene_.parts[*other].first_face + m.other_face;
  }
  mate_at_press_ = m;
  if (m.kind == MateKind::Axial) channel_ = m.axis;
}

// A planar mate at the press: the part keeps to the mate's plane, on the other part's face,
// while it still touches that part; a move that would penetrate stops at the obstacle (no
// pop, no change of surface). The mate is released when the cursor is kBreakawayPx from the
// grab point (the user pulls it off) or the part no longer touches the other part (slid off
// its edge): that step and the rest take the usual rules.
std::optional<DragStep> DragSession::planar_mate_step(const Ray& ray) {
  if (!mate_at_press_ || mate_released_ || mate_at_press_->kind != MateKind::Planar) return std::nullopt;
  const glm::dvec3 n = mate_at_press_->axis;
  const auto t1 = move_on_plane(n, ray);
  if (!t1 || std::abs(glm::dot(n, ray.direction)) < kGrazing) return std::nullopt;  // edge-on: the usual rules
  DragStep step;
  step.mode = StepMode::Surface;
  step.moves = "plane mate";
  glm::dvec3 t2 = *t1;
  if (move_blocked(translation_, t2)) {
    t2 = stop_at_obstacle(translation_, t2, n);
    step.moves += " stopped";
  }
  const bool touching = classify_part(*exact_mover_, t2, *exact_static_, mate_other_k_) != Relation::Separate;
  const bool pulled = glm::length(ray_offset(ray, grab_point(t2))) > kBreakawayPx * pixel_size_at(t2, ray);
  if (!touching || pulled) {
    mate_released_ = true;
    return std::nullopt;
  }
  step.surface_face = current_face_ = mate_face_;
  step.translation = t2;
  return step;
}

// A pocket mate holds the part while the cursor stays within kBreakawayPx of its grab point;
// beyond that it is released and the usual rules take over. An axial mate is released when the
// channel lets the part go (pulled off its line, or out of the fit).
bool DragSession::hold_by_mate(const Ray& ray) {
  if (!mate_at_press_ || mate_released_ || mate_at_press_->kind == MateKind::Planar) return false;
  if (mate_at_press_->kind == MateKind::Axial) {
    if (!channel_) mate_released_ = true;
    return false;
  }
  const glm::dvec3 g = grab_point(translation_);
  if (glm::length(ray_offset(ray, g)) <= kBreakawayPx * pixel_size_at(translation_, ray)) return true;
  mate_released_ = true;
  return false;
}

std::optional<Mate> DragSession::mate() const {
  const Part& p = scene_.parts[part_];
  glm::dvec3 centre = 0.5 * (rest_box_.min + rest_box_.max) + (translation_ - start_translation_);
  // The part it is mated to: the nearest (touching, or across a loose fit's gap).
  const ClosestPoints c = closest_points(*exact_mover_, translation_, *exact_static_);
  if (!std::isfinite(c.distance)) return std::nullopt;
  Mate m;
  m.part = p.name;
  m.other = scene_.parts[scene_.face(c.static_face).part].name;
  m.clearance = c.distance;
  if (channel_) {
    m.kind = MateKind::Axial;
    m.axis = *channel_;
    m.point = centre;
    return m;
  }
  if (pinned_last_) {
    // A pocket is one part's: pinned by three or more contacts all of one other part (a bolt
    // seated in a blind hole); a part stopped among several (a tray against a cabinet on a
    // table) is not mated.
    std::size_t touching = 0;
    for (const PartContact& pc : part_contacts(*exact_mover_, translation_, *exact_static_))
      if (pc.relation != Relation::Separate) ++touching, m.other = scene_.parts[pc.scene_part].name;
    if (touching != 1) return std::nullopt;
    m.kind = MateKind::Pocket;
    m.point = centre;
    return m;
  }
  // Planar: resting in contact on the movement surface with a face flush on its plane.
  if (last_relation_ != Relation::Contact || !current_face_) return std::nullopt;
  const auto plane = face_plane(scene_, *current_face_);
  if (!plane) return std::nullopt;
  const glm::dvec3 n = plane->normal;
  const double size = glm::length(rest_box_.max - rest_box_.min);
  const double slack = tolerance_along(tolerance_, n) + 1e-9 * size;
  const glm::dvec3 t = translation_ - start_translation_;
  for (std::uint32_t f = 0; f < p.mesh.triangles.size(); ++f) {
    const auto own = face_plane(scene_, p.first_face + f);
    if (!own || glm::dot(own->normal, n) > -1.0 + 1e-9) continue;
    bool flush = true;
    for (int k = 0; k < 3 && flush; ++k)
      flush = std::abs(glm::dot(n, p.world_vertex(p.mesh.triangles[f][k]) + t - plane->point)) <= slack;
    if (!flush) continue;
    m.kind = MateKind::Planar;
    m.axis = n;
    m.point = plane->point;
    m.part_face = f;
    const FaceRef on = scene_.face(*current_face_);
    m.other = scene_.parts[on.part].name;
    m.other_face = on.triangle;
    m.clearance = 0.0;
    return m;
  }
  return std::nullopt;
}

}  // namespace ofs
