#include "dynamics/quarter_car.h"

namespace suspension::dynamics {

QuarterCar::QuarterCar(const QuarterCarParams& params, double dt_s, int substeps)
    : params_(params),
      dt_s_(dt_s),
      substeps_(substeps < 1 ? 1 : substeps),
      damper_(params.damper, dt_s),
      rk4_(4),
      x_(Eigen::VectorXd::Zero(4)),
      dx_(Eigen::VectorXd::Zero(4)),
      static_load_n_((params.body_mass_kg + params.wheel_mass_kg) * params.gravity_mps2) {}

void QuarterCar::derivative(const Eigen::VectorXd& x, const RoadInput& road, double within_step, Eigen::VectorXd& dx) {
  const double d = x[2] - x[0];
  const double ddot = x[3] - x[1];
  const double fd = damper_.force(ddot, within_step);
  const auto tyre = params_.tyre.force(road, x[2], x[3], static_load_n_);
  const double suspension = params_.spring_stiffness_npm * d + fd + active_n_;
  dx[0] = x[1];
  dx[1] = (suspension - load_n_) / params_.body_mass_kg;  // (3.1)
  dx[2] = x[3];
  dx[3] = (tyre.dynamic_n - suspension) / params_.wheel_mass_kg;  // (3.2)
}

void QuarterCar::update_outputs(const RoadInput& road) {
  derivative(x_, road, 1.0, dx_);
  const auto tyre = params_.tyre.force(road, x_[2], x_[3], static_load_n_);
  state_.body_m = x_[0];
  state_.body_velocity_mps = x_[1];
  state_.body_accel_mps2 = dx_[1];
  state_.wheel_m = x_[2];
  state_.wheel_velocity_mps = x_[3];
  state_.wheel_accel_mps2 = dx_[3];
  state_.deflection_m = x_[2] - x_[0];
  state_.deflection_velocity_mps = x_[3] - x_[1];
  state_.tyre_dynamic_n = tyre.dynamic_n;
  state_.lifted = tyre.lifted;
  state_.damper_force_n = damper_.force(state_.deflection_velocity_mps);
}

}  // namespace suspension::dynamics
