// The drag step's clock: steady time points and milliseconds since one (StepTimings' fields).
#pragma once
#include <chrono>

namespace ofs {

using Clock = std::chrono::steady_clock;

inline double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace ofs
