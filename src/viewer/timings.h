// ViewerTimings: the viewer's own timings, recorded with --timings FILE and written as one JSON
// object when the viewer exits (the format benchmarks/report.py reads as viewer.json).
//
// What is timed (steady clock, milliseconds):
// - a frame: the main loop's draw, from ImGui's new frame to the swap: the scene's views
//   rendered, the panels, glFinish, the swap and glFinish again. Only frames that render the
//   scene count (while timing, every frame outside a drag re-renders the views; during a drag,
//   as always, a frame does when a step moved the part); the others are only counted;
// - a grab: from the mouse-button callback of the press that began a drag to the end of the
//   first frame drawn after it (grab_ms), and to the drag session being ready (grab_session_ms);
// - a drag frame: each later frame of a drag in which the cursor moved the part, from the
//   first cursor callback of that frame to the end of the frame (the drag steps plus the draw).
#pragma once
#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace ofs::viewer {

struct App;

struct ViewerTimings {
  using Clock = std::chrono::steady_clock;
  bool on = false;
  std::string renderer;  // GL_RENDERER, for the record

  std::vector<double> frame_ms, scene_ms, swap_ms;  // every frame that rendered the scene (scene_ms: that render)
  std::size_t frames_reused = 0;                    // frames that showed the views' last image
  std::size_t static_images =
      0;  // drag frames that drew the parts that stay (once per press and view when the camera stays)
  std::vector<double> grab_ms, grab_session_ms;  // every drag begun
  std::vector<double> drag_frame_ms;             // every later drag frame that stepped the part
  std::vector<double> drag_step_ms;              // every cursor event that stepped a drag
  std::vector<std::size_t> drag_frame_moves;     // steps in each drag frame
  std::string dragged;                           // the part of the last drag begun

  // Called by the input callbacks: a press began a drag of `part` (pressed at t0, the session
  // ready now), and a cursor event at t0 stepped the drag (the step ended now).
  void grabbed(Clock::time_point t0, const std::string& part);
  void moved(Clock::time_point t0);
  // Called by the main loop once a frame is drawn and swapped: draw_ms (new frame to glFinish),
  // scene_ms (the views' render within it) and swap_ms (swap and glFinish); `scene`: whether
  // the frame rendered the scene.
  void frame_done(double draw_ms, double scene_ms, double swap_ms, bool scene);

 private:
  std::optional<Clock::time_point> press_at_, move_at_;
  std::size_t frame_moves_ = 0;
};

// Writes the JSON object to `path` (through a temporary file renamed over it). Throws
// ofs::Error naming the path if it cannot be written.
void write_timings(const App& app, const std::string& path);

}  // namespace ofs::viewer
