#pragma once
// What the chassis, brake and steering domains say (the VehicleMotion
// topic), as the corners and the supervisor both take it. SI units.

#include <cstdint>
#include <limits>

namespace suspension::interfaces {

struct VehicleMotionIn {
  bool valid = false;
  std::int64_t sample_time_ns = 0;
  double speed_mps = std::numeric_limits<double>::quiet_NaN();
  double longitudinal_accel_mps2 = 0;  // forward positive
  double lateral_accel_mps2 = 0;       // to the left positive
  double yaw_rate_radps = 0;
  double steering_angle_rad = 0;  // road-wheel angle, left positive
  double brake_pressure_pa = 0;   // master cylinder
  bool brake_active = false;
};

}  // namespace suspension::interfaces
