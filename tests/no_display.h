// Headless GL tests render with DISPLAY (and WAYLAND_DISPLAY) unset, before any GL: the EGL
// context must not need a display server. Include once per test program; kNoDisplay is true.
#pragma once
#include <cstdlib>

namespace ofs::headless {

inline const bool kNoDisplay = [] {
  unsetenv("DISPLAY");
  unsetenv("WAYLAND_DISPLAY");
  return true;
}();

}  // namespace ofs::headless
