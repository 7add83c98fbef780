#pragma once
// Discrete first-order lag and dead time, the actuator dynamics of the
// paper's "sum time constant" (docs/equations.md section 2), and a stepped
// value as the integrator sees it through the step. Fixed storage: no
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

// A value stepped once per sample (an actuator's output, the manoeuvre's
// accelerations) as the plant's integrator sees it: moving through the step from its value at the step's start to
// its value at the step's end (`within_step`, the integrator stage's
// fraction of the step, 0..1; 1, the end, is what outputs use and what the
// next step starts from). A real valve moves continuously; held as a
// staircase that jumps at the sample instants, the body acceleration
// sampled at an instant was the one before the jump while the step
// integrated the one after. A controller that moves the valve with the
// deflection velocity then made the sampled accelerations disagree with
// the integrated velocities: 0.019 m/s^2 between FL and FR through a steady
// corner, sedan ADAPTIVE_LQ, which the supervisor's body angle integrated
// (docs/diagnosis.md, steady cornering). Linear: the lags are 8 ms and
// more against a 1 ms step.
class ThroughStep {
 public:
  explicit ThroughStep(double value = 0.0) : start_(value), end_(value) {}
  void step_to(double value) {
    start_ = end_;
    end_ = value;
  }
  void hold() { start_ = end_; }
  double at(double within_step) const { return start_ + within_step * (end_ - start_); }
  double end() const { return end_; }

 private:
  double start_, end_;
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
