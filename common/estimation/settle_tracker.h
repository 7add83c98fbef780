#pragma once
// Whether an estimate has settled: it counts as settled once it stayed
// within +-band (relative) of a reference for the settling time; leaving
// the band restarts the clock. `settled_at_s` is when the current stay
// began, the figure the paper reads off Figs. 14/15.

#include <cmath>

namespace suspension::estimation {

class SettleTracker {
 public:
  SettleTracker() = default;
  SettleTracker(double band, double settle_time_s) : band_(band), settle_time_s_(settle_time_s) {}

  void update(double value, double t_s) {
    if (!std::isfinite(value)) return;
    if (!started_ || std::abs(value - reference_) > band_ * std::abs(reference_)) {
      reference_ = value;
      since_s_ = t_s;
      started_ = true;
    }
    now_s_ = t_s;
  }
  bool settled() const { return started_ && now_s_ - since_s_ >= settle_time_s_; }
  double settled_at_s() const { return since_s_; }

 private:
  double band_ = 0.02, settle_time_s_ = 0.5;
  double reference_ = 0, since_s_ = 0, now_s_ = 0;
  bool started_ = false;
};

}  // namespace suspension::estimation
