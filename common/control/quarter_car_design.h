#pragma once
// The linearised quarter car (5.1)/(5.2) as design model, and the LQ /
// minimum-variance state feedback on it (docs/equations.md section 5).
//
//   mB zB'' = cB D + dB Ddot + dFu          (FB, the manoeuvre load, is the
//   mW zW'' = cW (r - zW) - cB D - dB Ddot - dFu    supervisor's business)
//
// States x = [zB - zW, zB', zW - r, zW'], input dFu (extra force on the
// body, up positive), disturbance r'. The criterion weighs the outputs
// body acceleration zB'', dynamic tyre load Fz_dyn = cW (r - zW) and
// deflection D, and the force:
//   J = integral( q_a zB''^2 + q_t Fz_dyn^2 + q_d D^2 + r_u dFu^2 ) dt
// zB'' depends on dFu directly, which gives the criterion a cross term.

#include <Eigen/Core>

namespace suspension::control {

struct QuarterCarDesignParams {
  double body_mass_kg = 350;
  double wheel_mass_kg = 40;
  double spring_npm = 22000;   // cB
  double tyre_npm = 200000;    // cW
  double damping_nspm = 1500;  // dB of the linearised damper (the base setting)
};

struct LqWeights {
  double body_accel = 1;    // per (m/s^2)^2
  double tyre_load = 1e-6;  // per N^2
  double deflection = 10;   // per m^2
  double force = 1e-8;      // per N^2
};

using DesignState = Eigen::Matrix<double, 4, 1>;
using DesignMatrix = Eigen::Matrix<double, 4, 4>;
using DesignInput = Eigen::Matrix<double, 4, 1>;

struct QuarterCarModel {
  DesignMatrix a;
  DesignInput b;  // dFu
  DesignInput g;  // r'
  // outputs y = c x + d dFu: rows zB'', Fz_dyn, D
  Eigen::Matrix<double, 3, 4> c;
  Eigen::Matrix<double, 3, 1> d;
};

QuarterCarModel quarter_car_model(const QuarterCarDesignParams& params);

struct LqDesign {
  Eigen::Matrix<double, 1, 4> gain = Eigen::Matrix<double, 1, 4>::Zero();  // dFu = -gain x
  bool ok = false;                                                         // converged and the closed loop is stable
  int iterations = 0;
  double residual = 0;
  double closed_loop_spectral_radius = 0;  // of the sampled loop
};

// Discrete LQ for the sampled loop (zero-order hold), the criterion
// sampled at dt_s.
LqDesign design_lq(const QuarterCarDesignParams& params, const LqWeights& weights, double dt_s);

}  // namespace suspension::control
