// One drag: the press's context, one technique's step per mouse event, and the exact
// classification, clearance and accounting of every step.
#include "src/core/drag_session.h"

#include <algorithm>

#include "geometry/error.h"
#include "src/core/depth_stops.h"
#include "src/core/step_clock.h"

namespace ofs {

const char* to_string(StepMode m) {
  switch (m) {
    case StepMode::Surface: return "surface";
    case StepMode::Free: return "free";
    case StepMode::Popped: return "popped";
  }
  return "?";
}

const char* to_string(Move m) {
  switch (m) {
    case Move::Plane: return "plane";
    case Move::Free: return "free";
    case Move::Resume: return "resume";
    case Move::Snap: return "snap";
    case Move::Approach: return "approach";
    case Move::Pull: return "pull";
    case Move::Deepen: return "deepen";
    case Move::FitSnap: return "fit snap";
    case Move::FitChannel: return "fit channel";
    case Move::Channel: return "channel";
    case Move::Pinned: return "pinned";
    case Move::Landed: return "landed";
    case Move::Stopped: return "stopped";
    case Move::Popped: return "popped";
    case Move::Kept: return "kept";
    case Move::Cut: return "cut";
    case Move::MatePlane: return "plane mate";
    case Move::MateHeld: return "mate held";
    case Move::Held: return "held";
    case Move::Out: return "out";
    case Move::Fit: return "fit";
  }
  return "?";
}

std::string moves_text(const std::vector<Move>& moves) {
  std::string s;
  for (Move m : moves) s += (s.empty() ? "" : " ") + std::string(to_string(m));
  return s;
}

bool DragStep::has(Move m) const { return std::find(moves.begin(), moves.end(), m) != moves.end(); }

DragSession::DragSession(const Scene& scene, Renderer& renderer, std::size_t part, const Camera& camera,
                         const Viewport& viewport, glm::dvec2 press, const DragOptions& options)
    : c_(scene, renderer, part, camera, viewport, press, options),
      mates_(c_),
      technique_(make_technique(options.technique, c_, mates_)) {}

DragSession::~DragSession() = default;

void DragSession::set_technique(const Technique& t) {
  if (t.name() == c_.options.technique.name()) return;  // the same: its memos stay
  check_keep_clearance(c_.options.keep_clearance, t, c_.options.collision);
  mates_.release();  // the press's mate constrained the drag it began; the user took the part out
  technique_ = make_technique(t, c_, mates_);
  c_.options.technique = t;
  c_.current_face.reset();  // the new technique starts from the pose alone (a lift leaves the surface)
  last_cut_ = false;        // a cut guidance is the old technique's
}

void DragSession::place(const glm::dvec3& t) {
  mates_.release();  // put elsewhere along the ray: the press's mate no longer holds it
  c_.translation = t;
  c_.current_face.reset();
  c_.last_relation = c_.relation_at(t);
  technique_->placed();
  last_cut_ = false;
}

DragSession::DepthPop DragSession::depth_pop(int steps) {
  const glm::dvec3 dir = c_.ray_at(c_.prev_pixel).direction;
  const glm::dvec3 t = c_.translation;
  const std::vector<glm::dvec3> stops = depth_stops(*c_.exact_mover, *c_.exact_static, t, dir, c_.scene_size);
  DepthPop out;
  out.count = int(stops.size());
  if (stops.empty() || steps == 0) return out;
  int i = nearest_stop(stops, t, dir);
  const double along = glm::dot(t - stops[i], dir);
  // At a stop (to rounding: the stops are recomputed from the pose now, which may differ from
  // the stop it came from by an ulp), the wheel goes to the neighbour; from a pose between
  // stops, to the nearest stop on the wheel's side.
  const bool at_stop = glm::length(t - stops[i]) <= 1e-9 * c_.scene_size;
  if (at_stop || (steps > 0) == (along > 0.0)) i += steps;
  if (at_stop && (i < 0 || i >= out.count)) return out;
  i = std::clamp(i, 0, out.count - 1);
  place(stops[i]);
  out.stop = i;
  return out;
}

std::vector<DragStep> DragSession::catch_up(int max_steps) {
  std::vector<DragStep> steps;
  while (last_cut_ && int(steps.size()) < max_steps) steps.push_back(update(c_.prev_pixel));
  return steps;
}

void DragSession::commit(Scene& scene) const {
  const std::optional<Mate> ends_in = mate();  // read before the pose is written (the scene may be the session's)
  for (std::size_t r : c_.riders) scene.parts[r].translation = rider_translation(r);
  scene.parts[c_.part].translation = c_.translation;
  replace_mates(scene.mates, scene.parts[c_.part].name, ends_in);
}

DragStep DragSession::update(glm::dvec2 pixel) {
  const auto step_start = Clock::now();
  c_.check_pixel(pixel);
  const Ray ray = c_.ray_at(pixel);
  const ExactStats q0 = exact_stats();
  c_.step_work_until = c_.options.step_work_budget ? q0.work() + c_.options.step_work_budget : 0;
  StepTimings tm;
  DragStep step = technique_->step(ray, pixel, tm);
  c_.translation = step.translation;
  c_.prev_pixel = pixel;
  last_cut_ = step.cut;
  // The exact classification of the result: the technique's own check when it is exact; with
  // the framebuffer check it is the ground truth reported beside it, and not timed.
  const double total_before_truth = ms_since(step_start);
  const auto truth_start = Clock::now();
  step.relation = c_.last_relation = c_.relation_at(c_.translation);
  if (c_.stuck && c_.engaged_at(c_.translation).empty()) c_.stuck = false;
  if (c_.options.report_engaged) step.engaged = c_.engaged_at(c_.translation);
  if (c_.options.collision == CollisionCheck::Exact) tm.check_ms += ms_since(truth_start);
  if (c_.options.clearance) {
    const auto clearance_start = Clock::now();
    step.clearance = clearance_at(c_.scene, *c_.exact_mover, c_.translation, *c_.exact_static, c_.tolerance,
                                  !c_.stored.empty(), step.relation);
    tm.clearance_ms = ms_since(clearance_start);
  }
  step.pixel = pixel;
  step.translation = c_.translation - c_.start_translation;
  tm.total_ms =
      c_.options.collision == CollisionCheck::Exact ? ms_since(step_start) : total_before_truth + tm.clearance_ms;
  step.timings = tm;
  step.queries = exact_stats() - q0;
  return step;
}

}  // namespace ofs
