// DragSession: one drag of one part, from press to release, with a selectable technique.
// begin (the constructor) renders the static scene's item/depth buffers once, builds the
// exact structures and records the grab point; update(pixel) moves the part for one mouse
// event and reports the step; the scene itself changes only on commit().
#pragma once
#include <atomic>
#include <cstdint>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "geometry/camera.h"
#include "geometry/exact/exact.h"
#include "geometry/exact/stats.h"
#include "geometry/scene.h"
#include "render/renderer.h"
#include "src/core/clearance.h"
#include "src/core/collision_check.h"
#include "src/core/drag_tuning.h"
#include "src/core/fit_snap.h"
#include "src/core/guided_slide.h"
#include "src/core/surface_choice.h"
#include "src/core/side_thread.h"
#include "src/core/technique.h"

namespace ofs {

struct DragOptions {
  Technique technique;
  CollisionCheck collision = CollisionCheck::Exact;
  // Image side (pixels) of the framebuffer check, taken along the camera's view direction.
  int framebuffer_resolution = 512;
  // The contact tolerance (geometry/tolerance.h); unset: default_tolerance(scene). 0 is exact
  // contact (today's behaviour on grid-exact scenes).
  std::optional<double> tolerance;
  // Fill DragStep::engaged (one exact query per stored pair and step; the replay asks for it).
  bool report_engaged = false;
  // The scene's up (glTF: +Y): a popped part lands on faces within tuning::kSupportDeg of it.
  glm::dvec3 up{0.0, 1.0, 0.0};
  // Ride-along (src/core/ride_along.h): the parts resting on the dragged part, or held in a fit
  // of it, found at the press, move with it as one (exact check only; ignored with the
  // framebuffer check, which sees one part).
  bool group = false;
  // The group given rather than found (a drag restarted mid-way keeps the group of its press):
  // scene indices of the riders, at their scene translations moved as the part was.
  std::optional<std::vector<std::size_t>> riders;
  // Fill DragStep::clearance (src/core/clearance.h) at each step's pose: one closest-points
  // query (and, with stored pairs, one contact traversal), timed as clearance_ms.
  bool clearance = false;
  // Stop at clearance C (src/core/drag_keep_clearance.cpp): > 0, the part (or group) never comes
  // closer than C to any other part (Euclidean, within the tolerance); it slides at C above its
  // surface and along what it meets, and stops where it would have popped. The OFS technique
  // with the exact check only. 0: contact, the normal behaviour.
  double keep_clearance = 0.0;
  // Mates (geometry/mate.h, src/core/drag_mates.cpp): the scene's mate of the part constrains
  // this drag to the mate's freedom until the cursor is tuning::kBreakawayPx from the
  // constrained pose (axial: along the fit's line; pocket: held; planar: in its plane, stopped
  // where it would pop, while it rests on the other part), which releases it. false: the
  // scene's mates are ignored (the viewer's M, `--mates off`). Either way commit() records the
  // mate the drag ends in.
  bool mates = true;
  // What the user cannot see is not a surface (the viewer's hide and section plane, replay's
  // --hide): parts with hidden[i] true, and the half a section cuts away, are left out of the
  // static item buffer the surface is chosen from (and the press must hit the part on the kept
  // side), but still count for collision. The dragged part and its riders are never hidden.
  std::vector<bool> hidden;
  std::optional<SectionPlane> section;
  // The step's work budget (issue 12: a user must never feel a step), in exact work units
  // (ExactStats::work: triangle pairs and BVH node pairs, counted on the step's thread:
  // deterministic, unlike a clock). Once a step has spent it, its guided slides stop at the end
  // of the next leg where the slide so far is one the drag accepts, and the refinements that
  // follow (the deepening after a snap or a slide, the fit snap, the channel's recognition) are
  // not run (DragStep::cut). The part is then short of where the guidance would take it, at a
  // valid pose; the next update, at the same pixel or another, goes on from there. A slide
  // always runs one leg, and a blocked move's rules that fail are not cut: each step still
  // ends in one of them (no step freezes). 0: no budget.
  std::uint64_t step_work_budget = tuning::kStepWorkBudget;
  // The moving part's (or group's) exact structure, made before from the same part and riders
  // at the same relative poses and transforms (the viewer keeps those of its last presses,
  // DragSession::exact_mover): used instead of building it (a 91k-triangle group: 15-30 ms of
  // the press). It is only read. Throws ofs::Error at begin if its triangle count differs.
  std::shared_ptr<const ExactMover> mover;
};

// A pair (the dragged part, another part) that already interfered at the press deeper than the
// tolerance: during the drag it may interfere no deeper than `depth` + tolerance.
struct StoredPair {
  std::size_t part = 0;  // the other part (index into scene.parts)
  double depth = 0.0;    // as stored (max-norm depth of its deepest triangle pair; geometry/exact/exact.h)
  bool volume = false;   // a containment the depth does not measure: the volume rules are off for it
};

enum class StepMode { Surface, Free, Popped };
const char* to_string(StepMode m);

struct StepTimings {
  double back_render_ms = 0, surface_ms = 0, move_ms = 0, check_ms = 0, clearance_ms = 0, total_ms = 0;
};

struct DragStep {
  glm::dvec2 pixel{0.0};
  glm::dvec3 translation{0.0};  // total world translation of the part since the press
  StepMode mode = StepMode::Free;
  std::optional<std::uint32_t> surface_face;  // global face id of the movement surface
  Relation relation = Relation::Separate;     // exact classification of the resulting pose
  StepTimings timings;
  // The exact core's work in this step (queries and triangle pairs, geometry/exact/stats.h),
  // the final classification and stored-pair checks included: deterministic, unlike timings.
  ExactStats queries;
  // What moved the part, in order, space-separated (for tests and diagnostics): plane, snap,
  // approach, pull, deepen, channel, pinned, landed, stopped, popped, kept, free.
  std::string moves;
  // With DragOptions::report_engaged: the stored pairs (scene part indices) that still
  // interfere deeper than the tolerance at this pose.
  std::vector<std::size_t> engaged;
  // With DragOptions::clearance: the moved part's (or group's) clearance at this pose.
  std::optional<Clearance> clearance;
  // The step's guidance stopped at the work budget (DragOptions::step_work_budget): the part
  // is short of where the guidance would take it. Call update again (the same pixel, if the
  // mouse has not moved; or catch_up) to go on; moves then ends in "cut" too.
  bool cut = false;
};

class DragSession {
 public:
  // Begins a drag of scene.parts[part] pressed at `press` (top-left-origin pixel). Throws
  // ofs::Error if the press is outside the viewport or misses the part. `scene` and `renderer` must outlive the session.
  DragSession(const Scene& scene, Renderer& renderer, std::size_t part, const Camera& camera,
              const Viewport& viewport, glm::dvec2 press, const DragOptions& options);
  ~DragSession();

  // One mouse event at `pixel`. Throws ofs::Error if the pixel is outside the viewport.
  DragStep update(glm::dvec2 pixel);
  // Where the last step was cut by the work budget (DragStep::cut), the steps at its pixel
  // until one is not, at most `max_steps`: the part catches up, as when the mouse rests before
  // the release (the viewer, `ofs replay`). Empty where it was not cut.
  std::vector<DragStep> catch_up(int max_steps = 200);

  glm::dvec3 delta() const { return translation_ - start_translation_; }  // since the press
  const glm::dvec3& part_translation() const { return translation_; }  // the pose, exactly
  const glm::dvec3& grab_point_at_press() const { return grab_press_; }
  std::size_t part() const { return part_; }
  // The ride-along group's other parts (scene indices; empty without DragOptions::group) and
  // a rider's pose now: its translation at the press moved as the part moved.
  const std::vector<std::size_t>& riders() const { return riders_; }
  glm::dvec3 rider_translation(std::size_t rider) const;
  double begin_ms() const { return begin_ms_; }
  // The moving part's (or group's) exact structure, to keep for a later press of the same part
  // and riders (DragOptions::mover).
  const std::shared_ptr<const ExactMover>& exact_mover() const { return exact_mover_; }
  double tolerance() const { return tolerance_; }
  const std::vector<StoredPair>& stored_pairs() const { return stored_; }
  // Writes the session's pose into the scene (the release), the riders' too, and the part's
  // mate: its old mates are dropped (it moved), the one it ends in (mate()) is recorded. A
  // session that is never committed leaves the scene as it was (a cancelled drag).
  void commit(Scene& scene) const;
  // The mate the part is in at its pose now, from the drag's exact contact: axial when a fit's
  // channel holds it (the line, the part it is in, the gap), pocket when it is pinned by one
  // other part's contacts alone, planar when it rests face on face on its movement surface;
  // nothing otherwise.
  std::optional<Mate> mate() const;
  // The scene's mate this drag began constrained by (DragOptions::mates: axial, pocket, or
  // planar while the part still rests on the other part), and whether the cursor pulled the part
  // out of it (or, planar, it slid off the other part).
  const std::optional<Mate>& mate_at_press() const { return mate_at_press_; }
  bool mate_released() const { return mate_released_; }

 private:
  Ray ray_at(glm::dvec2 pixel) const;
  ItemDepth back_image(const glm::dvec3& t) const;
  glm::dvec3 rider_at(std::size_t rider, const glm::dvec3& t) const;
  Relation relation_at(const glm::dvec3& t) const;
  glm::dvec3 grab_point(const glm::dvec3& t) const { return grab_press_ + (t - start_translation_); }
  glm::dvec3 free_plane_normal() const;
  std::optional<glm::dvec3> move_on_plane(const glm::dvec3& normal, const Ray& ray) const;
  DragStep step_ofs(const Ray& ray, glm::dvec2 pixel, StepTimings& tm);
  glm::dvec3 surface_move(const Ray& ray, glm::dvec2 pixel, StepTimings& tm, DragStep& step, ItemDepth& back,
                          SurfaceChoiceOptions& so);
  DragStep step_keep_clearance(const Ray& ray, glm::dvec2 pixel, StepTimings& tm);
  // From `from` toward `to` keeping the clearance (and never penetrating), sliding on along what
  // it meets for up to `legs` legs (within the plane of normal `on`, when given).
  struct ClearMove {
    glm::dvec3 translation;
    bool blocked;  // it did not reach `to`
  };
  ClearMove keep_clear(const glm::dvec3& from, const glm::dvec3& to, const std::optional<glm::dvec3>& on,
                       int legs) const;
  double clearance_slack() const;
  // The part's lowest point along unit normal n at translation t (min over its vertices of n.x).
  double lowest_along(const glm::dvec3& n, const glm::dvec3& t) const;
  // The move along the mouse ray (along n where the ray grazes the plane, |n.d| < kGrazing)
  // that raises the part by `rise` along n.
  glm::dvec3 rise_along_ray(const glm::dvec3& n, double rise, const Ray& ray) const;
  std::optional<glm::dvec3> at_clearance_over(std::uint32_t face, const Ray& ray) const;
  bool clear_at(const glm::dvec3& t) const;
  bool below_plane(const glm::dvec3& t, std::uint32_t face) const;
  std::optional<glm::dvec3> centred_in(const glm::dvec3& from, const Ray& ray) const;
  std::optional<glm::dvec3> deeper_along(const glm::dvec3& from, const Ray& ray) const;
  std::optional<glm::dvec3> land_at_clearance(const glm::dvec3& t, std::uint32_t face, const Ray& ray) const;
  DragStep step_visible(const Ray& ray, glm::dvec2 pixel, StepTimings& tm);
  DragStep step_mouse_ray(const Ray& ray, glm::dvec2 pixel);
  DragStep step_constrained(const Ray& ray);
  // The snap: on along the ray from t until the part would penetrate (its contact then holds it).
  std::optional<Impact> snap_along(const glm::dvec3& t, const Ray& ray) const;
  // Step 5's check of a move: whether `to` penetrates; with the exact check, a move longer than
  // tuning::kSubstepWidth of the part's width along it is also checked at poses on the way (a
  // quick mouse jump does not carry the part through a table).
  bool move_blocked(const glm::dvec3& from, const glm::dvec3& to) const;
  // A plane move t from `from` that crosses a neighbouring facet of its float32 surface (the
  // facets of one CAD face deviate from each other's planes): t lifted off along the plane's
  // normal n (toward the part) by kLiftTolerances contact tolerances, reached unblocked, and
  // set down along -n onto a facet parallel to the surface within that lift. Nothing when any
  // of that fails, or with a zero tolerance (exact data).
  std::optional<glm::dvec3> lift_off_facets(const glm::dvec3& from, const glm::dvec3& t, const glm::dvec3& n) const;
  std::optional<glm::dvec3> pop_along(const glm::dvec3& t, const Ray& ray) const;
  struct Landing {
    glm::dvec3 translation;
    std::uint32_t face;
  };
  std::optional<Landing> land_on_surfaces(const glm::dvec3& t, const std::vector<SurfaceCandidate>& cands,
                                          const Ray& ray, int tries, bool rise_only) const;
  // The pop (src/core/drag_pop.cpp). up: what supports the part (the scene's up, or the wall it
  // slides on); on_surface: it was on a surface, so with no support it stops at the obstacle.
  struct PopSupport {
    glm::dvec3 up;
    bool on_surface;
    std::optional<FacePlane> wall;  // the steep face a wall-slider is on: it lands only in that plane
  };
  struct PopOutcome {
    enum Kind { Landed, Stopped, Popped, Kept } kind;
    glm::dvec3 translation;
    std::optional<std::uint32_t> face;  // the surface it is on afterwards (none: in front of what was hit)
  };
  PopSupport pop_support(std::optional<std::uint32_t> was_on, const Ray& ray) const;
  // Whether scene face `face` (its normal on the viewer's side) is within kSupportDeg of support.up
  // and, for a part on a wall, lies in the wall's plane (within the contact tolerance).
  bool supports(std::uint32_t face, const PopSupport& support, const Ray& ray) const;
  bool in_plane(std::uint32_t face, const FacePlane& wall) const;
  std::vector<SurfaceCandidate> supporting_first(const std::vector<SurfaceCandidate>& cands,
                                                 const PopSupport& support, const Ray& ray) const;
  std::vector<SurfaceCandidate> supported_surfaces(const std::vector<SurfaceCandidate>& cands, const Ray& ray) const;
  glm::dvec3 stop_at_obstacle(const glm::dvec3& from, const glm::dvec3& to, const glm::dvec3& on) const;
  PopOutcome pop_or_stop(const glm::dvec3& t_prev, const glm::dvec3& t2, const ItemDepth& back,
                         SurfaceChoiceOptions so, const Ray& ray, std::optional<std::uint32_t> was_on) const;
  // pop_or_stop worked out ahead on a second thread while the tight-fit rules before it are
  // tried (src/core/drag_pop.cpp): the same arguments, read when it starts; take() gives what
  // pop_or_stop gives (waits, rethrows its error, adds its exact work to this thread's
  // counters); dropped untaken, its queries are abandoned (ExactSideQueries: within 32 triangle
  // pairs) and it is waited for, its work and any error discarded. Its queries run without the
  // static set's memos, the session's state is only read meanwhile, and `back` must outlive it.
  class PopAhead {
   public:
    PopAhead(const DragSession& s, const glm::dvec3& t_prev, const glm::dvec3& t2, const ItemDepth& back,
             const SurfaceChoiceOptions& so, const Ray& ray, std::optional<std::uint32_t> was_on);
    ~PopAhead();
    PopAhead(const PopAhead&) = delete;
    PopAhead& operator=(const PopAhead&) = delete;
    PopOutcome take();

   private:
    std::atomic<bool> dropped_{false};
    std::future<std::pair<PopOutcome, ExactStats>> result_;
  };
  mutable std::unique_ptr<SideThread> side_;  // PopAhead's thread, made at the first blocked step
  // Whether a deepening from t, where the snap rested the part on its movement surface (plane
  // `surface`; `up`: the snap's contact normal, along the plane's, toward the part), could only
  // skate along it: held by that contact it slides in the plane or above it, and no static face
  // it could meet within the slide allowance of the ray rises more than kLiftTolerances contact
  // tolerances above the plane (no wall, step or part standing on it to deepen against).
  bool skate_only(const glm::dvec3& t, const Ray& ray, const FacePlane& surface, const glm::dvec3& up) const;
  enum class SlideKind { Approach, Pull, Deepen };
  // A blocked move's slide that the step's work budget stopped before the drag could take it
  // (ChainMemo): how far it had got (a valid pose the part is not moved to), the contacts
  // holding it there, its goal and the legs it has run.
  struct SlideProgress {
    glm::dvec3 at{0.0}, goal{0.0};
    std::vector<glm::dvec3> held;
    int legs = 0;  // 0: none (nothing to go on with)
  };
  // The tight-fit slides (drag_fits.cpp). cut: set when the step's work budget stopped it.
  // continuation: the rest of a slide the budget cut (Resume::Slide), from where it stopped,
  // taken when it moves the part a quarter pixel (a deepening: not into free space).
  // unfinished (the blocked chain's slides): with legs, the slide goes on from there toward its
  // goal instead (judged as a slide from `from`); and at the budget the slide stops even where
  // the drag could not take it yet: nothing is returned, *unfinished says where it got to.
  std::optional<glm::dvec3> guided_slide(const glm::dvec3& from, const glm::dvec3& goal, const Ray& ray,
                                         SlideKind kind, bool* pinned = nullptr,
                                         const std::vector<glm::dvec3>& supports = {},
                                         std::vector<glm::dvec3>* met = nullptr,
                                         const std::vector<glm::dvec3>& known_contacts = {},
                                         bool* cut = nullptr, bool continuation = false,
                                         SlideProgress* unfinished = nullptr) const;
  // In a channel (see src/core/channel.h): the pose along the channel nearest the ray, or
  // nothing when the part is not in one, the ray runs along it, or the cursor broke away.
  std::optional<glm::dvec3> follow_channel(const glm::dvec3& from, const Ray& ray);
  // Seen within 15 degrees of a round fit's axis: its ring centring (FitSnap::ring_centrings)
  // from `from`, then the snap down the fit's axis: only when the fit's line passes near the cursor and that gets kDeepenGainPx deeper
  // (into the bore, not skating on its rim); nothing otherwise.
  std::optional<glm::dvec3> drop_into(const glm::dvec3& from, const Ray& ray);
  // Seen within 15 degrees of a round fit's axis: the ring centrings from `from` that keep the
  // grab point near the cursor, each with the bore's axis pointed away from the viewer.
  struct CentredFit {
    glm::dvec3 centred, down;
  };
  std::vector<CentredFit> centrings_down_ray(const glm::dvec3& from, const Ray& ray) const;
  // The fit snap from `from`, then on along the fit's channel (entered); nothing if it does not go in.
  std::optional<glm::dvec3> fit_into(const glm::dvec3& from, const Ray& ray);
  // After a step that slid: enter a channel when one of the candidate lines (from the
  // slides' contact normals and motion) is free at `t` and the part cannot move sideways off
  // it, there and one allowance further along (only there when `held_further_in`: a fit's
  // walls gave the line and the part is at its chamfered mouth). contacts: the contact normals
  // the slides met (they order laterally_confined's directions).
  void maybe_enter_channel(const std::vector<glm::dvec3>& lines, const glm::dvec3& t, const Ray& ray,
                           bool held_further_in = false, const std::vector<glm::dvec3>& contacts = {});
  double pixel_size_at(const glm::dvec3& t, const Ray& ray) const;
  void check_pixel(glm::dvec2 pixel) const;

  const Scene& scene_;
  Renderer& renderer_;
  std::size_t part_;
  Camera camera_;
  Viewport viewport_;
  DragOptions options_;
  ItemDepth static_front_;
  std::unique_ptr<ExactStatic> exact_static_;
  std::shared_ptr<const ExactMover> exact_mover_;
  std::unique_ptr<FitSnap> fit_;  // flush-face corrections into fits
  // The technique's interpenetration check (exact or framebuffer); DragStep::relation is
  // always the exact classification, so that a framebuffer run reports what really happened.
  std::unique_ptr<CollisionChecker> checker_;
  glm::dvec3 start_translation_{0.0};
  glm::dvec3 translation_{0.0};  // the part's world translation now (all poses are world translations)
  std::vector<std::size_t> riders_;
  Part mover_part_;  // the dragged part, or its group as one part (ride_along.h: group_part)
  std::vector<glm::dvec3> rest_vertices_;  // its world vertices at rest
  Bounds rest_box_;                        // their box
  glm::dvec3 grab_press_{0.0};   // grab point at the press (world)
  glm::dvec2 prev_pixel_{0.0};
  bool last_cut_ = false;  // the last step's DragStep::cut
  std::optional<std::uint32_t> current_face_;
  double scene_size_ = 1.0;      // bounding-sphere diameter: bounds for snaps and pops
  double tie_tolerance_ = 0.0;   // raster depth tolerance
  double begin_ms_ = 0.0;
  // Framebuffer check only (it cannot measure a stored interference): pressed while
  // interpenetrating, the part moves without the check until clear.
  bool stuck_ = false;
  double tolerance_ = 0.0;
  std::vector<StoredPair> stored_;
  std::vector<std::size_t> stored_k_;  // their indices in exact_static_
  std::vector<std::size_t> engaged_at(const glm::dvec3& t) const;
  Relation last_relation_ = Relation::Separate;  // of the last step's pose
  std::optional<glm::dvec3> channel_;  // the line the contacts confine the part to, if any
  struct PinMemo {
    glm::dvec3 pose;  // where the last step left the part pinned
    glm::dvec3 push;  // the unit direction it was pushed in
  };
  std::optional<PinMemo> pin_memo_;
  // A blocked move whose rules the work budget stopped before one applied (DragStep::cut, moves
  // "kept cut"): the part stayed at `pose`. The next step from there at the same pixel (the
  // mouse rests: the viewer's go_on, catch_up) goes on with rule `rule` (1 approach, 2 pull,
  // 3 deepen) from where its slide got to; the rules before it are not run again. A step at
  // another pixel starts them again (a slide suspended toward the last pixel's goal and taken
  // up under the new cursor goes elsewhere than either: a turned pin then missed its bore). So
  // a blocked step costs the budget and one leg (the ToyCar's glass in its frame: 4.8M work
  // units in one step before), and the rules' answer comes once the mouse rests.
  struct ChainMemo {
    glm::dvec3 pose{0.0};
    glm::dvec2 pixel{0.0};
    int rule = 1;
    SlideProgress slide;
    bool pinned = false;  // the approach's (it converged against three contacts)
  };
  std::optional<ChainMemo> chain_memo_;
  bool pinned_last_ = false;  // the last step left the part pinned (a pocket)
  bool guided_last_ = false;  // the last blocked step was guided by the fit or the approach (PopAhead's start)
  // Where the work budget cut a step's guidance (DragStep::cut), what the next step at the same
  // pixel from the pose it left (`at`) goes on with: the slide it stopped (toward `goal`, with
  // the contacts it holds there: deepen, pull), the settling (a deepening, else the fit snap)
  // it did not start after a snap or a slide, or the channel recognition from `lines`.
  struct Resume {
    enum What { Slide, Settle, Channel } what = Slide;
    glm::dvec3 at{0.0};
    glm::dvec2 pixel{0.0};
    SlideKind kind = SlideKind::Approach;  // Slide
    glm::dvec3 goal{0.0};
    std::vector<glm::dvec3> held;
    std::optional<Impact> snap;        // Settle: the snap that brought the part to `at`, if one did
    std::vector<glm::dvec3> lines;     // Channel: maybe_enter_channel's candidates
  };
  std::optional<Resume> resume_;
  // The step's work budget: this thread's exact work count (ExactStats::work) at which its
  // guidance stops (0: none), and whether it has been reached.
  std::uint64_t step_work_until_ = 0;
  bool over_budget() const { return step_work_until_ != 0 && exact_stats().work() >= step_work_until_; }
  // A blocked move's rules get a budget of their own, from where they start (ChainMemo): the
  // work count at which their slides stop unfinished (0: none). What the step spent before them
  // (the check, the fit at the last pose) does not cut them.
  std::uint64_t chain_work_until_ = 0;
  std::optional<Mate> mate_at_press_;
  bool mate_released_ = false;
  std::vector<std::size_t> static_parts_;  // exact_static_'s parts (scene indices), in its order
  std::size_t mate_other_k_ = 0;   // a planar mate's other part, in exact_static_
  std::uint32_t mate_face_ = 0;     // and its face (global id)
  void apply_mate_at_press();
  bool hold_by_mate(const Ray& ray);
  std::optional<DragStep> planar_mate_step(const Ray& ray);
};

}  // namespace ofs
