#pragma once
// Full car: a rigid body with heave zc, pitch theta (nose down positive) and
// roll phi (left side up positive) on N corners at (x_i, y_i) from the
// centre of gravity (docs/equations.md section 1), each with an unsprung mass,
// spring, damper (semi-active or fixed), optional active actuator and
// variable spring, and a tyre that cannot pull; optional anti-roll bars.
// Displacements are from static equilibrium. Per corner, with
// zB_i = zc - x_i*theta + y_i*phi and D_i = zW_i - zB_i:
//   F_i      = c_i D_i + FD_i(Ddot_i) + dFu_i + F_bar_i      (on the body, up)
//   M zc''   = sum F_i + F_load
//   Iyy th'' = sum -x_i F_i + M h (-ax + g theta)            (manoeuvre pitch)
//   Ixx ph'' = sum  y_i F_i + M h ( ay + g phi)              (manoeuvre roll)
//   mW_i zW_i'' = Fz_dyn_i - F_i                              (3.2)
// Manoeuvre loads act through the centre-of-gravity height h above the
// roll and pitch axes (taken at the ground), including the destabilising
// gravity term of the displaced centre of gravity.

#include "dynamics/actuators.h"
#include "dynamics/lag.h"
#include "dynamics/rk4.h"
#include "dynamics/road_input.h"
#include "dynamics/tyre.h"

#include <Eigen/Core>

#include <vector>

namespace suspension::dynamics {

struct FullCarCornerParams {
  double x_m = 0, y_m = 0;
  double wheel_mass_kg = 40;
  double spring_stiffness_npm = 20000;
  Tyre tyre;
  SemiActiveDamperParams damper;
  bool active_fitted = false;
  double active_force_limit_n = 3000;
  double active_bandwidth_hz = 12;
  bool variable_spring_fitted = false;
  double variable_spring_min_npm = 15000;
  double variable_spring_max_npm = 35000;
  double variable_spring_time_constant_s = 0.3;
};

struct AntiRollBarParams {
  int left = 0, right = 0;   // corner indices
  double stiffness_npm = 0;  // on the difference of the two deflections
};

struct FullCarParams {
  double body_mass_kg = 1400;
  double roll_inertia_kgm2 = 500;
  double pitch_inertia_kgm2 = 2100;
  double cog_height_m = 0.55;
  double gravity_mps2 = 9.81;
  std::vector<FullCarCornerParams> corners;
  std::vector<AntiRollBarParams> anti_roll_bars;
};

// Accelerations of the body's manoeuvre (from tools/sim's manoeuvres).
struct BodyLoads {
  double longitudinal_accel_mps2 = 0;  // forward positive (braking negative)
  double lateral_accel_mps2 = 0;       // to the left positive
};

// What happens at one corner, after a step (truth, for sensors and metrics).
struct CornerTruth {
  double body_m = 0, body_velocity_mps = 0, body_accel_mps2 = 0;     // zB_i
  double wheel_m = 0, wheel_velocity_mps = 0, wheel_accel_mps2 = 0;  // zW_i
  double deflection_m = 0, deflection_velocity_mps = 0;              // D_i, Ddot_i
  double road_m = 0;
  double tyre_dynamic_n = 0;  // Fz_dyn
  bool lifted = false;
  double damper_force_n = 0;
  double suspension_force_n = 0;  // F_i on the body
  double active_force_n = 0;
  double active_power_w = 0;
  double damping_nspm = 0;  // realised damping of the valve
  double spring_stiffness_npm = 0;
};

struct BodyTruth {
  double heave_m = 0, pitch_rad = 0, roll_rad = 0;
  double heave_velocity_mps = 0, pitch_rate_radps = 0, roll_rate_radps = 0;
  double heave_accel_mps2 = 0, pitch_accel_radps2 = 0, roll_accel_radps2 = 0;
};

class FullCar {
 public:
  FullCar(const FullCarParams& params, double dt_s, int substeps = 1);

  int corner_count() const { return static_cast<int>(params_.corners.size()); }
  SemiActiveDamper& damper(int i) { return dampers_[static_cast<std::size_t>(i)]; }
  const SemiActiveDamper& damper(int i) const { return dampers_[static_cast<std::size_t>(i)]; }
  ActiveActuator& active(int i) { return actives_[static_cast<std::size_t>(i)]; }
  VariableSpring& variable_spring(int i) { return springs_[static_cast<std::size_t>(i)]; }

  // Process faults at a corner.
  void scale_spring(int i, double factor) { spring_scale_[static_cast<std::size_t>(i)] = factor; }
  // A load on the body at the corner's position: more mass and inertia,
  // and its weight acting from now on (the deflection sensor sees the body
  // sink, as a real load change does).
  void add_mass(int i, double mass_kg);

  // One sample: actuators step once (demands held), then the state is
  // integrated with road(t, corner) -> RoadInput evaluated at every stage.
  // `loads` are the manoeuvre's accelerations at the step's end; through
  // the step they move from the last step's (ThroughStep), so the body's
  // acceleration output at a sample is under the accelerations that the
  // vehicle reports for that sample.
  template <typename Road>
  void step(Road&& road, const BodyLoads& loads) {
    for (std::size_t i = 0; i < dampers_.size(); ++i) {
      dampers_[i].step();
      actives_[i].step();
      springs_[i].step();
    }
    longitudinal_accel_mps2_.step_to(loads.longitudinal_accel_mps2);
    lateral_accel_mps2_.step_to(loads.lateral_accel_mps2);
    const double h = dt_s_ / substeps_;
    const int n = corner_count();
    for (int s = 0; s < substeps_; ++s) {
      rk4_.step(t_ + s * h, h, x_, [&](double t, const Eigen::VectorXd& x, Eigen::VectorXd& dx) {
        for (int i = 0; i < n; ++i) road_[static_cast<std::size_t>(i)] = road(t, i);
        derivative(x, dx, (t - t_) / dt_s_);
      });
    }
    t_ += dt_s_;
    for (int i = 0; i < n; ++i) road_[static_cast<std::size_t>(i)] = road(t_, i);
    update_outputs();
  }

  const CornerTruth& corner(int i) const { return truth_[static_cast<std::size_t>(i)]; }
  const BodyTruth& body() const { return body_; }
  // Static tyre load of each corner (solved once from the stiffness of
  // springs, bars and tyres under gravity: right for any number of corners).
  // The tyre's static load now (added loads included): Fz_stat of (1.1),
  // and the level Fz_dyn is measured from.
  double static_load_n(int i) const { return loaded_static_load_n_[static_cast<std::size_t>(i)]; }
  // Static sprung load of each corner with the loads added so far
  // (add_mass), in kg: what a corner's quarter-car "mB" is at rest.
  std::vector<double> static_sprung_masses_kg() const;
  double time_s() const { return t_; }
  double total_mass_kg() const { return mass_kg_; }
  double pitch_inertia_kgm2() const { return pitch_inertia_; }
  double roll_inertia_kgm2() const { return roll_inertia_; }
  const FullCarParams& params() const { return params_; }
  // The full state [zc theta phi zW_i..., rates...], for tests.
  const Eigen::VectorXd& state() const { return x_; }

 private:
  // within_step: the stage's fraction of the sample, for the actuators.
  void derivative(const Eigen::VectorXd& x, Eigen::VectorXd& dx, double within_step);
  void update_outputs();
  void solve_static_loads();
  // Tyre loads of the static solution with extra body forces per corner.
  std::vector<double> static_tyre_loads_n(const std::vector<double>& extra_body_force_n) const;
  double spring_stiffness(std::size_t i, double within_step = 1.0) const;

  FullCarParams params_;
  double dt_s_;
  int substeps_;
  std::vector<SemiActiveDamper> dampers_;
  std::vector<ActiveActuator> actives_;
  std::vector<VariableSpring> springs_;
  std::vector<double> spring_scale_;
  std::vector<double> extra_force_n_;         // weights of added loads, per corner
  std::vector<double> static_load_n_;         // at the initial equilibrium (coordinates' origin)
  std::vector<double> loaded_static_load_n_;  // with the loads added since
  std::vector<RoadInput> road_;
  std::vector<CornerTruth> truth_;
  std::vector<double> force_scratch_;       // F_i of the last derivative evaluation
  std::vector<double> deflection_scratch_;  // D_i of the last derivative evaluation
  double mass_kg_, roll_inertia_, pitch_inertia_;
  ThroughStep longitudinal_accel_mps2_, lateral_accel_mps2_;  // the manoeuvre's, BodyLoads
  Rk4 rk4_;
  Eigen::VectorXd x_, dx_;
  double t_ = 0;
  BodyTruth body_;
};

}  // namespace suspension::dynamics
