// Mouse and keyboard: GLFW callbacks that turn events into the viewer's commands and drags
// (installed before ImGui's, which chain to them). Events over a panel go to ImGui only.
#pragma once

#include "src/viewer/app.h"

namespace ofs::viewer {

// Installs the mouse, drop and close callbacks on app.window (glfwSetWindowUserPointer =
// &app). Call before ImGui_ImplGlfw_InitForOpenGL(window, true), whose callbacks chain to them.
void install_input(App& app);
// Replaces ImGui's key and char callbacks by a queue (call after ImGui's init). ImGui 1.86
// samples key state once a frame, so a press and release between two frames (as xdotool
// sends them, or a fast typist) would be lost; drain_input hands the events to ImGui and to
// the viewer's shortcuts in order, at most one event per key per frame.
void install_key_queue(App& app);
// Once a frame, before ImGui_ImplGlfw_NewFrame. Returns whether events are still queued (the
// main loop then polls instead of waiting).
bool drain_input(App& app);
// Steps the drag to the latest cursor position, if one is pending. Cursor events during a drag
// are coalesced: each frame steps once, to where the cursor is (a step slower than the events'
// rate would otherwise queue them, and one frame would run dozens of steps). Called once a
// frame and before any other input is handled (a release, a key, the wheel act after the move).
void flush_move(App& app);

}  // namespace ofs::viewer
