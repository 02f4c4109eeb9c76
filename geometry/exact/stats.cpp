// The exact core's per-thread state: its work counters, and the side-query scope
// (ExactSideQueries, geometry/exact/exact.h) with what it switches: the memos, the abandon flag
// that pair_checkpoint reads (geometry/exact/internal/kernel.h).
#include "geometry/exact/stats.h"

#include <atomic>

#include "geometry/exact/exact.h"

namespace ofs {

ExactStats& exact_stats() {
  thread_local ExactStats stats;
  return stats;
}

namespace exact {

namespace {
thread_local int side_depth = 0;  // ExactSideQueries scopes alive on this thread
}  // namespace

thread_local const std::atomic<bool>* side_abandon = nullptr;
thread_local unsigned side_tick = 0;

bool memo_on() { return side_depth == 0; }

}  // namespace exact

ExactSideQueries::ExactSideQueries(const std::atomic<bool>* abandon) : outer_(exact::side_abandon) {
  ++exact::side_depth;
  if (abandon) exact::side_abandon = abandon;
}
ExactSideQueries::~ExactSideQueries() {
  --exact::side_depth;
  exact::side_abandon = outer_;
}

}  // namespace ofs
