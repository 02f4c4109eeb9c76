// The viewer's panels, Dear ImGui immediate mode, called once a frame: the main panel (open,
// technique, collision, layout, edit), the stats panel, the status line, the loading progress
// and the modals (save as, unsaved changes at quit).
#pragma once

#include "src/viewer/app.h"

namespace ofs::viewer {

// Builds this frame's panels and records their rectangles in app.ui_rects.
void draw_ui(App& app);

}  // namespace ofs::viewer
