#include "dynamics/drive_profile.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace suspension::dynamics {
namespace {

// 0 -> 1 -> 0 over [0, duration] with ramps: a trapezoid.
double trapezoid(double tau, double duration, double ramp) {
  if (tau < 0 || tau > duration) return 0;
  if (ramp <= 0) return 1;
  return std::clamp(std::min(tau / ramp, (duration - tau) / ramp), 0.0, 1.0);
}

// One step of a first-order response (exact for an input held over the
// step); an immediate one for a time constant of 0.
double lag(double y, double u, double time_constant_s, double dt_s) {
  if (time_constant_s <= 0.0) return u;
  return y + (1.0 - std::exp(-dt_s / time_constant_s)) * (u - y);
}

}  // namespace

DriveProfile::DriveProfile(double initial_speed_mps, std::vector<SpeedPoint> speed_profile,
                           std::vector<ManoeuvreParams> manoeuvres, double wheelbase_m, DriveResponse response)
    : profile_(std::move(speed_profile)),
      manoeuvres_(std::move(manoeuvres)),
      wheelbase_m_(wheelbase_m),
      response_(response) {
  state_.speed_mps = profile_.empty() ? initial_speed_mps : profile_speed(0.0);
  state_.lateral_accel_mps2 = lateral_accel_at(0.0);
  state_.longitudinal_accel_mps2 = longitudinal_accel_at(0.0);
}

double DriveProfile::profile_speed(double t_s) const {
  if (t_s <= profile_.front().time_s) return profile_.front().speed_mps;
  for (std::size_t i = 1; i < profile_.size(); ++i) {
    if (t_s <= profile_[i].time_s) {
      const auto& a = profile_[i - 1];
      const auto& b = profile_[i];
      return a.speed_mps + (t_s - a.time_s) / (b.time_s - a.time_s) * (b.speed_mps - a.speed_mps);
    }
  }
  return profile_.back().speed_mps;
}

double DriveProfile::lateral_accel_at(double t_s) const {
  double ay = 0;
  for (const auto& m : manoeuvres_) {
    const double tau = t_s - m.start_s;
    if (tau < 0 || tau > m.duration_s) continue;
    if (m.kind == ManoeuvreParams::Kind::kLaneChange) {
      // One full sine: towards the new lane, then straightening out.
      ay += m.peak_accel_mps2 * std::sin(2.0 * std::numbers::pi * tau / m.duration_s);
    } else if (m.kind == ManoeuvreParams::Kind::kSteadyCornering) {
      ay += m.peak_accel_mps2 * trapezoid(tau, m.duration_s, m.ramp_s);
    }
  }
  return ay;
}

double DriveProfile::longitudinal_accel_at(double t_s) const {
  double ax = 0;
  for (const auto& m : manoeuvres_) {
    const double tau = t_s - m.start_s;
    if (m.kind == ManoeuvreParams::Kind::kBraking) {
      ax -= std::abs(m.peak_accel_mps2) * trapezoid(tau, m.duration_s, m.ramp_s);
    } else if (m.kind == ManoeuvreParams::Kind::kAcceleration) {
      ax += std::abs(m.peak_accel_mps2) * trapezoid(tau, m.duration_s, m.ramp_s);
    }
  }
  return ax;
}

void DriveProfile::step(double dt_s) {
  state_.distance_m += state_.speed_mps * dt_s;
  state_.time_s += dt_s;
  const double t = state_.time_s;
  if (!profile_.empty()) {
    const double v = profile_speed(t);
    state_.longitudinal_accel_mps2 = (v - state_.speed_mps) / dt_s;
    state_.speed_mps = v;
    // A speed profile is driven by the brake where it slows down.
    state_.brake_pressure_pa = state_.longitudinal_accel_mps2 < 0.0
                                   ? -state_.longitudinal_accel_mps2 / response_.deceleration_per_brake_pressure_mps2ppa
                                   : 0.0;
  } else {
    double wanted_ax = longitudinal_accel_at(t);
    // A braking car stops; it does not reverse.
    if (state_.speed_mps <= 0.0 && wanted_ax < 0.0) wanted_ax = 0.0;
    state_.brake_pressure_pa = wanted_ax < 0.0 ? -wanted_ax / response_.deceleration_per_brake_pressure_mps2ppa : 0.0;
    const double ax = lag(state_.longitudinal_accel_mps2, wanted_ax, response_.longitudinal_time_constant_s, dt_s);
    state_.longitudinal_accel_mps2 = state_.speed_mps <= 0.0 && ax < 0.0 ? 0.0 : ax;
    state_.speed_mps = std::max(0.0, state_.speed_mps + state_.longitudinal_accel_mps2 * dt_s);
  }
  state_.braking = state_.longitudinal_accel_mps2 < -0.1;
  const double wanted_ay = state_.speed_mps > 0.5 ? lateral_accel_at(t) : 0.0;
  state_.lateral_accel_mps2 = lag(state_.lateral_accel_mps2, wanted_ay, response_.lateral_time_constant_s, dt_s);
  const double v = std::max(state_.speed_mps, 0.5);
  state_.yaw_rate_radps = state_.lateral_accel_mps2 / v;
  state_.steering_angle_rad = wheelbase_m_ * wanted_ay / (v * v);
}

}  // namespace suspension::dynamics
