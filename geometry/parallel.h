// parallel_for: a loop over [0, n) cut into contiguous chunks, one per core (at most 8), run on
// threads that live for the one call; for the O(F) passes of building the exact structures at a
// drag start. Each chunk's result must not depend on the others: the outcome is the same for
// any number of chunks.
#pragma once
#include <algorithm>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace ofs {

// The most chunks a loop is cut into: the machine's cores (at most 8). Settable (tests compare
// a one-thread build with a parallel one; 0 means 1).
inline std::size_t& parallel_cores() {
  static std::size_t cores = std::clamp<std::size_t>(std::thread::hardware_concurrency(), 1, 8);
  return cores;
}

// The number of chunks parallel_for uses for n items of at least min_chunk each (>= 1).
inline std::size_t parallel_chunks(std::size_t n, std::size_t min_chunk) {
  return std::max<std::size_t>(1, std::min(parallel_cores(), n / std::max<std::size_t>(min_chunk, 1)));
}

// Calls fn(chunk, begin, end) for parallel_chunks(n, min_chunk) contiguous ranges that cover
// [0, n) in order (chunk 0 first), the last on the calling thread. Rethrows the first chunk's
// exception after every chunk has finished.
template <class F>
void parallel_for(std::size_t n, std::size_t min_chunk, F&& fn) {
  const std::size_t chunks = parallel_chunks(n, min_chunk);
  if (chunks == 1) {
    fn(std::size_t(0), std::size_t(0), n);
    return;
  }
  std::vector<std::exception_ptr> error(chunks);
  auto run = [&](std::size_t c) {
    try {
      fn(c, n * c / chunks, n * (c + 1) / chunks);
    } catch (...) {
      error[c] = std::current_exception();
    }
  };
  std::vector<std::thread> threads;
  threads.reserve(chunks - 1);
  for (std::size_t c = 0; c + 1 < chunks; ++c) threads.emplace_back(run, c);
  run(chunks - 1);
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : error)
    if (e) std::rethrow_exception(e);
}

// Runs a() on a second thread and b() on this one, then rethrows a's or b's exception.
template <class A, class B>
void parallel_pair(A&& a, B&& b) {
  if (parallel_cores() <= 1) {
    a();
    b();
    return;
  }
  std::exception_ptr ea, eb;
  std::thread t([&] {
    try {
      a();
    } catch (...) {
      ea = std::current_exception();
    }
  });
  try {
    b();
  } catch (...) {
    eb = std::current_exception();
  }
  t.join();
  if (ea) std::rethrow_exception(ea);
  if (eb) std::rethrow_exception(eb);
}

}  // namespace ofs
