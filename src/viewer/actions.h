// The viewer's commands (menu items, keys and drops all call these): open, save, undo / redo,
// rotate, frame, technique choice, quit. Each reports its outcome with say() / fail(); none
// throws.
#pragma once
#include <string>

#include "src/viewer/app.h"

namespace ofs::viewer {

// Starts loading `path` on the worker thread (refused while a drag or another load runs).
void open_scene(App& app, const std::string& path);
// Once a frame: installs a finished load (new renderer, cameras, empty history) or reports
// its error and keeps the current scene.
void poll_loader(App& app);
// Ctrl+S: writes to save_path (atomic); without one (builtin, mesh files) opens Save as.
void save(App& app);
// Saves to `path` and makes it the save path. Returns false on failure (message shown).
bool save_as(App& app, const std::string& path);
void undo(App& app);
void redo(App& app);
// R / Shift+R (axis 1, sign +-1) and E (the view axis rounded to a world axis) on the
// selected part; refused with a message if the turned part would penetrate.
void rotate_selected(App& app, int axis, int sign);
// T: the next click (not a drag) turns the selected part flush (src/core/flush_turn.h) onto the
// face clicked, with its most nearly opposite face; a click on the selected part itself turns
// the clicked face flush onto the face the part rests on. Refused with one line when it would
// interpenetrate; undoable. Esc or T again cancels.
void begin_flush_turn(App& app);
void flush_turn_at(App& app, glm::dvec2 window_pixel);
// F: frames the selection (or everything) in the view under the cursor (or every view).
void frame_selection(App& app);
void set_technique(App& app, const Technique& t);
// Window close / Ctrl+Q: asks first when there are unsaved changes.
void request_quit(App& app);
// Drops the opened document's bytes (before another opens, at exit).
void close_document(App& app);
// The window title: "ofs-viewer - SOURCE" plus " *" with unsaved changes.
std::string window_title(const App& app);

}  // namespace ofs::viewer
