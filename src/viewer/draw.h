// Drawing the views: each shown view's image (render/view_renderer.h, with the selection and
// the drag's movement surface highlighted), copied into the window under ImGui, the four-view
// borders and labels, and the axis handles; and window screenshots.
#pragma once
#include <string>

#include "src/viewer/app.h"

namespace ofs::viewer {

// Re-renders the views if app.dirty_views, then adds their borders, labels and handles to the
// background draw list (present_views copies the images). Call between ImGui::NewFrame and
// ImGui::Render, with the window's context current.
void draw_views(App& app);
// Copies each shown view's last render into the window (framebuffer 0 bound, before ImGui
// draws over it).
void present_views(const App& app);
// Frees the views' textures (before the context goes).
void free_view_textures(App& app);
// Reads the window's back buffer (after ImGui's draw data is rendered) and writes a PNG.
// Throws ofs::Error naming the path if it cannot be written.
void write_screenshot(int width, int height, const std::string& path);

}  // namespace ofs::viewer
