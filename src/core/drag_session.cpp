// One drag: the paper's sections 4-5 step by step, with the exact core deciding the pose.
#include "src/core/drag_session.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>

#include "geometry/error.h"
#include "geometry/raycast.h"
#include "geometry/tolerance.h"
#include "src/core/channel.h"
#include "src/core/drag_tuning.h"
#include "src/core/step_clock.h"
#include "src/core/fit_snap.h"
#include "src/core/guided_slide.h"
#include "src/core/ride_along.h"
#include "src/core/surface_choice.h"

namespace ofs {

using namespace tuning;

namespace {

std::string pixel_text(glm::dvec2 p) {
  auto num = [](double v) {
    std::string s = std::to_string(v);
    s.erase(s.find_last_not_of('0') + 1);
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  };
  return "(" + num(p.x) + "," + num(p.y) + ")";
}

}  // namespace

const char* to_string(StepMode m) {
  switch (m) {
    case StepMode::Surface: return "surface";
    case StepMode::Free: return "free";
    case StepMode::Popped: return "popped";
  }
  return "?";
}

DragSession::DragSession(const Scene& scene, Renderer& renderer, std::size_t part, const Camera& camera,
                         const Viewport& viewport, glm::dvec2 press, const DragOptions& options)
    : scene_(scene), renderer_(renderer), part_(part), camera_(camera), viewport_(viewport), options_(options) {
  const auto t0 = Clock::now();
  if (part >= scene.parts.size()) throw Error("part index " + std::to_string(part) + " is out of range");
  camera_.validate();
  check_pixel(press);
  start_translation_ = translation_ = scene.parts[part].translation;
  const Ray press_ray = ray_at(press);
  auto hit = raycast_part(scene, part, press_ray, glm::dvec3(0.0), ray_span_kept(press_ray, options.section));
  if (!hit)
    throw Error("the press at pixel " + pixel_text(press) + " misses part '" + scene.parts[part].name + "'");
  grab_press_ = hit->point;
  prev_pixel_ = press;

  tolerance_ = options.tolerance ? *options.tolerance : default_tolerance(scene);
  if (!(options.keep_clearance >= 0.0) || !std::isfinite(options.keep_clearance))
    throw Error("keep-clearance must be a finite length >= 0, got " + std::to_string(options.keep_clearance));
  if (options.keep_clearance > 0.0 &&
      (options.technique.kind != TechniqueKind::Ofs || options.collision != CollisionCheck::Exact))
    throw Error("keep-clearance needs the ofs technique with the exact check");
  // The ride-along group (src/core/ride_along.h): with the exact check only (the framebuffer
  // method checks one part's image).
  if (options.group && options.collision == CollisionCheck::Exact)
    // A hidden part never rides along: the user cannot see it go (it stays, and still collides).
    riders_ = options.riders ? *options.riders : find_riders(scene, part, options.up, tolerance_, options.hidden);
  for (std::size_t r : riders_)
    if (r >= scene.parts.size() || r == part) throw Error("rider index " + std::to_string(r) + " is not another part");
  std::vector<bool> include(scene.parts.size(), true);
  include[part] = false;
  for (std::size_t r : riders_) include[r] = false;
  for (std::size_t i = 0; i < scene.parts.size(); ++i)
    if (include[i]) static_parts_.push_back(i);
  // The moving part: the dragged one, or the group as one part (translated by the same delta).
  mover_part_ = riders_.empty() ? scene.parts[part] : group_part(scene, part, riders_);
  // The exact structures are built on a second thread while this one renders the static
  // front image (GL stays on the thread that owns the context); the scene is only read.
  // (Building first and rendering after was tried: at 1M static triangles it is faster in a
  // fresh process, 372 vs 535 ms, and slower after other large drags, 690 vs 565 ms, where the
  // build waits on page faults and the kernel's huge-page compaction, which the render overlaps.)
  // The static set first, into its member (which outlives everything here): the fit snap's
  // set-up (O(mover triangles)) needs its object only, and runs here while the mover's
  // structure is built there.
  std::promise<const ExactStatic*> static_built;
  std::future<const ExactStatic*> static_ready = static_built.get_future();
  if (options.mover && options.mover->triangle_count() != mover_part_.triangle_count())
    throw Error("drag options: the given mover structure has " + std::to_string(options.mover->triangle_count()) +
                " triangles, the moving part " + std::to_string(mover_part_.triangle_count()));
  auto exact_build = std::async(std::launch::async, [this, &scene, &static_built, &options] {
    try {
      exact_static_ = std::make_unique<ExactStatic>(scene, static_parts_);
    } catch (...) {
      static_built.set_exception(std::current_exception());
      throw;
    }
    static_built.set_value(exact_static_.get());
    return options.mover ? options.mover : std::shared_ptr<const ExactMover>(std::make_shared<ExactMover>(mover_part_));
  });
  std::vector<bool> seen = include;  // the static parts the user can see: the surfaces
  for (std::size_t i = 0; i < seen.size() && i < options.hidden.size(); ++i) seen[i] = seen[i] && !options.hidden[i];
  // (On a throw here the build's future, destroyed first, waits for it: it writes and reads
  // this session's members and the promise.)
  static_front_ = renderer_.front(scene, camera_, viewport_, seen, options.section);
  fit_ = std::make_unique<FitSnap>(scene, part, *static_ready.get(), tolerance_);  // rethrows the static's error
  exact_mover_ = exact_build.get();  // rethrows the mover's error, if any
  // The contact tolerance, and the pairs stored interfering deeper than it: each may stay as
  // deep as it was (pulled apart along its fit, pushed back to exactly this pose), no deeper.
  exact_static_->set_tolerance(tolerance_);
  for (const PartContact& c : allow_stored_interference(*exact_mover_, start_translation_, *exact_static_, tolerance_)) {
    stored_.push_back({c.scene_part, c.depth, !exact_static_->volume_rules(c.part)});
    stored_k_.push_back(c.part);
  }
  checker_ = make_collision_checker(options.collision, *exact_mover_, *exact_static_, renderer_, scene, part,
                                    camera_.forward(), options.framebuffer_resolution);
  rest_vertices_ = mover_part_.world_vertices_at_rest();
  for (const glm::dvec3& v : rest_vertices_) rest_box_.add(v);
  last_relation_ = relation_at(start_translation_);
  // The framebuffer check cannot tell a stored fit from a new collision: with it, a part
  // pressed while interfering moves without the check until it is clear.
  stuck_ = options.collision == CollisionCheck::Framebuffer && !stored_.empty();
  scene_size_ = std::max(2.0 * scene.bounds().radius(), 1e-6);
  // Float linear depth of the two passes agrees to a few ulps on a shared surface; a tie
  // within this tolerance keeps the current surface.
  tie_tolerance_ = 1e-5 * std::max(camera_.eye_depth(grab_press_), 1e-6);
  apply_mate_at_press();
  begin_ms_ = ms_since(t0);
}

DragSession::~DragSession() = default;

std::vector<DragStep> DragSession::catch_up(int max_steps) {
  std::vector<DragStep> steps;
  while (last_cut_ && int(steps.size()) < max_steps) steps.push_back(update(prev_pixel_));
  return steps;
}

std::vector<std::size_t> DragSession::engaged_at(const glm::dvec3& t) const {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < stored_.size(); ++i) {
    const std::size_t k = stored_k_[i];
    const double r = exact_static_->allowance(k);
    const bool vol = exact_static_->volume_rules(k);
    exact_static_->set_allowance(k, tolerance_, true);
    const bool deeper = classify_part(*exact_mover_, t, *exact_static_, k) == Relation::Penetrating;
    exact_static_->set_allowance(k, r, vol);
    if (deeper) out.push_back(stored_[i].part);
  }
  return out;
}

void DragSession::commit(Scene& scene) const {
  const std::optional<Mate> ends_in = mate();  // read before the pose is written (the scene may be scene_)
  for (std::size_t r : riders_) scene.parts[r].translation = rider_translation(r);
  scene.parts[part_].translation = translation_;
  replace_mates(scene.mates, scene.parts[part_].name, ends_in);
}

glm::dvec3 DragSession::rider_translation(std::size_t r) const { return rider_at(r, translation_); }

// Rider r's translation when the part is at t: its own at the press, moved as the part was.
glm::dvec3 DragSession::rider_at(std::size_t r, const glm::dvec3& t) const {
  return scene_.parts[r].translation + (t - start_translation_);
}

// The back-face image at pose t (step 2), in the moving part's (or group's) screen rectangle.
// (Coverage and depths only: the surface choice reads no face id of the part, and without
// gl_PrimitiveID a software rasterizer keeps its vertex reuse.)
ItemDepth DragSession::back_image(const glm::dvec3& t) const {
  if (riders_.empty())
    return renderer_.back(scene_, part_, t, camera_, viewport_, renderer_.screen_rect(part_, t, camera_, viewport_, 1),
                          BackItems::Coverage);
  std::vector<std::size_t> parts{part_};
  std::vector<glm::dvec3> at{t};
  PixelRect rect = renderer_.screen_rect(part_, t, camera_, viewport_, 1);
  for (std::size_t r : riders_) {
    parts.push_back(r);
    at.push_back(rider_at(r, t));
    rect = bounding_union(rect, renderer_.screen_rect(r, at.back(), camera_, viewport_, 1));
  }
  return renderer_.back(scene_, parts, at, camera_, viewport_, rect, BackItems::Coverage);
}

void DragSession::check_pixel(glm::dvec2 p) const {
  if (!(p.x >= 0 && p.y >= 0 && p.x < viewport_.width && p.y < viewport_.height))
    throw Error("pixel " + pixel_text(p) + " is outside the " + std::to_string(viewport_.width) + "x" +
                std::to_string(viewport_.height) + " viewport");
}

Ray DragSession::ray_at(glm::dvec2 pixel) const { return camera_.ray(viewport_, pixel + glm::dvec2(0.5)); }

Relation DragSession::relation_at(const glm::dvec3& t) const { return classify(*exact_mover_, t, *exact_static_); }

double DragSession::lowest_along(const glm::dvec3& n, const glm::dvec3& t) const {
  double lowest = INFINITY;
  for (const glm::dvec3& v : rest_vertices_) lowest = std::min(lowest, glm::dot(n, v + t));
  return lowest;
}

glm::dvec3 DragSession::free_plane_normal() const {
  glm::dvec3 f = glm::abs(camera_.forward());
  if (f.x >= f.y && f.x >= f.z) return {1, 0, 0};
  if (f.y >= f.z) return {0, 1, 0};
  return {0, 0, 1};
}

std::optional<glm::dvec3> DragSession::move_on_plane(const glm::dvec3& normal, const Ray& ray) const {
  const glm::dvec3 g = grab_point(translation_);
  auto s = ray_plane(ray, normal, g);
  if (!s || *s <= 0.0) return std::nullopt;
  glm::dvec3 step = ray.origin + *s * ray.direction - g;
  // Keep the motion in the plane: remove what rounding left along the normal (exactly zero
  // for axis-aligned planes, so a part resting on a floor stays at exactly the same height).
  const glm::dvec3 n = glm::normalize(normal);
  step -= n * glm::dot(n, step);
  for (int k = 0; k < 3; ++k)
    if (n[k] == 1.0 || n[k] == -1.0) step[k] = 0.0;
  return translation_ + step;
}

std::optional<Impact> DragSession::snap_along(const glm::dvec3& t, const Ray& ray) const {
  Impact imp = time_of_impact(*exact_mover_, t, ray.direction, 0.0, 2.0 * scene_size_, *exact_static_,
                              ImpactUntil::FirstPenetration);
  if (!imp.hit) return std::nullopt;
  return imp;
}

bool DragSession::move_blocked(const glm::dvec3& from, const glm::dvec3& to) const {
  const auto at = [&](const glm::dvec3& t) { return checker_->relation(t) == Relation::Penetrating; };
  if (at(to)) return true;
  if (checker_->kind() != CollisionCheck::Exact) return false;  // the paper's check, at the end alone
  // A move longer than a quarter of the part's width along it could jump over what lies between:
  // the poses on the way, that far apart (at most kMoveSubsteps of them), are checked too.
  const glm::dvec3 m = to - from;
  const double len = glm::length(m);
  const glm::dvec3 ext = rest_box_.max - rest_box_.min;
  const double width = glm::dot(glm::abs(m / len), ext);
  if (!(len > kSubstepWidth * width)) return false;
  const int n = std::min(kMoveSubsteps, int(std::ceil(len / (kSubstepWidth * width))));
  for (int k = 1; k < n; ++k)
    if (at(from + (double(k) / n) * m)) return true;
  return false;
}

std::optional<glm::dvec3> DragSession::lift_off_facets(const glm::dvec3& from, const glm::dvec3& t,
                                                       const glm::dvec3& n) const {
  if (!(tolerance_ > 0.0)) return std::nullopt;
  const double lift = kLiftTolerances * tolerance_;
  const glm::dvec3 up = t + lift * n;
  if (move_blocked(from, up)) return std::nullopt;
  // Set down along -n: on a facet parallel to the surface (its contact normal within
  // kOrthogonal of n), within the lift. A rim or a wall met instead (a shaft's edge at a hole's
  // mouth) is no facet of the surface: the guidance decides.
  const Impact imp = time_of_impact(*exact_mover_, up, -n, 0.0, 2.0 * lift, *exact_static_,
                                    ImpactUntil::FirstPenetration);
  if (!imp.hit || glm::length(glm::cross(imp.normal, n)) > kOrthogonal || glm::dot(imp.normal, n) <= 0.0)
    return std::nullopt;
  return imp.translation;
}

DragStep DragSession::update(glm::dvec2 pixel) {
  const auto t0 = Clock::now();
  check_pixel(pixel);
  const Ray ray = ray_at(pixel);
  const ExactStats q0 = exact_stats();
  step_work_until_ = options_.step_work_budget ? q0.work() + options_.step_work_budget : 0;
  StepTimings tm;
  DragStep step;
  switch (options_.technique.kind) {
    case TechniqueKind::Ofs:
      if (hold_by_mate(ray)) {
        // Held by its mate (a pocket) until the cursor pulls it out.
        step.translation = translation_;
        step.mode = StepMode::Surface;
        step.surface_face = current_face_;
        step.moves = "mate held";
        break;
      }
      step = options_.keep_clearance > 0.0 ? step_keep_clearance(ray, pixel, tm) : step_ofs(ray, pixel, tm);
      break;
    case TechniqueKind::Visible: step = step_visible(ray, pixel, tm); break;
    case TechniqueKind::MouseRay: step = step_mouse_ray(ray, pixel); break;
    case TechniqueKind::ViewPlane:
    case TechniqueKind::Axis: step = step_constrained(ray); break;
  }
  translation_ = step.translation;
  prev_pixel_ = pixel;
  last_cut_ = step.cut;
  // The exact classification of the result: the technique's own check when it is exact; with
  // the framebuffer check it is the ground truth reported beside it, and not timed.
  const double total_before_truth = ms_since(t0);
  const auto tc = Clock::now();
  step.relation = last_relation_ = relation_at(translation_);
  if (stuck_ && engaged_at(translation_).empty()) stuck_ = false;
  if (options_.report_engaged) step.engaged = engaged_at(translation_);
  if (options_.collision == CollisionCheck::Exact) tm.check_ms += ms_since(tc);
  if (options_.clearance) {
    const auto tcl = Clock::now();
    step.clearance =
        clearance_at(scene_, *exact_mover_, translation_, *exact_static_, tolerance_, !stored_.empty(), step.relation);
    tm.clearance_ms = ms_since(tcl);
  }
  step.pixel = pixel;
  step.translation = translation_ - start_translation_;
  tm.total_ms = options_.collision == CollisionCheck::Exact ? ms_since(t0) : total_before_truth + tm.clearance_ms;
  step.timings = tm;
  step.queries = exact_stats() - q0;
  return step;
}

// Steps 2 to 4 of the paper: the back-face image, the movement surface chosen from it (step.mode
// and step.surface_face; current_face_ follows), and the move on that surface's plane or on the
// free plane: the translation that puts the grab point under the cursor there (the last pose
// where the ray is parallel to every plane). back and so are left as read, for the pop.
glm::dvec3 DragSession::surface_move(const Ray& ray, glm::dvec2 pixel, StepTimings& tm, DragStep& step,
                                     ItemDepth& back, SurfaceChoiceOptions& so) {
  const glm::dvec3 t_prev = translation_;
  auto tb = Clock::now();
  // The back-face image. The paper renders it at the previous pose and shifts it by the mouse
  // delta; where the part is on a surface we do better at the same cost: render it where
  // sliding on the current surface would take it (no shift), so that the current surface
  // reads a difference of exactly zero (up to float noise) and others their true depths.
  glm::dvec3 t_image = t_prev;
  bool predicted = false;
  if (current_face_)
    if (auto plane = face_plane(scene_, *current_face_))
      if (auto t = move_on_plane(plane->normal, ray)) t_image = *t, predicted = true;
  // Only the part's screen rectangle is rendered and read back.
  back = back_image(t_image);
  tm.back_render_ms = ms_since(tb);
  auto ts = Clock::now();
  auto paper_shift = [&] {
    so.shift_x = static_cast<int>(std::lround(pixel.x - prev_pixel_.x));
    so.shift_y = static_cast<int>(std::lround(pixel.y - prev_pixel_.y));
  };
  if (!predicted) paper_shift();
  so.current_face = current_face_;
  so.tie_tolerance = tie_tolerance_;
  std::vector<SurfaceCandidate> cands = choose_surface(static_front_, back, so);
  tm.surface_ms = ms_since(ts);
  if (cands.empty() && predicted) {
    // Where the slide would take it the part is hidden behind the scene (pushed behind a
    // table): that is not free space. The paper's image, at the last pose shifted by the mouse
    // delta, says what is behind it.
    tb = Clock::now();
    back = back_image(t_prev);
    tm.back_render_ms += ms_since(tb);
    ts = Clock::now();
    paper_shift();
    cands = choose_surface(static_front_, back, so);
    tm.surface_ms += ms_since(ts);
  }
  cands = supported_surfaces(cands, ray);

  std::optional<glm::dvec3> t1;
  if (cands.empty()) {
    step.mode = StepMode::Free;
    current_face_.reset();
    t1 = move_on_plane(free_plane_normal(), ray);
  } else {
    // The raster proposes (best first); the first candidate with an exact plane the mouse
    // ray meets decides the plane of motion. A plane seen within ~6 degrees of edge-on (a
    // hole's wall seen from above) is skipped: the ray meets it arbitrarily far away.
    for (const SurfaceCandidate& c : cands) {
      auto plane = face_plane(scene_, c.face);
      if (!plane || std::abs(glm::dot(plane->normal, ray.direction)) < kGrazing) continue;
      t1 = move_on_plane(plane->normal, ray);
      if (!t1) continue;
      step.mode = StepMode::Surface;
      step.surface_face = c.face;
      current_face_ = c.face;
      break;
    }
    if (!t1) {
      step.mode = StepMode::Free;
      t1 = move_on_plane(free_plane_normal(), ray);
    }
  }
  return t1 ? *t1 : t_prev;  // the ray is parallel to every plane: stay
}

DragStep DragSession::step_ofs(const Ray& ray, glm::dvec2 pixel, StepTimings& tm) {
  DragStep step;
  const glm::dvec3 t_prev = translation_;
  const std::optional<std::uint32_t> prev_face = current_face_;
  const auto tch = Clock::now();
  // The last step's guidance, cut by the work budget where it left the part, at the same pixel
  // (the mouse rests): this step goes on with it (no raster, no new plane move).
  std::optional<Resume> resume;
  if (resume_ && resume_->pixel == pixel && resume_->at == t_prev) resume = std::move(resume_);
  resume_.reset();
  // A blocked move's rules the budget stopped at the last step (ChainMemo): this step's, from
  // the same pose at the same pixel.
  std::optional<ChainMemo> chain_memo = std::move(chain_memo_);
  chain_memo_.reset();
  if (chain_memo && !(chain_memo->pose == t_prev && chain_memo->pixel == pixel)) chain_memo.reset();
  if (auto mated = resume ? std::nullopt : planar_mate_step(ray)) {  // a planar mate keeps the part to its plane (drag_mates.cpp)
    mated->timings.move_ms = ms_since(tch);
    tm.move_ms = mated->timings.move_ms;
    return *mated;
  }
  std::optional<glm::dvec3> along = resume ? std::nullopt : follow_channel(t_prev, ray);
  // A part left hovering on its surface (a shaft's tip in a hole's chamfered mouth) may be
  // at the mouth of a fit: centred and taken in before the plane move carries it off.
  const bool hovering = !resume && last_relation_ == Relation::Separate && current_face_;
  if (!along && hovering && (along = fit_into(t_prev, ray))) step.moves = "fit ";
  if (along) {
    step.mode = StepMode::Surface;
    step.surface_face = current_face_;
    step.translation = *along;
    step.moves += "channel";
    tm.move_ms = ms_since(tch);
    return step;
  }
  // (The failed channel and fit attempts count as move time.)
  const double guide_ms = ms_since(tch);
  ItemDepth back;
  SurfaceChoiceOptions so;
  glm::dvec3 t2 = t_prev;
  if (resume) {
    step.mode = current_face_ ? StepMode::Surface : StepMode::Free;
    step.surface_face = current_face_;
  } else {
    t2 = surface_move(ray, pixel, tm, step, back, so);
  }
  const auto tmv = Clock::now();
  step.moves = resume ? "resume" : step.mode == StepMode::Free ? "free" : "plane";
  const auto tc = Clock::now();
  // Step 5's check (exact, or the framebuffer method under --collision framebuffer; the snap,
  // the slide and the pop stay exact either way). The exact check also looks at poses on the
  // way of a long move: a quick mouse jump does not carry the part through the table.
  bool penetrating = !resume && !stuck_ && move_blocked(t_prev, t2);
  // The movement surface's exact plane (none in free space).
  const std::optional<FacePlane> surface_plane =
      step.surface_face ? face_plane(scene_, *step.surface_face) : std::nullopt;
  // The fit at the last pose (a shaft at its hole's mouth), looked for once a step at most.
  std::optional<glm::dvec3> fitted;
  bool fit_tried = false;
  auto fit_here = [&]() -> const std::optional<glm::dvec3>& {
    if (!fit_tried) fitted = fit_into(t_prev, ray), fit_tried = true;
    return fitted;
  };
  // On a float32 surface the plane move may cross a neighbouring facet by its rounding: lifted
  // off and set down on the facet under it, it goes on as an unblocked move. A fit at its
  // position (a shaft at its hole's plain mouth) comes first, as in the blocked move's guidance
  // below (whose first rule, the pin memo, does not apply to a part that was not pinned here).
  if (penetrating && step.mode == StepMode::Surface && surface_plane && tolerance_ > 0.0 &&
      !(pin_memo_ && pin_memo_->pose == t_prev) && !chain_memo && !fit_here()) {
    const glm::dvec3& sn = surface_plane->normal;
    if (auto down = lift_off_facets(t_prev, t2, glm::dot(sn, ray.direction) < 0.0 ? sn : -sn))
      t2 = *down, penetrating = false;
  }
  tm.check_ms += ms_since(tc);
  // Every accepted slide leaves its contact normals and its motion, from which a channel may
  // be recognised after the step.
  std::vector<glm::dvec3> met, lines;
  bool pinned_now = false;
  // The work budget (DragOptions::step_work_budget) spent: a slide it stopped, or a refinement
  // not run for it, ends the step's guidance (DragStep::cut).
  auto cut_here = [&] {
    if (!step.cut) step.moves += " cut", step.cut = true;
  };
  // A slide the budget cut is kept (resume_) for the next step at this pixel to go on with.
  // unfinished: a blocked move's slide (the chain's, ChainMemo), stopped at the budget even
  // before the drag could take it.
  auto slide = [&](const glm::dvec3& from, const glm::dvec3& goal, SlideKind kind, bool* pinned = nullptr,
                   const std::vector<glm::dvec3>& supports = {}, const std::vector<glm::dvec3>& known = {},
                   bool goes_on = false, SlideProgress* unfinished = nullptr) {
    bool cut = false;
    const std::size_t met_before = met.size();
    const glm::dvec3 aim = unfinished && unfinished->legs > 0 ? unfinished->goal : goal;
    auto r = guided_slide(from, goal, ray, kind, pinned, supports, &met, known, &cut, goes_on, unfinished);
    if (r) {
      lines.push_back(*r - from);
      step.moves += kind == SlideKind::Approach ? " approach" : kind == SlideKind::Pull ? " pull" : " deepen";
      if (cut) {
        cut_here();
        // Deepen and pull keep every contact they met; the approach only those it slides along.
        std::vector<glm::dvec3> held;
        if (kind != SlideKind::Approach) held.assign(met.begin() + std::ptrdiff_t(met_before), met.end());
        resume_ = Resume{Resume::Slide, *r, pixel, kind, aim, held, std::nullopt, {}};
      }
    }
    return r;
  };
  // The movement surface's normal: a deepening that slides only on it is a skate.
  std::vector<glm::dvec3> surface_normal;
  if (surface_plane) surface_normal.push_back(surface_plane->normal);
  // known: contacts met on the way to `from` along the ray (the snap's), not met again.
  auto deepen = [&](const glm::dvec3& from, bool* pinned = nullptr, const std::vector<glm::dvec3>& known = {},
                    SlideProgress* unfinished = nullptr) {
    return slide(from, from + 2.0 * scene_size_ * ray.direction, SlideKind::Deepen, pinned, surface_normal, known,
                 false, unfinished);
  };
  // After a move that rests on something: a snap blocked short of a fit (a shaft over its
  // hole, off-axis by a pixel) slides on; resting on the plain (unchamfered) mouth of a round
  // fit, which nothing guides it into, it is centred on the bore's axis and goes down it.
  // snap: the snap that brought the part to t, if one did; the deepening starts from its contact.
  // A part the snap rested on its surface (its contact along the surface's normal), with nothing
  // rising above that surface within the slide's reach (skate_only), could only skate: no
  // deepening is tried.
  auto settle = [&](glm::dvec3& t, const std::optional<Impact>& snap = std::nullopt) {
    if (step.cut) return;
    if (over_budget()) {  // left for the next step at this pixel
      cut_here();
      resume_ = Resume{Resume::Settle, t, pixel, SlideKind::Deepen, glm::dvec3(0.0), {}, snap, {}};
      return;
    }
    const bool rests = snap && surface_plane && glm::length(glm::cross(snap->normal, surface_plane->normal)) <= kOrthogonal;
    std::optional<glm::dvec3> slid;
    if (!(rests && skate_only(t, ray, *surface_plane, snap->normal)))
      slid = deepen(t, nullptr, snap ? std::vector<glm::dvec3>{snap->normal} : std::vector<glm::dvec3>{});
    if (slid) t = *slid;
    else if (auto dropped = drop_into(t, ray)) t = *dropped, step.moves += " fit snap";
  };
  if (resume) {
    switch (resume->what) {
      case Resume::Slide:
        // The cut slide goes on; an approach or a pull that ends here settles as it would have.
        // Where it gets nowhere it had ended: the step keeps the pose.
        if (auto r = slide(t_prev, resume->goal, resume->kind, nullptr, {}, resume->held, true)) {
          t2 = *r;
          if (resume->kind != SlideKind::Deepen) settle(t2);
        }
        break;
      case Resume::Settle: settle(t2, resume->snap); break;
      case Resume::Channel: maybe_enter_channel(resume->lines, t2, ray); break;
    }
  } else if (!penetrating && step.mode == StepMode::Surface) {
    const std::optional<Impact> snapped = snap_along(t2, ray);
    if (snapped) t2 = snapped->translation, step.moves += " snap";
    settle(t2, snapped);
  }
  if (penetrating) {
    // Guided first (the chamfer), else the paper's pop in front of what was hit.
    bool pinned = false, pinned_deeper = false;
    // The approach may slide along the surface the part was on, or the one the raster chose
    // for this step (a chamfer leading into a hole), but a wall in the way means a pop.
    std::vector<glm::dvec3> supports;
    if (prev_face)
      if (auto plane = face_plane(scene_, *prev_face)) supports.push_back(plane->normal);
    if (surface_plane) supports.push_back(surface_plane->normal);
    const bool held = glm::length(ray_offset(ray, grab_point(t_prev))) <= kBreakawayPx * pixel_size_at(t_prev, ray);
    const glm::dvec3 push = t2 - t_prev;
    // Pinned last step at this very pose and pushed the same way again (within 15 degrees):
    // the same contacts hold it; the slides are not redone.
    const bool same_push = pin_memo_ && pin_memo_->pose == t_prev && push != glm::dvec3(0.0) &&
                           glm::dot(glm::normalize(push), pin_memo_->push) > std::cos(glm::radians(15.0));
    // The last rule, the pop, worked out meanwhile on the second core: no rule before it changes
    // its inputs (each that applies ends the chain), and it is abandoned when one applies. Where
    // the last blocked step was guided by the fit or the approach (a part sliding over a curved
    // surface), it is started only once the approach fails: most such steps end there, and the
    // pop's start and abandonment cost them a few percent.
    std::optional<PopAhead> pop_ahead;
    auto start_pop = [&] {
      if (!pop_ahead) pop_ahead.emplace(*this, t_prev, t2, back, so, ray, prev_face ? prev_face : step.surface_face);
    };
    const bool guided_last = guided_last_;
    guided_last_ = false;
    if (!(same_push && held) && !guided_last) start_pop();
    // The rules' slides under the work budget (ChainMemo): a chain the budget stopped at this
    // pose and pixel goes on at the rule it stopped in.
    int first_rule = 1, cut_rule = 0;
    SlideProgress progress;
    if (chain_memo) first_rule = chain_memo->rule, progress = chain_memo->slide, pinned = chain_memo->pinned;
    bool chain_slid = false;
    chain_work_until_ = options_.step_work_budget ? exact_stats().work() + options_.step_work_budget : 0;
    auto chain_over = [&] { return chain_work_until_ != 0 && exact_stats().work() >= chain_work_until_; };
    // Rule k's slide: not run before the rule the chain goes on at, nor once an earlier rule of
    // this step has spent the rules' budget (every step runs at least one leg: the chain gets on).
    auto chain_slide = [&](int rule, auto&& run) -> std::optional<glm::dvec3> {
      if (cut_rule || rule < first_rule) return std::nullopt;
      if (chain_slid && chain_over()) {
        cut_rule = rule;
        return std::nullopt;
      }
      chain_slid = true;
      std::optional<glm::dvec3> r = run(&progress);
      if (!r && progress.legs > 0) cut_rule = rule;
      return r;
    };
    if (same_push && held) {
      t2 = t_prev;
      step.moves += " pinned";
      pinned_now = true;
    } else if (!chain_memo && fit_here()) {
      t2 = *fitted;  // centred by flush faces (a shaft at its hole's mouth), then in
      step.moves += " fit channel";
      guided_last_ = true;
    } else if (auto slid = chain_slide(1, [&](SlideProgress* p) {
                 return slide(t_prev, t2, SlideKind::Approach, &pinned, supports, {}, false, p);
               })) {
      t2 = *slid;
      settle(t2);
      guided_last_ = true;
    } else if (auto pulled = (start_pop(), chain_slide(2, [&](SlideProgress* p) {
                                return slide(t_prev, t_prev - ray_offset(ray, grab_point(t_prev)), SlideKind::Pull,
                                             nullptr, {}, {}, false, p);
                              }))) {
      t2 = *pulled;  // toward the cursor, guided by a fit (a steep view of a chamfer)
      settle(t2);
    } else if (auto deeper = held ? chain_slide(3, [&](SlideProgress* p) { return deepen(t_prev, &pinned_deeper, {}, p); })
                                  : std::nullopt) {
      // The plane's move is blocked, but the part can go on along the ray (a shaft in its hole).
      // Not when the cursor has jumped away from it (a quick move over a bumpy surface): deepened
      // along the new ray from where it was, it would stay that far from the cursor; it pops.
      t2 = *deeper;
    } else if (cut_rule) {
      // The budget stopped the rules before one applied: the part stays where it was, and the
      // next step goes on with them (ChainMemo).
      t2 = t_prev;
      step.moves += " kept";
      cut_here();
      chain_memo_ = ChainMemo{t_prev, pixel, cut_rule, progress, pinned};
    } else if ((pinned || pinned_deeper) && held) {
      t2 = t_prev;  // seated in a pocket (a bolt home in its hole): pushing on does not pop it out
      step.moves += " pinned";
      pinned_now = true;
      if (push != glm::dvec3(0.0)) pin_memo_ = PinMemo{t_prev, glm::normalize(push)};
    } else {
      // The paper's pop, onto a supporting surface, else stopped at the obstacle (drag_pop.cpp).
      const PopOutcome out = pop_ahead->take();
      t2 = out.translation;
      switch (out.kind) {
        case PopOutcome::Landed:
          step.moves += " landed";
          step.mode = StepMode::Popped;
          step.surface_face = current_face_ = out.face;
          break;
        case PopOutcome::Stopped:
          step.moves += " stopped";
          step.surface_face = current_face_ = out.face;
          break;
        case PopOutcome::Popped:
          step.moves += " popped";  // no surface to land on: just in front of what was hit, along the ray
          step.mode = StepMode::Popped;
          break;
        case PopOutcome::Kept:
          step.moves += " kept";  // nowhere to go along this ray: keep the last valid pose
          break;
      }
    }
  }
  chain_work_until_ = 0;
  if (!pinned_now) pin_memo_.reset();
  pinned_last_ = pinned_now;
  if (!lines.empty() && !step.cut) {
    // The channel's line: the one the contact normals agree on, else the last slide's motion.
    std::vector<glm::dvec3> candidates;
    if (auto u = channel_axis(met)) candidates.push_back(*u);
    candidates.push_back(lines.back());
    if (over_budget()) {  // left for the next step at this pixel
      cut_here();
      resume_ = Resume{Resume::Channel, t2, pixel, SlideKind::Approach, glm::dvec3(0.0), {}, std::nullopt, candidates};
    } else {
      maybe_enter_channel(candidates, t2, ray, false, met);
    }
  }
  tm.move_ms = guide_ms + ms_since(tmv);
  step.translation = t2;
  return step;
}

DragStep DragSession::step_visible(const Ray& ray, glm::dvec2 pixel, StepTimings& tm) {
  DragStep step;
  auto tb = Clock::now();
  ItemDepth back = back_image(translation_);
  tm.back_render_ms = ms_since(tb);
  SurfaceChoiceOptions so;
  so.shift_x = static_cast<int>(std::lround(pixel.x - prev_pixel_.x));
  so.shift_y = static_cast<int>(std::lround(pixel.y - prev_pixel_.y));
  so.current_face = current_face_;
  so.max_candidates = 8;
  auto cands = choose_visible_surface(static_front_, back, so);
  // Move in the plane of the foremost surface, then land on it from the viewer's side (the
  // part is always in front): on the first surface, foremost first, that it can rest on.
  std::optional<glm::dvec3> t1;
  if (!cands.empty())
    if (auto plane = face_plane(scene_, cands[0].face)) t1 = move_on_plane(plane->normal, ray);
  if (t1) {
    if (auto landed = land_on_surfaces(*t1, cands, ray, int(cands.size()), false)) {
      step.mode = StepMode::Surface;
      step.surface_face = current_face_ = landed->face;
      step.translation = landed->translation;
      return step;
    }
    if (auto popped = pop_along(*t1, ray)) {
      step.mode = StepMode::Surface;
      step.surface_face = current_face_ = cands[0].face;
      step.translation = *popped;
      return step;
    }
  }
  step.mode = StepMode::Free;
  current_face_.reset();
  t1 = move_on_plane(free_plane_normal(), ray);
  step.translation = t1 ? *t1 : translation_;
  // The part stays in front of everything: a free-space move into something (no surface to
  // land on found, a bolt over its hole's mouth) is popped in front of it along the ray, or
  // not made.
  if (t1 && relation_at(*t1) == Relation::Penetrating) {
    auto popped = pop_along(*t1, ray);
    step.translation = popped ? *popped : translation_;
  }
  return step;
}

DragStep DragSession::step_mouse_ray(const Ray& ray, glm::dvec2 pixel) {
  DragStep step;
  const int px = static_cast<int>(pixel.x), py = static_cast<int>(pixel.y);
  const std::uint32_t item = static_front_.item_at(px, py);
  std::optional<FacePlane> plane;
  if (item) plane = face_plane(scene_, item - 1);
  std::optional<glm::dvec3> t1;
  if (plane) {
    t1 = move_on_plane(plane->normal, ray);
    if (t1) {
      // Place the part on the plane of the surface under the cursor (no area, no avoidance):
      // along the ray until its lowest point along the normal lies on the plane.
      const double m = lowest_along(plane->normal, *t1);
      const double h = glm::dot(plane->normal, plane->point);
      const double nd = glm::dot(plane->normal, ray.direction);
      if (std::abs(nd) > 1e-12) *t1 += ((h - m) / nd) * ray.direction;
      step.surface_face = item - 1;
      step.mode = StepMode::Surface;
    }
  }
  if (!t1) {
    step.mode = StepMode::Free;
    t1 = move_on_plane(free_plane_normal(), ray);
  }
  step.translation = t1 ? *t1 : translation_;
  return step;
}

DragStep DragSession::step_constrained(const Ray& ray) {
  DragStep step;
  step.mode = StepMode::Free;
  const Technique& tq = options_.technique;
  std::optional<glm::dvec3> t1;
  if (tq.kind == TechniqueKind::ViewPlane) {
    t1 = move_on_plane(camera_.forward(), ray);
  } else if (tq.axis_x + tq.axis_y + tq.axis_z == 2) {
    glm::dvec3 n(!tq.axis_x, !tq.axis_y, !tq.axis_z);
    t1 = move_on_plane(n, ray);
  } else {
    // One axis: the point of the axis line through the grab point nearest the mouse ray.
    const glm::dvec3 a(tq.axis_x, tq.axis_y, tq.axis_z);
    if (auto near = nearest_on_line(grab_point(translation_), a, ray)) t1 = translation_ + near->s * a;
  }
  step.translation = t1 ? *t1 : translation_;
  return step;
}

}  // namespace ofs
