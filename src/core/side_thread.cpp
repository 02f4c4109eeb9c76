// SideThread's loop.
#include "src/core/side_thread.h"

namespace ofs {

SideThread::SideThread() : thread_([this] { loop(); }) {}

SideThread::~SideThread() {
  {
    std::lock_guard<std::mutex> lock(m_);
    quit_ = true;
  }
  cv_.notify_one();
  thread_.join();
}

void SideThread::loop() {
  for (;;) {
    std::function<void()> job;
    {
      std::unique_lock<std::mutex> lock(m_);
      cv_.wait(lock, [this] { return quit_ || job_; });
      if (!job_) return;  // quit with nothing left to run
      job = std::move(job_);
      job_ = nullptr;
    }
    job();  // a packaged task: its exception goes to its future
  }
}

}  // namespace ofs
