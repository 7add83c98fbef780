#pragma once
// The variance of a sensor's white noise, from its own samples, for the
// errors-in-variables compensation (regressor_noise.h). The third
// difference x(k) - 3x(k-1) + 3x(k-2) - x(k-3) has variance 20 sigma^2 from
// the noise and only about dt^3 x''' from a signal sampled this fast (at
// 1 kHz, 0.2 mm of deflection noise gives 0.9 mm; a wheel meeting a 2 cm
// board at 30 km/h about 0.1 mm). Its mean absolute value (sigma sqrt(2/pi)
// for Gaussian noise) is averaged over time_constant_s, with 1/k weights
// until then so that it is right from the first second, and each sample is
// clipped at five times the current scale so that a step in the signal (a
// wheel accelerometer at a board's edge) does not count as noise. Being
// measured, it follows a sensor whose noise grows.

#include <algorithm>
#include <cmath>
#include <numbers>

namespace suspension::estimation {

class WhiteNoiseVariance {
 public:
  WhiteNoiseVariance() = default;
  WhiteNoiseVariance(double time_constant_s, double dt_s) : samples_for_average_(time_constant_s / dt_s) {}

  void update(double x) {
    if (!std::isfinite(x)) return;
    x3_ = x2_;
    x2_ = x1_;
    x1_ = x0_;
    x0_ = x;
    if (++seen_ < 4) return;
    double magnitude = std::abs(x0_ - 3.0 * x1_ + 3.0 * x2_ - x3_);
    ++count_;
    if (count_ > 100) magnitude = std::min(magnitude, 5.0 * mean_abs_);
    const double weight = 1.0 / std::min(static_cast<double>(count_), samples_for_average_);
    mean_abs_ += weight * (magnitude - mean_abs_);
  }

  // Variance of the noise (0 until four samples were seen).
  double variance() const {
    // E|d| = sqrt(2/pi) sqrt(20) sigma for d ~ N(0, 20 sigma^2).
    const double sigma = mean_abs_ * std::sqrt(std::numbers::pi / 2.0) / std::sqrt(20.0);
    return sigma * sigma;
  }

 private:
  double samples_for_average_ = 1;
  double x0_ = 0, x1_ = 0, x2_ = 0, x3_ = 0;
  long seen_ = 0, count_ = 0;
  double mean_abs_ = 0;
};

}  // namespace suspension::estimation
