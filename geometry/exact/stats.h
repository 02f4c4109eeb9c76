// Work counters of the exact core, per thread: how many queries and triangle pairs a code
// path costs (profiles, the drag step's breakdown, benchmarks). Counting costs a few increments.
#pragma once
#include <cstdint>

namespace ofs {

struct ExactStats {
  std::uint64_t classify = 0;    // classify evaluations: calls (memo hits excepted) and the
                                 // verifications inside time of impact, pop and back-out
  std::uint64_t toi = 0;         // time_of_impact evaluations (inside pop and back-out too; memo hits excepted)
  std::uint64_t pairs = 0;       // triangle pairs whose boxes met, evaluated by a query
  std::uint64_t slow_pairs = 0;  // of those, decided in intervals or exactly (the filter could not)
  std::uint64_t toi_memo = 0;    // time_of_impact calls answered by its memo
  std::uint64_t nodes = 0;       // BVH node pairs the traversals visited (the work pairs do not count:
                                 // the boxes and certificates of the pairs skipped)
  // The exact work in one number (the drag step's budget, DragOptions::step_work_budget): pairs
  // and node pairs cost about the same, ~0.1 us each on the 2-core CI machine.
  std::uint64_t work() const { return pairs + nodes; }
  ExactStats& operator+=(const ExactStats& o) {
    classify += o.classify, toi += o.toi, pairs += o.pairs, slow_pairs += o.slow_pairs, toi_memo += o.toi_memo;
    nodes += o.nodes;
    return *this;
  }
  ExactStats operator-(const ExactStats& o) const {
    return {classify - o.classify,     toi - o.toi,           pairs - o.pairs,
            slow_pairs - o.slow_pairs, toi_memo - o.toi_memo, nodes - o.nodes};
  }
};

// This thread's counters since it started (never reset: take differences).
ExactStats& exact_stats();

}  // namespace ofs
