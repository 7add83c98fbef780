#pragma once
// The manoeuvre accelerations a short preview ahead, from what the driver
// asks for (VehicleMotion's steering and brake pressure) and how the car
// answers it (config Handling: first-order responses). The feed-forward of
// the manoeuvre moments m h ay and m h ax reaches the body only after the
// chain's delay (VehicleMotion's period, the supervisor's tick, the
// actuator's lag and dead time); asking for the acceleration that will be
// there by then takes that delay out.
//
// With a first-order response a' = (a_target - a) / tau, the acceleration
// T ahead is, to first order in T,
//   a(t + T) = a + (T / tau) (a_target - a),      T / tau at most 1,
// a_target the steady state the driver's input leads to: v^2 delta / l for
// the steering (neutral steer, l the wheelbase) and -k p for the brake
// pressure p. In steady state a_target = a and the measured acceleration
// stands, so a wrong wheelbase or brake gain only shapes the transient.

#include "interfaces/supervisor_io.h"

namespace suspension::supervisor {

struct ManoeuvrePreviewParams {
  double preview_s = 0;  // 0: the measured accelerations as they are
  double wheelbase_m = 2.7;
  double lateral_time_constant_s = 0;       // 0: no response lag to lead
  double longitudinal_time_constant_s = 0;  // 0: no response lag to lead
  double deceleration_per_brake_pressure_mps2ppa = 1e-6;
};

struct ManoeuvreAccels {
  double longitudinal_mps2 = 0;
  double lateral_mps2 = 0;
};

// From the latest valid VehicleMotion; a missing (NaN) steering angle,
// brake pressure or speed leaves that axis at its measured value.
ManoeuvreAccels preview_manoeuvre(const ManoeuvrePreviewParams& params, const VehicleMotionIn& motion);

}  // namespace suspension::supervisor
