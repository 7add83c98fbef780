#pragma once
// Ride metrics (1.1): comfort = RMS(zB''/g), safety = RMS(Fz_dyn/Fz_stat),
// plus travel, lift-off, body attitude and actuator energy. Accumulated
// every sample after the warm-up; no allocation per sample.

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace suspension::dynamics {

class Rms {
 public:
  void add(double value) {
    sum_sq_ += value * value;
    max_abs_ = std::max(max_abs_, std::abs(value));
    ++count_;
  }
  double rms() const { return count_ == 0 ? 0.0 : std::sqrt(sum_sq_ / static_cast<double>(count_)); }
  double max_abs() const { return max_abs_; }
  double sum_sq() const { return sum_sq_; }
  std::uint64_t count() const { return count_; }

 private:
  double sum_sq_ = 0, max_abs_ = 0;
  std::uint64_t count_ = 0;
};

struct CornerMetrics {
  Rms comfort;  // zB''/g
  Rms safety;   // Fz_dyn/Fz_stat
  Rms travel;   // D
  double lift_off_s = 0;
  std::uint32_t lift_off_events = 0;
  bool lifted = false;

  void add(double body_accel_mps2, double tyre_dynamic_n, double static_load_n, double deflection_m, bool is_lifted,
           double dt_s, double gravity_mps2 = 9.81) {
    comfort.add(body_accel_mps2 / gravity_mps2);
    safety.add(tyre_dynamic_n / static_load_n);
    travel.add(deflection_m);
    if (is_lifted) {
      lift_off_s += dt_s;
      if (!lifted) ++lift_off_events;
    }
    lifted = is_lifted;
  }
};

struct VehicleMetrics {
  Rms roll, pitch, heave_accel;
  double actuator_energy_j = 0;  // energy the active actuators put in
  double actuator_peak_power_w = 0;

  void add(double roll_rad, double pitch_rad, double heave_accel_mps2, double actuator_power_w, double dt_s) {
    roll.add(roll_rad);
    pitch.add(pitch_rad);
    heave_accel.add(heave_accel_mps2);
    actuator_energy_j += std::max(0.0, actuator_power_w) * dt_s;
    actuator_peak_power_w = std::max(actuator_peak_power_w, actuator_power_w);
  }
};

}  // namespace suspension::dynamics
