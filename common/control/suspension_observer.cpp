#include "control/suspension_observer.h"

#include "control/matrix_exponential.h"
#include "control/riccati.h"

#include <algorithm>
#include <cmath>

namespace suspension::control {

SuspensionObserver::SuspensionObserver(const ObserverParams& params) {
  redesign(params);
}

bool SuspensionObserver::redesign(const ObserverParams& p) {
  const double mb = p.body_mass_kg, mw = p.wheel_mass_kg, cb = p.spring_npm, cw = p.tyre_npm;
  Eigen::Matrix<double, 5, 5> a;
  a << 0, 1, 0, -1, 0,                   //
      -cb / mb, 0, 0, 0, 1 / mb,         // (5.1), F in place of dB Ddot + dFu
      0, 0, 0, 1, 0,                     //
      cb / mw, 0, -cw / mw, 0, -1 / mw,  // (5.2)
      0, 0, 0, 0, 0;
  Eigen::Matrix<double, 5, 2> g = Eigen::Matrix<double, 5, 2>::Zero();
  g(2, 0) = -1;  // r'
  g(4, 1) = 1;   // F'
  const auto sampled = discretize_zoh<5, 2>(a, g, p.dt_s);
  Eigen::Matrix<double, 2, 5> c;
  c << -1, 0, 0, 0, 0,  //
      a.row(1);
  // Process noise of the sampled system: G Qc G' dt (first order in dt).
  const Eigen::Vector2d intensity(p.road_velocity_intensity_m2ps, p.force_intensity_n2ps);
  const Eigen::Matrix<double, 5, 5> qd = g * intensity.asDiagonal() * g.transpose() * p.dt_s;
  Eigen::Matrix2d r = Eigen::Matrix2d::Zero();
  r(0, 0) = p.deflection_noise_m * p.deflection_noise_m;
  r(1, 1) = p.body_accel_noise_mps2 * p.body_accel_noise_mps2;
  // Dual problem: the a priori covariance solves the DARE of (A', C').
  const auto solution = solve_dare<5, 2>(sampled.a.transpose(), c.transpose(), qd, r);
  if (!solution.converged) {
    ok_ = false;
    return false;
  }
  const Eigen::Matrix<double, 5, 5>& prior = solution.p;
  const Eigen::Matrix2d innovation = c * prior * c.transpose() + r;
  params_ = p;
  a_ = sampled.a;
  c_ = c;
  gain_ = prior * c.transpose() * innovation.inverse();
  ok_ = gain_.allFinite();
  return ok_;
}

void SuspensionObserver::step(double deflection_m, double body_accel_mps2) {
  const State predicted = a_ * z_;
  const Eigen::Vector2d y(deflection_m, body_accel_mps2);
  z_ = predicted + gain_ * (y - c_ * predicted);
}

ObservedStates SuspensionObserver::states() const {
  ObservedStates s;
  s.deflection_m = -z_[0];
  s.body_velocity_mps = z_[1];
  s.tyre_deflection_m = z_[2];
  s.wheel_velocity_mps = z_[3];
  s.deflection_velocity_mps = z_[3] - z_[1];
  s.suspension_force_n = z_[4];
  return s;
}

}  // namespace suspension::control

namespace suspension::control {

ObservedStates advance(const ObserverParams& p, const ObservedStates& s, double rest_force_n, double damping_nspm,
                       double h_s) {
  ObservedStates next = s;
  const double force = rest_force_n + damping_nspm * s.deflection_velocity_mps;
  const double ab = (p.spring_npm * s.deflection_m + force) / p.body_mass_kg;
  const double aw = (-p.tyre_npm * s.tyre_deflection_m - p.spring_npm * s.deflection_m - force) / p.wheel_mass_kg;
  next.body_velocity_mps += h_s * ab;  // semi-implicit Euler: velocities first
  next.wheel_velocity_mps += h_s * aw;
  next.deflection_velocity_mps = next.wheel_velocity_mps - next.body_velocity_mps;
  next.deflection_m += h_s * next.deflection_velocity_mps;
  next.tyre_deflection_m += h_s * next.wheel_velocity_mps;
  next.suspension_force_n = rest_force_n + damping_nspm * next.deflection_velocity_mps;
  return next;
}

ObservedStates SuspensionObserver::predicted_states(double horizon_s, double damping_nspm) const {
  ObservedStates s = states();
  if (horizon_s <= 0) return s;
  const int steps = std::max(1, static_cast<int>(std::lround(horizon_s / params_.dt_s)));
  const double h = horizon_s / steps;
  // The part of F that is not this damper's viscous force (friction, the
  // rest of the body, an active force) is held.
  const double rest_n = s.suspension_force_n - damping_nspm * s.deflection_velocity_mps;
  for (int k = 0; k < steps; ++k) s = advance(params_, s, rest_n, damping_nspm, h);
  return s;
}

}  // namespace suspension::control
