// The drag's tuning table: every angle and pixel threshold the techniques and the tight-fit
// guide decide by, each with its reason (pixels at the grab point's depth unless said
// otherwise). Lengths in the scene's units are relative to the contact tolerance or the scene.
#pragma once
#include <cmath>
#include <cstdint>

#include <glm/glm.hpp>

namespace ofs::tuning {

// |cos| of the angle between a movement plane's normal and the mouse ray below which the
// plane is seen edge-on (within ~6 degrees) and not moved on: the ray meets it arbitrarily far
// away (a hole's wall seen from above).
inline constexpr double kGrazing = 0.1;
// How far (pixels at the grab point's depth) a guided slide may take the grab point from the
// mouse ray: the user's "within 3 px of the hole", plus the press's and the cursor's
// rounding to whole pixels.
inline constexpr double kSlideAllowancePx = 5.0;
// The least depth gain (pixels) that makes a deepening slide a move rather than a skate.
inline constexpr double kDeepenGainPx = 4.0;
// Less motion than this (pixels) is no slide: no one sees it, and a part pressed flat against a
// wall moves that far by rounding alone. A slide whose goal is nearer than half of it is not run
// (no leg takes the part further from the goal: it could not get that far).
inline constexpr double kMinSlidePx = 0.25;
// A pull (a slide sideways toward the cursor, guided by a fit) is tried only with the grab point
// this far (pixels) off the ray, and taken only when it comes this much nearer the cursor.
inline constexpr double kPullGainPx = 1.0;
// A keep-clearance part goes on along the ray (into a bore) only when that gets it this much
// (pixels) deeper with the grab point within as much of the cursor.
inline constexpr double kClearanceDeepenPx = 1.0;
// A slide's escape (the directions tried when the contacts' cone blocks every remaining motion)
// is not tried once the goal is this close (pixels): it could gain no more than that.
inline constexpr double kMinEscapePx = 0.125;
// A part held by its contacts (in a channel, or pinned in a pocket) stays held until the
// cursor is this far (pixels) from its grab point: then the user is pulling it out.
inline constexpr double kBreakawayPx = 40.0;
// How far (pixels) a round fit's centring may move the part toward its bore's axis (the fit
// snap's ring centring): a separately tessellated shaft stuck on a chamfer at a steep view can
// be further off than the slide allowance; the axis must still pass near the cursor.
inline constexpr double kRingReachPx = 24.0;
// Two contact normals count as orthogonal (a hole's wall to its axis) or as one direction when
// |cos| (or |sin|) of their angle is below this: 1e-3 (0.06 deg). Exact data gives exact zeros;
// float32 vertices tilt a small facet's normal by up to ~1e-5 (a turned CAD export), while the
// features these tests separate (a wall from a 45-degree chamfer, the facets of a 48-gon) differ
// by degrees.
inline constexpr double kOrthogonal = 1e-3;
// The plane techniques (the axis handles, the free-space lift): an axis plane whose normal is
// within this |cos| of orthogonal to the ray (seen edge-on), or an axis within this sin^2 of the
// ray, is not moved on: near its horizon a pixel is an arbitrarily long move.
inline constexpr double kPlaneEdgeOnCos = 1e-6;
inline constexpr double kAxisAlongRaySin2 = 1e-9;
// A fit's line (a channel, a round fit's axis) seen within 15 degrees of the mouse ray: the ray
// runs along it, so its nearest point to the ray is ill-defined and the plane rules apply
// instead of the channel; a round fit seen so is entered down its axis (the ring centring, then
// the snap along the bore). Squared sine of the angle (sin^2 15 deg = 0.0670).
inline constexpr double kAlongAxisSin2 = 0.067;
// The part's own round axes (the seeds of the ring centrings) are looked at first within a
// wider cone, sin^2 = 0.1 (18.4 deg): a bore's axis lies a few degrees off the part's.
inline constexpr double kRoundAxesSin2 = 0.1;
// A pinned part pushed again within 15 degrees of the push that pinned it is held by the same
// contacts (the pin memo): the slides are not redone.
inline const double kSamePushCos = std::cos(glm::radians(15.0));
// A contact a slide meets lies along one of its supports (the surface it slides on) when their
// normals are within ~16 degrees (cos 0.96): the facets of a chamfer, of a float32 face.
inline constexpr double kAlongSupportCos = 0.96;
// A face supports a popped part when its normal (toward the viewer) is within this angle
// (degrees) of the drag's up: the scene's +Y, or the wall the part slides on. Steeper faces are
// walls: a pop lands on them only when the part was in free space (issue 13).
inline constexpr double kSupportDeg = 45.0;
// How many of the pop's candidate faces (best first, supporting ones before the others) are
// placed and settled exactly at most, and how many the raster proposes to choose them from.
inline constexpr int kLandingTries = 8;  // placements further apart than the contact tolerance
inline constexpr int kLandingCandidates = 64;
// A move longer than this fraction of the part's box width along it is checked at poses that
// far apart on the way too (at most kMoveSubsteps poses): the discrete check at the end alone
// lets a quick mouse jump carry a chair through a table.
inline constexpr double kSubstepWidth = 0.25;
inline constexpr int kMoveSubsteps = 16;
// How far (in contact tolerances) a plane move that crosses a neighbouring facet of its surface
// is lifted off before its snap sets it down. The facets of one float32 CAD face miss each
// other's planes by their vertices' rounding times a sliver's aspect (a block's top fanned
// around its hole: ~5 tolerances); 64 is 15 um in a 0.6 m scene, and the snap takes it back.
inline constexpr double kLiftTolerances = 64.0;
// Exact legs of a part stopped at an obstacle sliding on along it (within its surface).
inline constexpr int kStopLegs = 4;
// Legs of a keep-clearance part going on along the mouse ray (into a bore, along its facets).
inline constexpr int kClearanceLegs = 12;
// The drag step's work budget in exact work units (DragOptions::step_work_budget; a triangle
// pair or a BVH node pair, ExactStats::work): a step's guidance stops at the end of a leg once
// it has spent this many. A unit costs ~0.1 us on the 2-core CI machine, so this keeps a step's
// guidance to about 15-20 ms plus one leg: the 100k-triangle ball over a bumpy terrain (legs of
// ~30k units; with the raster's 8 ms for such a mover) stays within the 33 ms a user does not
// feel, where it took up to 108 ms. The paper's scenes, the 13k and 100k terrains, the channel,
// the turned assembly and linkrods.step never meet it; the 1M terrain, the 100k-triangle mover,
// two steps of the 100k turned assembly and the last steps of a few separately tessellated
// seatings (one took 467 ms) do.
inline constexpr std::uint64_t kStepWorkBudget = 150000;

}  // namespace ofs::tuning
