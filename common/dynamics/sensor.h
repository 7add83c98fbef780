#pragma once
// One sensor channel as the corner service sees it: the true signal
// through the sensor's first-order bandwidth, then gain and offset, white
// noise, quantisation and the range limit; sampled at the sample rate.
// Injected sensor faults (offset, gain, stuck, noise, dropout) act here.

#include "dynamics/lag.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace suspension::dynamics {

struct SensorParams {
  bool fitted = true;
  double full_scale = 1;  // symmetric range
  double noise_std = 0;
  double resolution = 0;  // quantisation step; 0: none
  double bandwidth_hz = 250;
};

class Sensor {
 public:
  Sensor() = default;
  Sensor(const SensorParams& params, double dt_s, std::uint64_t seed);

  // Samples the true signal; NaN when not fitted or dropped out.
  double sample(double truth);

  // Faults (persist until cleared).
  void set_offset(double offset) { offset_ = offset; }
  void set_gain(double gain) { gain_ = gain; }
  void set_stuck(bool stuck) { stuck_ = stuck; }
  void set_noise_factor(double factor) { noise_factor_ = factor; }
  void set_dropout(bool dropout) { dropout_ = dropout; }
  bool fitted() const { return params_.fitted; }
  const SensorParams& params() const { return params_; }

 private:
  SensorParams params_;
  FirstOrderLag filter_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
  double offset_ = 0, gain_ = 1, noise_factor_ = 1;
  bool stuck_ = false, dropout_ = false;
  double last_ = 0;
};

// Seeds of independent streams from one scenario seed (splitmix64).
std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t stream);

}  // namespace suspension::dynamics
