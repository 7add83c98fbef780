#pragma once
// The actuators of one corner (paper Table 1): a continuously variable
// damper, a slow variable (air) spring (2.1) and an active force actuator.
// Each follows its demand with its own dynamics, is stepped once per sample
// with the demand held over the step, and offers its force for the plant's
// integrator. Process faults (worn damper, friction, stuck or slow valve)
// act here.

#include "dynamics/current_map.h"
#include "dynamics/damper.h"
#include "dynamics/lag.h"

#include <vector>

namespace suspension::dynamics {

struct SemiActiveDamperParams {
  bool semi_active = true;  // false: the fixed characteristic (3.3)
  NonlinearDamper passive;  // used when !semi_active
  double damping_min_nspm = 100;
  double damping_max_nspm = 5000;
  double time_constant_s = 0.008;
  double dead_time_s = 0.002;
  double friction_compression_n = 0;  // Coulomb friction of the semi-active damper
  double friction_rebound_n = 0;
  double initial_damping_nspm = 1500;
  std::vector<CurrentMap::Point> current_map;  // empty: 0.2-1.2 A over the range (Fig. 9)
};

// A semi-active damper: FD = dB(t)*Ddot + F0*sign(Ddot), where dB(t) follows
// the demand through dead time then a first-order lag, clipped to
// [dB_min, dB_max] (docs/equations.md section 2).
class SemiActiveDamper {
 public:
  SemiActiveDamper(const SemiActiveDamperParams& params, double dt_s);

  void demand_damping(double damping_nspm) { demand_nspm_ = damping_nspm; }
  // The same through the valve's current-to-damping map (Fig. 9).
  void demand_current(double current_a) { demand_nspm_ = current_map_.damping_for_current(current_a); }
  const CurrentMap& current_map() const { return current_map_; }
  // Advances the valve by one step.
  void step();
  double force(double ddot_mps, double within_step = 1.0) const;
  double realised_damping_nspm() const { return realised_nspm_.end(); }

  // Process faults.
  void scale_damping(double factor) { damping_scale_ = factor; }
  void add_friction(double newtons) { extra_friction_n_ = newtons; }
  void set_stuck(bool stuck) { stuck_ = stuck; }
  void scale_time_constant(double factor);

  const SemiActiveDamperParams& params() const { return params_; }
  double damping_scale() const { return damping_scale_; }
  double extra_friction_n() const { return extra_friction_n_; }

 private:
  SemiActiveDamperParams params_;
  CurrentMap current_map_;
  double dt_s_;
  DeadTime dead_time_;
  FirstOrderLag lag_;
  double demand_nspm_;
  ThroughStep realised_nspm_;
  double damping_scale_ = 1.0;
  double extra_friction_n_ = 0.0;
  bool stuck_ = false;
};

// Active force actuator in parallel with spring and damper: force on the
// body (up positive; the wheel gets the opposite), first-order bandwidth,
// force limit.
class ActiveActuator {
 public:
  ActiveActuator() = default;
  ActiveActuator(double force_limit_n, double bandwidth_hz, double dt_s);

  void demand_force(double force_n) { demand_n_ = force_n; }
  void step();
  double force_n(double within_step = 1.0) const { return force_n_.at(within_step); }
  bool fitted() const { return fitted_; }
  // Mechanical power the actuator puts into the suspension:
  // F * (zB' - zW') = -F * Ddot (Table 1 quotes |dFu * Ddot|).
  double power_w(double ddot_mps) const { return -force_n_.end() * ddot_mps; }

 private:
  bool fitted_ = false;
  double limit_n_ = 0;
  FirstOrderLag lag_;
  double demand_n_ = 0;
  ThroughStep force_n_;
};

// Variable (air) spring (2.1): stiffness follows the demand slowly, within
// [c_min, c_max]. Adds (c(t) - c_nominal) * D to the corner's spring force.
class VariableSpring {
 public:
  VariableSpring() = default;
  VariableSpring(double nominal_npm, double min_npm, double max_npm, double time_constant_s, double dt_s);

  void demand_stiffness(double stiffness_npm) { demand_npm_ = stiffness_npm; }
  void step();
  bool fitted() const { return fitted_; }
  double stiffness_npm(double within_step = 1.0) const { return stiffness_npm_.at(within_step); }

 private:
  bool fitted_ = false;
  double min_npm_ = 0, max_npm_ = 0;
  FirstOrderLag lag_;
  double demand_npm_ = 0;
  ThroughStep stiffness_npm_;
};

}  // namespace suspension::dynamics
