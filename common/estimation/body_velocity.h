#pragma once
// Absolute body velocity zB' for skyhook, from the body accelerometer by
// drift-free integration: v' = zB'' - v / T. Below 1/(2 pi T) it is a
// high-pass (offsets and tilt do not accumulate); at the body frequency
// (~1 Hz, T = 1 s) the phase error is about 9 degrees.

#include <cmath>

namespace suspension::estimation {

class BodyVelocityEstimator {
 public:
  BodyVelocityEstimator() = default;
  BodyVelocityEstimator(double time_constant_s, double dt_s)
      : decay_(std::exp(-dt_s / time_constant_s)), gain_(time_constant_s * (1.0 - decay_)) {}

  double update(double body_accel_mps2) {
    velocity_ = decay_ * velocity_ + gain_ * body_accel_mps2;
    return velocity_;
  }
  double velocity_mps() const { return velocity_; }
  void reset() { velocity_ = 0; }

 private:
  double decay_ = 1.0, gain_ = 0.0;
  double velocity_ = 0;
};

}  // namespace suspension::estimation
