// The exact core's per-thread work counters.
#include "geometry/exact_stats.h"

namespace ofs {

ExactStats& exact_stats() {
  thread_local ExactStats stats;
  return stats;
}

}  // namespace ofs
