// The OFS step, stage by stage in the paper's order (DESIGN.md, "The drag step").
#include "src/core/ofs_technique.h"

#include "src/core/plane_move.h"
#include "src/core/step_clock.h"

namespace ofs {

OfsTechnique::OfsTechnique(DragContext& c, DragMates& mates)
    : c_(c), mates_(mates), pop_(c), guide_(c), keep_clearance_(c, pop_) {
  if (auto axis = mates.axial_channel()) guide_.start_in_channel(*axis);
}

OfsTechnique::~OfsTechnique() = default;

std::optional<DragStep> OfsTechnique::constrained_step(const Ray& ray, bool resuming, StepTimings& tm) {
  if (resuming) return std::nullopt;
  const auto held_start = Clock::now();
  // A planar mate keeps the part to its plane (src/core/drag_mates.h).
  if (auto mated = mates_.planar_step(ray, pop_)) {
    tm.move_ms = ms_since(held_start);
    return mated;
  }
  // In a channel, along its line; hovering over a fit's mouth, centred into it.
  const bool hovering = c_.last_relation == Relation::Separate && c_.current_face;
  if (auto held = guide_.follow_fit(c_.translation, ray, hovering)) {
    DragStep step;
    step.mode = StepMode::Surface;
    step.surface_face = c_.current_face;
    step.translation = held->translation;
    step.moves = {held->fitted ? Move::FitChannel : Move::Channel};
    tm.move_ms = ms_since(held_start);
    return step;
  }
  return std::nullopt;
}

glm::dvec3 OfsTechnique::take_pop(const PopOutcome& out, DragStep& step) {
  switch (out.kind) {
    case PopOutcome::Landed:  // onto a supporting surface in front
      step.moves.push_back(Move::Landed);
      step.mode = StepMode::Popped;
      step.surface_face = c_.current_face = out.face;
      break;
    case PopOutcome::Stopped:  // at the obstacle, on its surface
      step.moves.push_back(Move::Stopped);
      step.surface_face = c_.current_face = out.face;
      break;
    case PopOutcome::Popped:  // no surface to land on: just in front of what was hit, along the ray
      step.moves.push_back(Move::Popped);
      step.mode = StepMode::Popped;
      break;
    case PopOutcome::Kept:  // nowhere to go along this ray: the last valid pose
      step.moves.push_back(Move::Kept);
      break;
  }
  return out.translation;
}

DragStep OfsTechnique::step(const Ray& ray, glm::dvec2 pixel, StepTimings& tm) {
  // A pocket mate holds the part until the cursor pulls it out.
  if (mates_.hold(ray, guide_.channel().has_value())) {
    DragStep step;
    step.translation = c_.translation;
    step.mode = StepMode::Surface;
    step.surface_face = c_.current_face;
    step.moves = {Move::MateHeld};
    return step;
  }
  if (c_.options.keep_clearance > 0.0) return keep_clearance_.step(ray, pixel, tm);
  const glm::dvec3 t_prev = c_.translation;
  const std::optional<std::uint32_t> prev_face = c_.current_face;
  const auto held_start = Clock::now();
  // 0. The guidance the last step's budget cut, at this pose and pixel (the mouse rests): this
  //    step goes on with it, with no raster and no new plane move.
  const bool resuming = guide_.carry_over(t_prev, pixel);
  // 1. Constrained by what the part is in: a mate's plane, a channel, a fit at its mouth.
  if (auto held = constrained_step(ray, resuming, tm)) return *held;
  const double held_ms = ms_since(held_start);  // (the failed attempts count as move time)
  // 2-4. The back-face image, the movement surface chosen from it, the move on its plane.
  PlaneMove mv;
  if (resuming) {
    mv.translation = t_prev;
    mv.mode = c_.current_face ? StepMode::Surface : StepMode::Free;
    mv.face = c_.current_face;
  } else {
    mv = plane_move(c_, pop_, ray, pixel, tm);
  }
  DragStep step;
  step.mode = mv.mode;
  step.surface_face = mv.face;
  step.moves = {resuming ? Move::Resume : mv.mode == StepMode::Free ? Move::Free : Move::Plane};
  const auto move_start = Clock::now();
  // 5. The check (exact, or the framebuffer method under --collision framebuffer; the snap, the
  //    slides and the pop stay exact either way). The exact check also looks at poses on the way
  //    of a long move: a quick mouse jump does not carry the part through the table.
  //    On a float32 surface a move may cross a neighbouring facet by its rounding: lifted off it
  //    and set down, it is not blocked.
  const bool on_surface = mv.mode == StepMode::Surface;
  glm::dvec3 to = mv.translation;
  bool blocked = !resuming && !c_.stuck && c_.move_blocked(t_prev, to);
  if (blocked && on_surface && guide_.lifted_off_facet(t_prev, to, ray, *mv.face)) blocked = false;
  tm.check_ms += ms_since(move_start);
  //    The paper's snap: on along the ray until the part would penetrate (its contact holds it).
  std::optional<Impact> snap;
  if (!resuming && !blocked && on_surface) {
    snap = c_.snap_along(to, ray);
    if (snap) to = snap->translation, step.moves.push_back(Move::Snap);
  }
  // 6. The tight-fit guide: a free move on a surface settled, a blocked one's rules.
  // 7. The pop, where no rule resolves a blocked move, worked out ahead on the second core.
  std::optional<PopAhead> pop_ahead;
  TightFitGuide::StepIn in{ray, pixel, t_prev, to, blocked, snap, on_surface, prev_face, mv.face, {}};
  auto start_pop = [&] {
    if (pop_ahead) return;
    if (!side_) side_ = std::make_unique<SideThread>();
    pop_ahead.emplace(pop_, *side_, t_prev, mv.translation, mv.back, mv.so, ray, prev_face ? prev_face : mv.face);
  };
  in.start_pop = [&start_pop] { start_pop(); };  // one reference: no allocation a step
  const TightFitGuide::Outcome guided = guide_.guide(in);
  step.moves.insert(step.moves.end(), guided.moves.begin(), guided.moves.end());
  step.cut = guided.cut;
  step.translation = guided.pop ? take_pop(pop_ahead->take(), step) : guided.translation;
  tm.move_ms = held_ms + ms_since(move_start);
  return step;
}

}  // namespace ofs
