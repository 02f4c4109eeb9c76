// Tuning constants of the drag (pixels at the grab point's depth unless said otherwise),
// shared by the step (drag_session.cpp) and the tight-fit guidance (drag_fits.cpp).
#pragma once

namespace ofs::tuning {

// |cos| of the angle between a movement plane's normal and the mouse ray below which the
// plane is seen edge-on and not moved on.
inline constexpr double kGrazing = 0.1;
// How far (pixels at the grab point's depth) a guided slide may take the grab point from the
// mouse ray: the user's "within 3 px of the hole", plus the press's and the cursor's
// rounding to whole pixels.
inline constexpr double kSlideAllowancePx = 5.0;
// The least depth gain (pixels) that makes a deepening slide a move rather than a skate.
inline constexpr double kDeepenGainPx = 4.0;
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

}  // namespace ofs::tuning
