#include "dynamics/sensor.h"

#include <algorithm>
#include <numbers>

namespace suspension::dynamics {

std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

Sensor::Sensor(const SensorParams& params, double dt_s, std::uint64_t seed)
    : params_(params), filter_(1.0 / (2.0 * std::numbers::pi * params.bandwidth_hz), dt_s, 0.0), rng_(seed) {}

double Sensor::sample(double truth) {
  // The noise stream advances every sample, faulty or not, so that a run
  // with a fault sees the same noise as the run without it.
  const double n = noise_(rng_);
  const double filtered = filter_.step(truth);
  if (!params_.fitted || dropout_) return std::numeric_limits<double>::quiet_NaN();
  if (stuck_) return last_;
  double y = gain_ * filtered + offset_ + params_.noise_std * noise_factor_ * n;
  if (params_.resolution > 0) y = std::round(y / params_.resolution) * params_.resolution;
  y = std::clamp(y, -params_.full_scale, params_.full_scale);
  last_ = y;
  return y;
}

}  // namespace suspension::dynamics
