#pragma once
// Speed and manoeuvre accelerations of a drive over time: a speed profile
// (piecewise linear) or a constant speed changed by braking and
// acceleration manoeuvres, and lateral acceleration from lane changes and
// steady cornering. Stepped once per sample.

#include <vector>

namespace suspension::dynamics {

struct ManoeuvreParams {
  enum class Kind { kLaneChange, kSteadyCornering, kBraking, kAcceleration };
  Kind kind = Kind::kLaneChange;
  double start_s = 0;
  double duration_s = 1;
  double peak_accel_mps2 = 0;
  double ramp_s = 0.5;
};

struct SpeedPoint {
  double time_s;
  double speed_mps;
};

// How the car answers the driver (config Handling): first-order responses
// of the lateral acceleration to the steering and of the longitudinal
// acceleration to the brake (or drive); 0 s: immediate.
struct DriveResponse {
  double lateral_time_constant_s = 0;
  double longitudinal_time_constant_s = 0;
  double deceleration_per_brake_pressure_mps2ppa = 1e-6;
};

struct DriveState {
  double time_s = 0;
  double distance_m = 0;  // of the centre of gravity
  double speed_mps = 0;
  double longitudinal_accel_mps2 = 0;
  double lateral_accel_mps2 = 0;
  double yaw_rate_radps = 0;  // ay / v (steady state)
  // What the driver asks for, ahead of the car's answer: the road-wheel
  // angle for the lateral acceleration the manoeuvre wants (neutral steer:
  // wheelbase * ay / v^2) and the brake pressure for its deceleration.
  double steering_angle_rad = 0;
  double brake_pressure_pa = 0;
  bool braking = false;
};

class DriveProfile {
 public:
  DriveProfile(double initial_speed_mps, std::vector<SpeedPoint> speed_profile, std::vector<ManoeuvreParams> manoeuvres,
               double wheelbase_m, DriveResponse response = {});

  // Advances by dt; speed and accelerations are held over the step (the
  // plant's integrator sees distance = distance0 + speed * (t - t0)).
  void step(double dt_s);
  const DriveState& state() const { return state_; }
  // Accelerations the manoeuvres ask for at time t (the car answers them
  // through DriveResponse).
  double lateral_accel_at(double t_s) const;
  double longitudinal_accel_at(double t_s) const;

 private:
  double profile_speed(double t_s) const;

  std::vector<SpeedPoint> profile_;
  std::vector<ManoeuvreParams> manoeuvres_;
  double wheelbase_m_;
  DriveResponse response_;
  DriveState state_;
};

}  // namespace suspension::dynamics
