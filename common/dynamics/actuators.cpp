#include "dynamics/actuators.h"

#include <algorithm>
#include <numbers>

namespace suspension::dynamics {

SemiActiveDamper::SemiActiveDamper(const SemiActiveDamperParams& params, double dt_s)
    : params_(params),
      current_map_(params.current_map, params.damping_min_nspm, params.damping_max_nspm),
      dt_s_(dt_s),
      dead_time_(params.dead_time_s, dt_s, params.initial_damping_nspm),
      lag_(params.time_constant_s, dt_s, params.initial_damping_nspm),
      demand_nspm_(params.initial_damping_nspm),
      realised_nspm_(std::clamp(params.initial_damping_nspm, params.damping_min_nspm, params.damping_max_nspm)) {}

void SemiActiveDamper::scale_time_constant(double factor) {
  lag_.set(params_.time_constant_s * factor, dt_s_);
}

void SemiActiveDamper::step() {
  const double delayed = dead_time_.step(demand_nspm_);
  if (stuck_) {
    realised_nspm_.hold();  // the valve holds where it is
    return;
  }
  realised_nspm_.step_to(std::clamp(lag_.step(delayed), params_.damping_min_nspm, params_.damping_max_nspm));
}

double SemiActiveDamper::force(double ddot_mps, double within_step) const {
  if (!params_.semi_active) {
    // A worn damper loses its viscous part; friction stays (and may grow).
    return damping_scale_ * params_.passive.viscous_force(ddot_mps) + params_.passive.friction_force(ddot_mps) +
           extra_friction_n_ * smooth_sign(ddot_mps);
  }
  const double friction_n =
      (ddot_mps >= 0.0 ? params_.friction_compression_n : params_.friction_rebound_n) + extra_friction_n_;
  return damping_scale_ * realised_nspm_.at(within_step) * ddot_mps + friction_n * smooth_sign(ddot_mps);
}

ActiveActuator::ActiveActuator(double force_limit_n, double bandwidth_hz, double dt_s)
    : fitted_(true), limit_n_(force_limit_n), lag_(1.0 / (2.0 * std::numbers::pi * bandwidth_hz), dt_s, 0.0) {}

void ActiveActuator::step() {
  if (!fitted_) return;
  force_n_.step_to(std::clamp(lag_.step(std::clamp(demand_n_, -limit_n_, limit_n_)), -limit_n_, limit_n_));
}

VariableSpring::VariableSpring(double nominal_npm, double min_npm, double max_npm, double time_constant_s, double dt_s)
    : fitted_(true),
      min_npm_(min_npm),
      max_npm_(max_npm),
      lag_(time_constant_s, dt_s, std::clamp(nominal_npm, min_npm, max_npm)),
      demand_npm_(std::clamp(nominal_npm, min_npm, max_npm)),
      stiffness_npm_(std::clamp(nominal_npm, min_npm, max_npm)) {}

void VariableSpring::step() {
  if (!fitted_) return;
  stiffness_npm_.step_to(std::clamp(lag_.step(std::clamp(demand_npm_, min_npm_, max_npm_)), min_npm_, max_npm_));
}

}  // namespace suspension::dynamics
