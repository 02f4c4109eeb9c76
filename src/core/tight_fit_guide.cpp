// The tight-fit guide's stages in the OFS step: what the last step left to go on with, the fit
// before the plane move, and after the check the settling of a free move or the rules of a
// blocked one (the slides are in tight_fit_slides.cpp).
#include "src/core/tight_fit_guide.h"

#include <cmath>

#include "src/core/channel.h"
#include "src/core/drag_tuning.h"
#include "src/core/guided_slide.h"

namespace ofs {

using namespace tuning;

// One step's guidance in progress: its input, what it did, and what its accepted slides met
// (from which a channel may be recognised after the step).
struct TightFitGuide::Step {
  explicit Step(const StepIn& i) : in(i) {}
  const StepIn& in;
  Outcome out;
  std::optional<FacePlane> surface_plane;  // the movement surface's exact plane (none in free space)
  std::vector<glm::dvec3> surface_normal;  // its normal: a deepening that slides only on it is a skate
  std::vector<glm::dvec3> met, lines;      // the accepted slides' contact normals and motions
  bool pinned_now = false;
  void add(Move m) { out.moves.push_back(m); }
  // The work budget (DragOptions::step_work_budget) spent: a slide it stopped, or a refinement
  // not run for it, ends the step's guidance (DragStep::cut).
  void cut_here() {
    if (!out.cut) add(Move::Cut), out.cut = true;
  }
};

TightFitGuide::SlideRequest TightFitGuide::request(const glm::dvec3& from, const glm::dvec3& goal, SlideKind kind,
                                                   const std::vector<glm::dvec3>& supports) {
  SlideRequest rq;
  rq.from = from;
  rq.goal = goal;
  rq.kind = kind;
  rq.supports = supports;
  return rq;
}

void TightFitGuide::forget() {
  channel_.reset();
  pin_memo_.reset();
  chain_memo_.reset();
  resume_.reset();
  pinned_last_ = false;
  guided_last_ = false;
}

bool TightFitGuide::carry_over(const glm::dvec3& pose, glm::dvec2 pixel) {
  resume_now_.reset();
  if (resume_ && resume_->pixel == pixel && resume_->at == pose) resume_now_ = std::move(resume_);
  resume_.reset();
  fit_tried_ = false;  // the fit at this step's pose: not looked for yet
  chain_now_ = std::move(chain_memo_);
  chain_memo_.reset();
  if (chain_now_ && !(chain_now_->pose == pose && chain_now_->pixel == pixel)) chain_now_.reset();
  return resume_now_.has_value();
}

std::optional<TightFitGuide::Held> TightFitGuide::follow_fit(const glm::dvec3& from, const Ray& ray, bool hovering) {
  if (auto along = follow_channel(from, ray)) return Held{*along, false};
  // A part left hovering on its surface (a shaft's tip in a hole's chamfered mouth) may be at
  // the mouth of a fit: centred and taken in before the plane move carries it off.
  if (hovering)
    if (auto along = fit_into(from, ray)) return Held{*along, true};
  return std::nullopt;
}

// A slide of this step: its contacts and motion are kept for the channel recognition; one the
// step's budget cut is kept (resume_) for the next step at this pixel to go on with.
TightFitGuide::SlideOutcome TightFitGuide::run_slide(Step& s, const SlideRequest& rq) {
  const glm::dvec3 aim = rq.chain && rq.going_on.legs > 0 ? rq.going_on.goal : rq.goal;
  SlideOutcome r = slide(rq, s.in.ray);
  if (!r.to) return r;
  const std::size_t met_before = s.met.size();
  s.met.insert(s.met.end(), r.met.begin(), r.met.end());
  s.lines.push_back(*r.to - rq.from);
  s.add(rq.kind == SlideKind::Approach ? Move::Approach : rq.kind == SlideKind::Pull ? Move::Pull : Move::Deepen);
  if (r.cut) {
    s.cut_here();
    // Deepen and pull keep every contact they met; the approach only those it slides along.
    std::vector<glm::dvec3> held;
    if (rq.kind != SlideKind::Approach) held.assign(s.met.begin() + std::ptrdiff_t(met_before), s.met.end());
    resume_ = Resume{Resume::Slide, *r.to, s.in.pixel, rq.kind, aim, held, std::nullopt, {}};
  }
  return r;
}

const std::optional<glm::dvec3>& TightFitGuide::fit_here(const glm::dvec3& from, const Ray& ray) {
  if (!fit_tried_) fitted_ = fit_into(from, ray), fit_tried_ = true;
  return fitted_;
}

// After a move that rests on something: a snap blocked short of a fit (a shaft over its hole,
// off-axis by a pixel) slides on; resting on the plain (unchamfered) mouth of a round fit,
// which nothing guides it into, it is centred on the bore's axis and goes down it. snap: the
// snap that brought the part to t, if one did; the deepening starts from its contact. A part
// the snap rested on its surface (its contact along the surface's normal), with nothing rising
// above that surface within the slide's reach (skate_only), could only skate: no deepening is
// tried.
void TightFitGuide::settle(Step& s, glm::dvec3& t, const std::optional<Impact>& snap) {
  if (s.out.cut) return;
  if (c_.over_budget()) {  // left for the next step at this pixel
    s.cut_here();
    resume_ = Resume{Resume::Settle, t, s.in.pixel, SlideKind::Deepen, glm::dvec3(0.0), {}, snap, {}};
    return;
  }
  const bool rests =
      snap && s.surface_plane && glm::length(glm::cross(snap->normal, s.surface_plane->normal)) <= kOrthogonal;
  std::optional<glm::dvec3> slid;
  if (!(rests && skate_only(t, s.in.ray, *s.surface_plane, snap->normal))) {
    SlideRequest rq = request(t, t + 2.0 * c_.scene_size * s.in.ray.direction, SlideKind::Deepen, s.surface_normal);
    if (snap) rq.known_contacts = {snap->normal};
    slid = run_slide(s, rq).to;
  }
  if (slid)
    t = *slid;
  else if (auto dropped = drop_into(t, s.in.ray))
    t = *dropped, s.add(Move::FitSnap);
}

// The last step's guidance, cut by the work budget where it left the part, goes on.
void TightFitGuide::resume_cut(Step& s, glm::dvec3& t2) {
  const Resume& r = *resume_now_;
  switch (r.what) {
    case Resume::Slide: {
      // The cut slide goes on; an approach or a pull that ends here settles as it would have.
      // Where it gets nowhere it had ended: the step keeps the pose.
      SlideRequest rq = request(s.in.from, r.goal, r.kind);
      rq.known_contacts = r.held;
      rq.continuation = true;
      if (auto to = run_slide(s, rq).to) {
        t2 = *to;
        if (r.kind != SlideKind::Deepen) settle(s, t2);
      }
      break;
    }
    case Resume::Settle: settle(s, t2, r.snap); break;
    case Resume::Channel: maybe_enter_channel(r.lines, t2, s.in.ray); break;
  }
}

TightFitGuide::Outcome TightFitGuide::guide(const StepIn& in) {
  Step s(in);
  glm::dvec3 t2 = in.to;
  if (in.surface_face) s.surface_plane = face_plane(c_.scene, *in.surface_face);
  if (s.surface_plane) s.surface_normal.push_back(s.surface_plane->normal);
  if (resume_now_)
    resume_cut(s, t2);
  else if (!in.blocked && in.on_surface)
    settle(s, t2, in.snap);
  if (in.blocked) resolve_blocked(s, t2);
  if (!s.pinned_now) pin_memo_.reset();
  pinned_last_ = s.pinned_now;
  recognise_channel(s, t2);
  s.out.translation = t2;
  return s.out;
}

// On a float32 surface the plane move may cross a neighbouring facet by its rounding: lifted off
// and set down on the facet under it, it goes on as an unblocked move. A fit at its position (a
// shaft at its hole's plain mouth) comes first, as in the blocked move's rules (whose first, the
// pin memo, does not apply to a part that was not pinned here).
bool TightFitGuide::lifted_off_facet(const glm::dvec3& from, glm::dvec3& to, const Ray& ray,
                                     std::uint32_t surface_face) {
  const std::optional<FacePlane> plane = face_plane(c_.scene, surface_face);
  if (!plane || !(c_.tolerance > 0.0) || (pin_memo_ && pin_memo_->pose == from) || chain_now_ || fit_here(from, ray))
    return false;
  const glm::dvec3& sn = plane->normal;
  const auto down = lift_off_facets(from, to, glm::dot(sn, ray.direction) < 0.0 ? sn : -sn);
  if (down) to = *down;
  return down.has_value();
}

// After a step that slid: a channel recognised from the slides' contact normals and motion
// (the line the normals agree on, else the last slide's motion), unless the budget is spent.
void TightFitGuide::recognise_channel(Step& s, const glm::dvec3& t2) {
  if (s.lines.empty() || s.out.cut) return;
  std::vector<glm::dvec3> candidates;
  if (auto u = channel_axis(s.met)) candidates.push_back(*u);
  candidates.push_back(s.lines.back());
  if (c_.over_budget()) {  // left for the next step at this pixel
    s.cut_here();
    resume_ =
        Resume{Resume::Channel, t2, s.in.pixel, SlideKind::Approach, glm::dvec3(0.0), {}, std::nullopt, candidates};
    return;
  }
  maybe_enter_channel(candidates, t2, s.in.ray, false, s.met);
}

// A blocked move's rules, in order; the first that applies ends them. The pin memo (pinned
// here last step and pushed the same way: the same contacts hold it), the fit at the last pose
// (centred by flush faces, then in), the approach (sliding toward the move's goal along a fit),
// the pull (toward the cursor, guided by a fit), the deepening (on along the ray, held by the
// cursor), pinned (seated in a pocket), else the pop (s.out.pop: the caller takes it). Their
// slides share a budget of their own, counted from here: past it the part stays where it was
// (moves "kept cut") and the next step at this pixel goes on at the rule it stopped in.
void TightFitGuide::resolve_blocked(Step& s, glm::dvec3& t2) {
  const StepIn& in = s.in;
  const glm::dvec3& t_prev = in.from;
  // The approach may slide along the surface the part was on, or the one the raster chose for
  // this step (a chamfer leading into a hole), but a wall in the way means a pop.
  std::vector<glm::dvec3> supports;
  if (in.prev_face)
    if (auto plane = face_plane(c_.scene, *in.prev_face)) supports.push_back(plane->normal);
  if (s.surface_plane) supports.push_back(s.surface_plane->normal);
  const bool cursor_near =
      glm::length(ray_offset(in.ray, c_.grab_point(t_prev))) <= kBreakawayPx * c_.pixel_size_at(t_prev, in.ray);
  const glm::dvec3 push = t2 - t_prev;
  const bool same_push = pin_memo_ && pin_memo_->pose == t_prev && push != glm::dvec3(0.0) &&
                         glm::dot(glm::normalize(push), pin_memo_->push) > kSamePushCos;
  // The last rule, the pop, is worked out meanwhile on the second core: no rule before it
  // changes its inputs (each that applies ends the chain), and it is abandoned when one applies.
  // Where the last blocked step was guided by the fit or the approach (a part sliding over a
  // curved surface), it is started only once the approach fails: most such steps end there, and
  // the pop's start and abandonment cost them a few percent.
  const bool guided_last = guided_last_;
  guided_last_ = false;
  if (!(same_push && cursor_near) && !guided_last) in.start_pop();
  // The rules' slides under their budget (ChainMemo): a chain the budget stopped at this pose
  // and pixel goes on at the rule it stopped in.
  int first_rule = 1, cut_rule = 0;
  SlideProgress progress;
  bool pinned = false, pinned_deeper = false;
  if (chain_now_) first_rule = chain_now_->rule, progress = chain_now_->slide, pinned = chain_now_->pinned;
  bool chain_slid = false;
  const std::uint64_t budget = c_.options.step_work_budget;
  const std::uint64_t chain_until = budget ? exact_stats().work() + budget : 0;
  auto chain_over = [&] { return chain_until != 0 && exact_stats().work() >= chain_until; };
  // Rule k's slide: not run before the rule the chain goes on at, nor once an earlier rule of
  // this step has spent the rules' budget (every step runs at least one leg: the chain gets on).
  auto chain_slide = [&](int rule, SlideRequest rq) -> std::optional<SlideOutcome> {
    if (cut_rule || rule < first_rule) return std::nullopt;
    if (chain_slid && chain_over()) {
      cut_rule = rule;
      return std::nullopt;
    }
    chain_slid = true;
    rq.chain = true;
    rq.stop_until = chain_until;
    rq.going_on = progress;
    SlideOutcome r = run_slide(s, rq);
    progress = r.unfinished;
    if (!r.to && progress.legs > 0) cut_rule = rule;
    return r;
  };
  const Ray& ray = in.ray;
  auto approach = [&]() -> std::optional<glm::dvec3> {
    const auto r = chain_slide(1, request(t_prev, t2, SlideKind::Approach, supports));
    if (!r) return std::nullopt;
    pinned = r->pinned;
    return r->to;
  };
  auto pull = [&]() -> std::optional<glm::dvec3> {
    in.start_pop();
    const auto r = chain_slide(2, request(t_prev, t_prev - ray_offset(ray, c_.grab_point(t_prev)), SlideKind::Pull));
    return r ? r->to : std::nullopt;
  };
  auto deepen = [&]() -> std::optional<glm::dvec3> {
    const auto r = chain_slide(
        3, request(t_prev, t_prev + 2.0 * c_.scene_size * ray.direction, SlideKind::Deepen, s.surface_normal));
    if (!r) return std::nullopt;
    pinned_deeper = r->pinned;
    return r->to;
  };
  if (same_push && cursor_near) {
    t2 = t_prev;
    s.add(Move::Pinned);
    s.pinned_now = true;
  } else if (!chain_now_ && fit_here(t_prev, ray)) {
    t2 = *fitted_;  // centred by flush faces (a shaft at its hole's mouth), then in
    s.add(Move::FitChannel);
    guided_last_ = true;
  } else if (auto slid = approach()) {
    t2 = *slid;
    settle(s, t2);
    guided_last_ = true;
  } else if (auto pulled = pull()) {
    t2 = *pulled;  // toward the cursor, guided by a fit (a steep view of a chamfer)
    settle(s, t2);
  } else if (auto deeper = cursor_near ? deepen() : std::nullopt) {
    // The plane's move is blocked, but the part can go on along the ray (a shaft in its hole).
    // Not when the cursor has jumped away from it (a quick move over a bumpy surface): deepened
    // along the new ray from where it was, it would stay that far from the cursor; it pops.
    t2 = *deeper;
  } else if (cut_rule) {
    // The budget stopped the rules before one applied: the part stays where it was, and the
    // next step goes on with them (ChainMemo).
    t2 = t_prev;
    s.add(Move::Kept);
    s.cut_here();
    chain_memo_ = ChainMemo{t_prev, in.pixel, cut_rule, progress, pinned};
  } else if ((pinned || pinned_deeper) && cursor_near) {
    t2 = t_prev;  // seated in a pocket (a bolt home in its hole): pushing on does not pop it out
    s.add(Move::Pinned);
    s.pinned_now = true;
    if (push != glm::dvec3(0.0)) pin_memo_ = PinMemo{t_prev, glm::normalize(push)};
  } else {
    in.start_pop();
    s.out.pop = true;  // the paper's pop, onto a supporting surface, else stopped at the obstacle
  }
}

}  // namespace ofs
