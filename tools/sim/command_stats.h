#pragma once
// What a corner's commands did over a run, to check them against the
// actuator (issue: "the command never violates its limits; no chattering
// beyond the actuator's bandwidth"): range used, limit violations,
// direction reversals per second, and the share of the command's variance
// above the actuator's bandwidth (a first-order high-pass at 1/(2 pi T)),
// plus the mean power the damper dissipates and the active actuator puts in.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace suspension::sim {

class CommandStats {
 public:
  CommandStats() = default;
  CommandStats(double damping_min_nspm, double damping_max_nspm, double bandwidth_time_constant_s, double dt_s)
      : min_limit_(damping_min_nspm),
        max_limit_(damping_max_nspm),
        high_pass_alpha_(bandwidth_time_constant_s / (bandwidth_time_constant_s + dt_s)),
        dt_s_(dt_s) {}

  void add(double damping_nspm, double active_force_n, double spring_npm, double damper_power_w, double active_power_w,
           double active_limit_n, double spring_min_npm, double spring_max_npm) {
    ++samples_;
    damping_min_ = std::min(damping_min_, damping_nspm);
    damping_max_ = std::max(damping_max_, damping_nspm);
    const double tolerance = 1e-9 * max_limit_;
    if (!std::isfinite(damping_nspm) || damping_nspm < min_limit_ - tolerance ||
        damping_nspm > max_limit_ + tolerance) {
      ++violations_;
    }
    if (std::isfinite(active_force_n)) {
      active_max_abs_ = std::max(active_max_abs_, std::abs(active_force_n));
      if (std::abs(active_force_n) > active_limit_n * (1 + 1e-9)) ++violations_;
      active_power_sum_ += active_power_w;
      active_power_abs_sum_ += std::abs(active_power_w);
    }
    if (std::isfinite(spring_npm)) {
      spring_min_ = std::min(spring_min_, spring_npm);
      spring_max_ = std::max(spring_max_, spring_npm);
      if (spring_npm < spring_min_npm * (1 - 1e-9) || spring_npm > spring_max_npm * (1 + 1e-9)) ++violations_;
    }
    damper_power_sum_ += damper_power_w;
    // Reversals: the command turns by more than 2 % of the range.
    const double step = damping_nspm - previous_;
    const double band = 0.02 * (max_limit_ - min_limit_);
    if (samples_ > 1) {
      swing_ += step;
      if (std::abs(swing_) > band) {
        const int direction = swing_ > 0 ? 1 : -1;
        if (direction_ != 0 && direction != direction_) ++reversals_;
        direction_ = direction;
        swing_ = 0;
      }
      high_pass_ = high_pass_alpha_ * (high_pass_ + step);
      high_sq_ += high_pass_ * high_pass_;
    }
    previous_ = damping_nspm;
    sum_ += damping_nspm;
    sum_sq_ += damping_nspm * damping_nspm;
  }

  std::uint64_t samples() const { return samples_; }
  double damping_min_nspm() const { return damping_min_; }
  double damping_max_nspm() const { return damping_max_; }
  double active_max_abs_n() const { return active_max_abs_; }
  double spring_min_npm() const { return spring_min_; }
  double spring_max_npm() const { return spring_max_; }
  std::uint64_t violations() const { return violations_; }
  double reversal_rate_hz() const { return samples_ > 0 ? static_cast<double>(reversals_) / (samples_ * dt_s_) : 0; }
  double power_above_bandwidth() const {
    if (samples_ < 2) return 0;
    const double n = static_cast<double>(samples_);
    const double variance = sum_sq_ / n - (sum_ / n) * (sum_ / n);
    return variance > 0 ? (high_sq_ / n) / variance : 0;
  }
  double damper_power_mean_w() const { return samples_ > 0 ? damper_power_sum_ / static_cast<double>(samples_) : 0; }
  double active_power_mean_w() const { return samples_ > 0 ? active_power_sum_ / static_cast<double>(samples_) : 0; }
  double active_power_abs_mean_w() const {
    return samples_ > 0 ? active_power_abs_sum_ / static_cast<double>(samples_) : 0;
  }

 private:
  double min_limit_ = 0, max_limit_ = 1;
  double high_pass_alpha_ = 0, dt_s_ = 0.001;
  std::uint64_t samples_ = 0, violations_ = 0, reversals_ = 0;
  double damping_min_ = std::numeric_limits<double>::infinity(),
         damping_max_ = -std::numeric_limits<double>::infinity();
  double active_max_abs_ = 0;
  double spring_min_ = std::numeric_limits<double>::infinity(), spring_max_ = -std::numeric_limits<double>::infinity();
  double damper_power_sum_ = 0, active_power_sum_ = 0, active_power_abs_sum_ = 0;
  double previous_ = 0, swing_ = 0, high_pass_ = 0, high_sq_ = 0, sum_ = 0, sum_sq_ = 0;
  int direction_ = 0;
};

}  // namespace suspension::sim
