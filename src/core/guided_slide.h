// Guided slide (god-object / proxy motion, Zilles & Salisbury 1995, Ruspini et al. 1997): move
// a part from a valid pose toward a goal pose, sliding along the contacts that block it with
// exact time-of-impact legs, as a chamfer guides a real bolt into its hole.
#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "geometry/camera.h"
#include "geometry/exact/exact.h"

namespace ofs {

struct SlideResult;

// Keeps the grab point within `max_distance` of the mouse ray during the slide, so that the
// part never leaves the cursor by more than a few pixels.
struct SlideCap {
  Ray ray;
  glm::dvec3 grab_minus_translation{0.0};  // grab point = translation + this
  double max_distance = 0.0;
  // Contacts a leg moves away from are dropped once it has moved (only those it slides along
  // stay active): for a part sliding over a finely tessellated curved surface, which meets a new
  // facet every leg. Off: every contact met stays a constraint (the slides into fits).
  bool leave_contacts = false;
  // Contact normals known to hold at `from` (a snap's, met moving toward the goal): the first
  // leg starts projected on them instead of meeting them again with a time of impact at s = 0.
  std::vector<glm::dvec3> known_contacts{};
  // An escape (the directions tried when the contacts' cone blocks every remaining motion) is
  // not tried once the goal is this close: it could gain no more than that (the drag: an eighth
  // of a pixel, which no one sees). 0: always tried.
  double min_escape = 0.0;
  // A work budget (the drag step's, DragOptions::step_work_budget): once this thread's exact
  // work count (exact_stats().work()) has reached work_until, the slide stops at the end of its
  // next leg where may_stop accepts the slide so far (SlideResult::cut set; every leg end is a
  // valid pose, so stopping there keeps every guarantee). At least one leg is run. 0: no
  // budget. Deterministic: the count depends on the queries alone, not on the clock.
  std::uint64_t work_until = 0;
  std::function<bool(const SlideResult&)> may_stop{};
  // A second work count (0: none) at which the slide stops, after a first leg, even where
  // may_stop rejects the slide so far, and before a snap or an escape (several exact queries
  // each): the drag's blocked chain, which then ends the step at the last valid pose and goes
  // on later (`active` and `legs` of the result let a later call continue from r.translation).
  std::uint64_t stop_until = 0;
};

struct SlideResult {
  glm::dvec3 translation{0.0};  // never Penetrating when `from` was not
  bool converged = false;       // stopped because the contacts block all remaining motion
  bool capped = false;          // stopped at the lateral cap
  bool reached_goal = false;
  bool cut = false;                 // stopped at the work budget (SlideCap::work_until)
  int constraints = 0;              // independent contact normals active at the end
  std::vector<glm::dvec3> normals;  // the contact normals met, in order
  std::vector<glm::dvec3> active;   // the contacts holding the part at the end (the working set)
  int legs = 0;                     // legs run in all (max_legs counts those since a re-snap)
};

// The offset of point p from the ray's line, orthogonal to the ray (zero when p is on it).
glm::dvec3 ray_offset(const Ray& ray, const glm::dvec3& p);

// A pose the contacts pin down (a bolt centred in its hole) is a rational point that rounded
// doubles approach only to within ulps, while a zero-clearance fit admits no pose off it: the
// nearest points of coarser dyadic grids (2^-32 .. 2^-48 m, where scene coordinates usually
// live) within `tolerance` of t, the first that does not penetrate (exact check), or nothing.
std::optional<glm::dvec3> snap_to_dyadic(const ExactMover& mover, const ExactStatic& scene, const glm::dvec3& t,
                                         double tolerance);

// Projection of v onto the cone {x : dot(n_i, x) >= 0 for all i} (nearest point), by
// enumerating active sets of up to three normals. Exact enough for steering: the legs it
// produces are checked by the exact core.
glm::dvec3 project_on_constraints(const glm::dvec3& v, const std::vector<glm::dvec3>& normals);

// Slides from `from` (not Penetrating) toward `goal` in at most `max_legs` exact legs; out of
// legs near a pinned pose (many tiny legs across a polygonal chamfer's facets) it snaps onto
// the contacts' exact point (snap_to_dyadic) and goes on once, for max_legs more. max_legs <= 0:
// no leg, no snap.
inline constexpr int kSlideLegs = 96;
SlideResult guided_slide(const ExactMover& mover, const ExactStatic& scene, const glm::dvec3& from,
                         const glm::dvec3& goal, const SlideCap& cap, int max_legs = kSlideLegs);

}  // namespace ofs
