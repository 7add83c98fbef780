#pragma once
// A fixed delay line: the last `delay + 1` values pushed, addressed by age
// (0 = the newest). Allocated once at construction; push and read do not
// allocate, for the per-sample path. (dynamics/lag.h's DeadTime is the
// scalar, fixed-capacity one the plant uses.)

#include <cstddef>
#include <vector>

namespace suspension::estimation {

template <typename T>
class DelayLine {
 public:
  DelayLine() : DelayLine(0) {}
  explicit DelayLine(std::size_t delay, const T& initial = T{}) : buffer_(delay + 1, initial) {}

  void push(const T& value) {
    newest_ = newest_ + 1 == buffer_.size() ? 0 : newest_ + 1;
    buffer_[newest_] = value;
    if (pushed_ < buffer_.size()) ++pushed_;
  }
  // age <= delay().
  const T& at_age(std::size_t age) const {
    return buffer_[newest_ >= age ? newest_ - age : newest_ + buffer_.size() - age];
  }
  // The value pushed delay() pushes ago (the newest when the delay is 0).
  const T& oldest() const { return at_age(delay()); }
  std::size_t delay() const { return buffer_.size() - 1; }
  // Every slot holds a pushed value, not the initial one.
  bool full() const { return pushed_ == buffer_.size(); }

 private:
  std::vector<T> buffer_;
  std::size_t newest_ = 0, pushed_ = 0;
};

}  // namespace suspension::estimation
