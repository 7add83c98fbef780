#pragma once
// Quarter car (3.1)/(3.2), displacements from static equilibrium:
//   mB zB'' =  cB D + FD - FB + dFu
//   mW zW'' =  cW (r - zW) - cB D - FD - dFu,   D = zW - zB
// with the semi-active damper (or fixed characteristic), an optional active
// actuator and a tyre that cannot pull. Used for the transfer-function
// checks and the paper's estimation experiment (Fig. 7).

#include "dynamics/actuators.h"
#include "dynamics/rk4.h"
#include "dynamics/road_input.h"
#include "dynamics/tyre.h"

#include <Eigen/Core>

namespace suspension::dynamics {

struct QuarterCarParams {
  double body_mass_kg = 350;
  double wheel_mass_kg = 40;
  double spring_stiffness_npm = 20000;
  Tyre tyre;
  SemiActiveDamperParams damper;
  double gravity_mps2 = 9.81;
};

struct QuarterCarState {
  double body_m = 0, body_velocity_mps = 0, body_accel_mps2 = 0;
  double wheel_m = 0, wheel_velocity_mps = 0, wheel_accel_mps2 = 0;
  double deflection_m = 0, deflection_velocity_mps = 0;
  double tyre_dynamic_n = 0;
  double damper_force_n = 0;
  bool lifted = false;
};

class QuarterCar {
 public:
  QuarterCar(const QuarterCarParams& params, double dt_s, int substeps = 1);

  SemiActiveDamper& damper() { return damper_; }
  // One sample: the damper valve steps once, then body and wheel are
  // integrated over the sample with road(t) -> RoadInput evaluated at every
  // integrator stage, and the load FB and active force held.
  template <typename Road>
  void step(Road&& road, double load_n = 0.0, double active_force_n = 0.0) {
    damper_.step();
    load_n_ = load_n;
    active_n_ = active_force_n;
    const double h = dt_s_ / substeps_;
    for (int s = 0; s < substeps_; ++s) {
      rk4_.step(t_ + s * h, h, x_, [&](double t, const Eigen::VectorXd& x, Eigen::VectorXd& dx) {
        derivative(x, road(t), (t - t_) / dt_s_, dx);
      });
    }
    t_ += dt_s_;
    update_outputs(road(t_));
  }

  const QuarterCarState& state() const { return state_; }
  double static_tyre_load_n() const { return static_load_n_; }
  double time_s() const { return t_; }

 private:
  // within_step: the stage's fraction of the sample, for the valve.
  void derivative(const Eigen::VectorXd& x, const RoadInput& road, double within_step, Eigen::VectorXd& dx);
  void update_outputs(const RoadInput& road);

  QuarterCarParams params_;
  double dt_s_;
  int substeps_;
  SemiActiveDamper damper_;
  Rk4 rk4_;
  Eigen::VectorXd x_;   // zB, zB', zW, zW'
  Eigen::VectorXd dx_;  // its derivative at the end of the last step
  double load_n_ = 0, active_n_ = 0;
  double static_load_n_;
  double t_ = 0;
  QuarterCarState state_;
};

}  // namespace suspension::dynamics
