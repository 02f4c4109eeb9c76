// Dragging parts: the left-button press / move / release of the viewer, running the chosen
// technique through DragSession (a handle's drag too: the axis technique with the handle's
// point as the grab point), plus Depth-Pop (wheel), Shift-lift and Esc-cancel, which change the
// session without a new one. Every step's pose is exact; the scene changes only at release,
// as one undoable Edit.
#pragma once
#include <optional>

#include "src/viewer/app.h"

namespace ofs::viewer {

// The part under window pixel p in the view it lies in (nearest ray hit), or nothing.
std::optional<std::size_t> pick_part(const App& app, glm::dvec2 window_pixel);
// The same with the triangle (index in that part) the ray meets first.
// The nearest visible face under a window pixel: hidden parts and the half the section plane
// cuts away are passed through (what the user cannot see cannot be picked).
struct PickedFace {
  std::size_t part;
  std::uint32_t triangle;
  glm::dvec3 point{0.0};  // world
};
std::optional<PickedFace> pick_face(const App& app, glm::dvec2 window_pixel);
// Left press at window pixel p: selects the part under it (or clears the selection) and
// begins a drag on it; with the axis technique a press on a handle of the selected part
// begins a handle drag. Returns whether a drag began. Errors (framebuffer collision not
// available, ...) are shown as messages.
bool press(App& app, glm::dvec2 window_pixel);
// Readies the first grab after a load or a turn (App::drag_warm): a software rasterizer's
// first drag session and first drag frame at the view's size pay for memory and program
// variants they then keep (on llvmpipe some 50 and 30 ms of a ~110k-triangle grab). This makes
// every part's own structure (keep_part_structures), begins a drag session on the largest
// visible part at a pixel of the first shown view that hits it, and draws one drag frame into
// each shown view while it lives (ViewRenderer::prepare_drag_frames), then ends it; the scene
// is unchanged and nothing is selected. Does nothing during a drag or without a scene; a
// failure is ignored (only the first grab is slower).
void warm_up_drag(App& app);
// A cursor move during a drag (clamped to the drag's view).
void move(App& app, glm::dvec2 window_pixel);
// Where the last step's guidance stopped at the step's work budget (DragStep::cut: the part is
// short of where it goes), one more step at the same pixel; the main loop calls it each frame,
// so the part catches up while the mouse rests. Whether it stepped.
bool go_on(App& app);
// Wheel during a drag: step through the contact poses along the mouse ray (+1 farther,
// -1 nearer; DragSession::depth_pop).
void depth_pop(App& app, int steps);
// Shift pressed / released during a drag: move on the free-space plane / back to the technique
// (DragSession::set_technique: the same session, from the pose shown).
void lift(App& app, bool on);
// The panel's or a key's technique during a drag (`axis`: the panel's axis choice on the part):
// the drag goes on with it from its next step (after the Shift release, when lifted). Not during
// a handle drag. False (with a message) where it cannot.
bool switch_technique(App& app, const Technique& panel);
// Release: commits the pose as one Edit (nothing if the part did not move) and prints a line
// with the path, camera and size so `ofs replay` can repeat the drag.
void release(App& app);
// Esc: ends the drag and leaves the part at its start pose.
void cancel(App& app);
// The contact tolerance drags use: the panel's / --tolerance value, else the scene's default
// (geometry/tolerance.h, computed once per opened scene).
double tolerance_of(App& app);
// The scene as shown this frame: the dragged part (and its riders) at the drag pose (restored
// by the guard).
struct ShowDragPose {
  explicit ShowDragPose(App& app);
  ~ShowDragPose();
  App& app;
  glm::dvec3 saved{0.0};
  std::vector<glm::dvec3> saved_riders;
};

}  // namespace ofs::viewer
