#pragma once
// The controller's states from the corner's sensors: a steady-state Kalman
// filter on the quarter car (5.1)/(5.2) with states
//   z = [zB - zW, zB', zW - r, zW', F]
// where F is every force between body and wheel except the spring's cB D:
// damper (whatever its setting, wear or friction), active force, and what
// the rest of the body passes to this corner. F is an unknown input with
// random-walk dynamics, measured through the body accelerometer
// (mB zB'' = cB D + F), so the observer needs no damper model and stays
// right while a semi-active valve moves or a damper fades. The road
// velocity r' is the process noise: ISO 8608 roads with waviness 2 have a
// white height-velocity spectrum, intensity 2 pi^2 Gd(n0) n0^2 v.
// Measurements: deflection D and body acceleration zB''. The gain comes
// from the dual Riccati equation (riccati.h); fixed size, no allocation.

#include <Eigen/Core>

namespace suspension::control {

struct ObserverParams {
  double body_mass_kg = 350;
  double wheel_mass_kg = 40;
  double spring_npm = 22000;
  double tyre_npm = 200000;
  double dt_s = 0.001;
  // Road: ISO 8608 class C (Gd(n0) = 256e-6 m^3) at 20 m/s.
  double road_velocity_intensity_m2ps = 2 * 9.8696 * 256e-6 * 0.01 * 20;
  // Random-walk intensity of F (N^2/s): how fast the observer lets the
  // suspension force move; large, since a damper force follows Ddot.
  double force_intensity_n2ps = 4e8;
  double deflection_noise_m = 2e-4;
  double body_accel_noise_mps2 = 0.02;
};

struct ObservedStates {
  double deflection_m = 0;             // D = zW - zB
  double deflection_velocity_mps = 0;  // Ddot = zW' - zB'
  double body_velocity_mps = 0;        // zB'
  double wheel_velocity_mps = 0;       // zW'
  double tyre_deflection_m = 0;        // zW - r (Fz_dyn = -cW (zW - r))
  double suspension_force_n = 0;       // F
};

// The quarter car of the observer one step h_s ahead (semi-implicit Euler),
// with the force between body and wheel rest_force_n + damping_nspm Ddot
// and the road velocity taken as zero: the prediction of the states over
// the actuator's lag.
ObservedStates advance(const ObserverParams& params, const ObservedStates& states, double rest_force_n,
                       double damping_nspm, double h_s);

class SuspensionObserver {
 public:
  using State = Eigen::Matrix<double, 5, 1>;

  SuspensionObserver() = default;
  explicit SuspensionObserver(const ObserverParams& params);

  // Redesigns for new parameters, keeping the state (bumpless).
  bool redesign(const ObserverParams& params);
  bool ok() const { return ok_; }

  void step(double deflection_m, double body_accel_mps2);
  ObservedStates states() const;
  // The states `horizon_s` ahead: what the actuator will meet when the
  // command has passed its lag and dead time (Fig. 11a: the sum time
  // constant is what costs comfort). The quarter car is integrated forward
  // in sample steps with the damper at `damping_nspm` (what the valve
  // realises meanwhile) on top of the rest of the observed force; the road
  // velocity ahead is unknown and taken as zero. No allocation.
  ObservedStates predicted_states(double horizon_s, double damping_nspm) const;
  const ObserverParams& params() const { return params_; }
  const State& state() const { return z_; }
  // The LQ design state [zB - zW, zB', zW - r, zW'].
  Eigen::Matrix<double, 4, 1> design_state() const { return z_.head<4>(); }
  void reset() { z_.setZero(); }

 private:
  ObserverParams params_;
  Eigen::Matrix<double, 5, 5> a_ = Eigen::Matrix<double, 5, 5>::Identity();
  Eigen::Matrix<double, 2, 5> c_ = Eigen::Matrix<double, 2, 5>::Zero();
  Eigen::Matrix<double, 5, 2> gain_ = Eigen::Matrix<double, 5, 2>::Zero();
  State z_ = State::Zero();
  bool ok_ = false;
};

}  // namespace suspension::control
