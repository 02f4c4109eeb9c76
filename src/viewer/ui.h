// The viewer's panels, Dear ImGui immediate mode, called once a frame: the main panel (open,
// technique, collision, layout, edit), the stats panel, the status line, the loading progress
// and the modals (save as, unsaved changes at quit).
#pragma once

#include "src/viewer/app.h"

namespace ofs::viewer {

// Builds this frame's panels and records their rectangles in app.ui_rects.
void draw_ui(App& app);

// Records the current ImGui window's rectangle in app.ui_rects (the mouse goes to it).
void remember_rect(App& app);

// The Parts panel (src/viewer/ui_parts.cpp): the view aids (edges, X-ray, section, measure,
// hide / isolate / show), the part tree with its search field, and the keys.
void parts_panel(App& app);

}  // namespace ofs::viewer
