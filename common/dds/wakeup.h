#pragma once
// Wakes a node's own thread when any of its readers has data (their
// on_available events), so that samples are taken and processed on one
// thread, in order, never inside a Fast DDS listener.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>

namespace suspension::dds {

class Wakeup {
 public:
  void notify() {
    {
      std::lock_guard lock(mutex_);
      ++generation_;
    }
    cv_.notify_one();
  }
  // Returns at a notification since the last wait, or at the deadline.
  template <typename Clock, typename Duration>
  void wait_until(const std::chrono::time_point<Clock, Duration>& deadline) {
    std::unique_lock lock(mutex_);
    cv_.wait_until(lock, deadline, [&] { return generation_ != seen_; });
    seen_ = generation_;
  }
  template <typename Rep, typename Period>
  void wait_for(const std::chrono::duration<Rep, Period>& timeout) {
    wait_until(std::chrono::steady_clock::now() + timeout);
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::uint64_t generation_ = 0, seen_ = 0;
};

}  // namespace suspension::dds
