// The drag's options and its step's outcome: what a caller gives DragSession (DragOptions) and
// what each mouse event gives back (DragStep: the pose, the surface, the exact relation, the
// step's trace of moves, its timings and exact work).
#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "geometry/exact/exact.h"
#include "geometry/exact/stats.h"
#include "geometry/raycast.h"
#include "geometry/scene.h"
#include "render/renderer.h"
#include "src/core/clearance.h"
#include "src/core/drag_tuning.h"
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
  // Stop at clearance C (src/core/keep_clearance.h): > 0, the part (or group) never comes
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
  // The grab point given (world) instead of the part's point under the press: the viewer's
  // handles, whose point on the handle's axis or plane follows the cursor. The press must still
  // be inside the viewport; it need not hit the part.
  std::optional<glm::dvec3> grab;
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

// What moved the part in a step, in the order the stages ran (DragStep::moves). The stages are
// DESIGN.md's "The drag step": the plane move (Plane, or Free on the free-space plane; Resume
// where the last step's cut guidance goes on instead), the settling after it (Snap, Deepen,
// FitSnap), a blocked move's rules (FitChannel, Approach, Pull, Deepen, Pinned, then the pop:
// Landed, Stopped, Popped, Kept), Cut where the work budget stopped the guidance. Channel: the
// part followed its fit's line (no plane move); FitChannel: it was centred into a fit first.
// Mates: MatePlane (the planar mate's plane instead of the surface's), MateHeld (a pocket holds
// it). Keep-clearance: Held (in what it went into), Out (pulled out), Fit (centred in a bore).
enum class Move : std::uint8_t {
  Plane,
  Free,
  Resume,
  Snap,
  Approach,
  Pull,
  Deepen,
  FitSnap,
  FitChannel,
  Channel,
  Pinned,
  Landed,
  Stopped,
  Popped,
  Kept,
  Cut,
  MatePlane,
  MateHeld,
  Held,
  Out,
  Fit,
};
// The move's word in a trace ("plane", "fit snap", "mate held", ...).
const char* to_string(Move m);
// The moves space-separated, as the step traces print them ("plane snap deepen").
std::string moves_text(const std::vector<Move>& moves);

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
  // What moved the part, in order (the step's trace; moves_text spells it out).
  std::vector<Move> moves;
  bool has(Move m) const;  // whether m is among the moves
  // With DragOptions::report_engaged: the stored pairs (scene part indices) that still
  // interfere deeper than the tolerance at this pose.
  std::vector<std::size_t> engaged;
  // With DragOptions::clearance: the moved part's (or group's) clearance at this pose.
  std::optional<Clearance> clearance;
  // The step's guidance stopped at the work budget (DragOptions::step_work_budget): the part
  // is short of where the guidance would take it. Call update again (the same pixel, if the
  // mouse has not moved; or catch_up) to go on; moves then ends in Move::Cut too.
  bool cut = false;
};

}  // namespace ofs
