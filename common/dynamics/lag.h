#pragma once
// Discrete first-order lag and dead time, the actuator dynamics of the
// paper's "sum time constant" (docs/equations.md section 2). Fixed storage: no
// allocation per step.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

namespace suspension::dynamics {

// y' = (u - y) / T, discretised exactly for a step held constant over dt.
class FirstOrderLag {
 public:
  FirstOrderLag() = default;
  FirstOrderLag(double time_constant_s, double dt_s, double initial) : y_(initial) { set(time_constant_s, dt_s); }

  void set(double time_constant_s, double dt_s) {
    alpha_ = time_constant_s <= 0.0 ? 1.0 : 1.0 - std::exp(-dt_s / time_constant_s);
  }
  double step(double u) {
    y_ += alpha_ * (u - y_);
    return y_;
  }
  double value() const { return y_; }
  void reset(double value) { y_ = value; }

 private:
  double alpha_ = 1.0;
  double y_ = 0.0;
};

// Delays a signal by a whole number of steps (at most kMaxSteps).
class DeadTime {
 public:
  static constexpr std::size_t kMaxSteps = 512;

  DeadTime() = default;
  DeadTime(double dead_time_s, double dt_s, double initial) {
    const double steps = std::round(dead_time_s / dt_s);
    steps_ = static_cast<std::size_t>(std::clamp(steps, 0.0, static_cast<double>(kMaxSteps - 1)));
    buffer_.fill(initial);
  }

  // Pushes u, returns the value from `steps` steps ago.
  double step(double u) {
    if (steps_ == 0) return u;
    buffer_[head_] = u;
    head_ = (head_ + 1) % (steps_ + 1);
    return buffer_[head_];
  }
  std::size_t steps() const { return steps_; }

 private:
  std::array<double, kMaxSteps> buffer_{};
  std::size_t steps_ = 0;
  std::size_t head_ = 0;
};

}  // namespace suspension::dynamics
