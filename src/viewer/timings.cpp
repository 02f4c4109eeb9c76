// The viewer's own timings (--timings FILE).
#include "src/viewer/timings.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "geometry/error.h"
#include "src/viewer/app.h"

namespace ofs::viewer {

namespace {

double ms_between(ViewerTimings::Clock::time_point a, ViewerTimings::Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// q-quantile by linear interpolation between order statistics (as benchmarks/bench_common.h);
// NaN for an empty sample.
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double at = q * double(v.size() - 1);
  const std::size_t lo = std::size_t(std::floor(at)), hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (v[hi] - v[lo]) * (at - double(lo));
}

double largest(const std::vector<double>& v) { return v.empty() ? NAN : *std::max_element(v.begin(), v.end()); }

std::string quoted(const std::string& s) {
  std::string r = "\"";
  for (const unsigned char c : s) {
    if (c == '"' || c == '\\')
      r += '\\', r += char(c);
    else if (c == '\n')
      r += "\\n";
    else if (c < 0x20) {
      char u[8];
      std::snprintf(u, sizeof u, "\\u%04x", c);
      r += u;
    } else
      r += char(c);
  }
  return r + "\"";
}

std::string number(double v) {  // JSON has no NaN: an empty sample is null
  if (!std::isfinite(v)) return "null";
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", v);
  return b;
}

// The definitions, written into the file with the numbers.
constexpr const char* kMethod =
    "viewer's own steady-clock timings (--timings): frame = ImGui new frame to swap, with glFinish before and "
    "after the swap, over the frames that rendered the scene (views re-rendered every frame outside a drag, at "
    "each step in one; frames_reused: the others, not timed); scene_ms: the views' render within a frame; "
    "grab = press callback to the end of the first frame after it (grab_session_ms: to the drag session ready); "
    "drag frame = first cursor event of a later drag frame that stepped the part to the end of that frame "
    "(drag_frame_moves_max: most cursor events stepped in one; drag_step_ms: each event's drag step); "
    "quantiles interpolated";

}  // namespace

void ViewerTimings::grabbed(Clock::time_point t0, const std::string& part) {
  if (!on) return;
  grab_session_ms.push_back(ms_between(t0, Clock::now()));
  dragged = part;
  press_at_ = t0;
  move_at_.reset();
  frame_moves_ = 0;
}

void ViewerTimings::moved(Clock::time_point t0) {
  if (!on) return;
  drag_step_ms.push_back(ms_between(t0, Clock::now()));
  if (press_at_) return;  // in the grab's frame: counted in grab_ms
  if (!move_at_) move_at_ = t0;
  ++frame_moves_;
}

void ViewerTimings::frame_done(double draw_ms, double scene, double swap, bool with_scene) {
  if (!on) return;
  const Clock::time_point now = Clock::now();
  if (with_scene) {
    frame_ms.push_back(draw_ms + swap);
    scene_ms.push_back(scene);
    swap_ms.push_back(swap);
  } else {
    ++frames_reused;
  }
  if (press_at_) {
    grab_ms.push_back(ms_between(*press_at_, now));
    press_at_.reset();
  } else if (move_at_) {
    drag_frame_ms.push_back(ms_between(*move_at_, now));
    drag_frame_moves.push_back(frame_moves_);
  }
  move_at_.reset();
  frame_moves_ = 0;
}

void write_timings(const App& app, const std::string& path) {
  const ViewerTimings& t = app.timings;
  char date[32] = "";
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  const char* display = std::getenv("DISPLAY");
  std::size_t moves_max = 0;
  for (std::size_t n : t.drag_frame_moves) moves_max = std::max(moves_max, n);
  std::ostringstream o;
  o << "{\n"
    << "  \"scene\": " << quoted(app.source) << ",\n"
    << "  \"triangles\": " << (app.has_scene ? app.triangles : 0) << ",\n"
    << "  \"parts\": " << (app.has_scene ? app.scene.parts.size() : 0) << ",\n"
    << "  \"width\": " << app.width << ", \"height\": " << app.height << ",\n"
    << "  \"views\": " << shown_views(app.layout).size() << ",\n"
    << "  \"display\": " << quoted(std::string("DISPLAY=") + (display ? display : "") + ", " + t.renderer) << ",\n"
    << "  \"date\": " << quoted(date) << ",\n"
    << "  \"method\": " << quoted(kMethod) << ",\n"
    << "  \"frames\": " << t.frame_ms.size() << ",\n"
    << "  \"frames_reused\": " << t.frames_reused << ",\n"
    << "  \"frame_ms_median\": " << number(quantile(t.frame_ms, 0.5)) << ",\n"
    << "  \"frame_ms_p95\": " << number(quantile(t.frame_ms, 0.95)) << ",\n"
    << "  \"frame_ms_max\": " << number(largest(t.frame_ms)) << ",\n"
    << "  \"scene_ms_median\": " << number(quantile(t.scene_ms, 0.5)) << ",\n"
    << "  \"swap_ms_median\": " << number(quantile(t.swap_ms, 0.5)) << ",\n"
    << "  \"dragged\": " << quoted(t.dragged) << ",\n"
    << "  \"grabs\": " << t.grab_ms.size() << ",\n"
    << "  \"grab_ms\": " << number(largest(t.grab_ms)) << ",\n"
    << "  \"grab_session_ms\": " << number(largest(t.grab_session_ms)) << ",\n"
    << "  \"drag_frames\": " << t.drag_frame_ms.size() << ",\n"
    << "  \"drag_frame_ms_median\": " << number(quantile(t.drag_frame_ms, 0.5)) << ",\n"
    << "  \"drag_frame_ms_p95\": " << number(quantile(t.drag_frame_ms, 0.95)) << ",\n"
    << "  \"drag_frame_ms_max\": " << number(largest(t.drag_frame_ms)) << ",\n"
    << "  \"drag_frame_moves_max\": " << moves_max << ",\n"
    << "  \"static_images\": " << t.static_images << ",\n"
    << "  \"drag_moves\": " << t.drag_step_ms.size() << ",\n"
    << "  \"drag_step_ms_median\": " << number(quantile(t.drag_step_ms, 0.5)) << ",\n"
    << "  \"drag_step_ms_p95\": " << number(quantile(t.drag_step_ms, 0.95)) << ",\n"
    << "  \"drag_step_ms_max\": " << number(largest(t.drag_step_ms)) << "\n"
    << "}\n";
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << o.str();
    f.close();
    if (!f) throw Error("--timings " + path + ": cannot write " + tmp);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw Error("--timings " + path + ": cannot write (" + ec.message() + ")");
}

}  // namespace ofs::viewer
