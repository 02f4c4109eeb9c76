// SideThread: one long-lived worker thread that runs one job at a time, handed to it without
// creating a thread (a thread's start costs ~50-70 us here, as much as a small drag step's
// part of a pop). The drag session runs its pop ahead on it (src/core/drag_pop.cpp).
#pragma once
#include <condition_variable>
#include <functional>
#include <future>
#include <mutex>
#include <thread>

namespace ofs {

class SideThread {
 public:
  SideThread();
  ~SideThread();  // waits for the running job, if any
  SideThread(const SideThread&) = delete;
  SideThread& operator=(const SideThread&) = delete;
  // Runs `job` on the thread; its result (or exception) through the future. One job at a time:
  // the previous job's future must have been waited for. Thread-safe.
  template <class F>
  auto run(F job) -> std::future<decltype(job())> {
    auto task = std::make_shared<std::packaged_task<decltype(job())()>>(std::move(job));
    auto result = task->get_future();
    {
      std::lock_guard<std::mutex> lock(m_);
      job_ = [task] { (*task)(); };
    }
    cv_.notify_one();
    return result;
  }

 private:
  void loop();
  std::mutex m_;
  std::condition_variable cv_;
  std::function<void()> job_;
  bool quit_ = false;
  std::thread thread_;  // last: started once the rest exists
};

}  // namespace ofs
