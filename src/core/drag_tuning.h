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

}  // namespace ofs::tuning
