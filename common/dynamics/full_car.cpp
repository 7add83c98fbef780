#include "dynamics/full_car.h"

#include <Eigen/Dense>

namespace suspension::dynamics {

FullCar::FullCar(const FullCarParams& params, double dt_s, int substeps)
    : params_(params),
      dt_s_(dt_s),
      substeps_(substeps < 1 ? 1 : substeps),
      mass_kg_(params.body_mass_kg),
      roll_inertia_(params.roll_inertia_kgm2),
      pitch_inertia_(params.pitch_inertia_kgm2),
      rk4_(2 * (3 + static_cast<Eigen::Index>(params.corners.size()))) {
  const std::size_t n = params_.corners.size();
  dampers_.reserve(n);
  for (const auto& corner : params_.corners) {
    dampers_.emplace_back(corner.damper, dt_s);
    actives_.push_back(corner.active_fitted
                           ? ActiveActuator(corner.active_force_limit_n, corner.active_bandwidth_hz, dt_s)
                           : ActiveActuator());
    springs_.push_back(corner.variable_spring_fitted
                           ? VariableSpring(corner.spring_stiffness_npm, corner.variable_spring_min_npm,
                                            corner.variable_spring_max_npm, corner.variable_spring_time_constant_s,
                                            dt_s)
                           : VariableSpring());
  }
  spring_scale_.assign(n, 1.0);
  extra_force_n_.assign(n, 0.0);
  road_.assign(n, RoadInput{});
  truth_.assign(n, CornerTruth{});
  force_scratch_.assign(n, 0.0);
  deflection_scratch_.assign(n, 0.0);
  x_ = Eigen::VectorXd::Zero(2 * (3 + static_cast<Eigen::Index>(n)));
  dx_ = Eigen::VectorXd::Zero(x_.size());
  solve_static_loads();
  update_outputs();
}

void FullCar::add_mass(int i, double mass_kg) {
  const auto& c = params_.corners[static_cast<std::size_t>(i)];
  mass_kg_ += mass_kg;
  roll_inertia_ += mass_kg * c.y_m * c.y_m;
  pitch_inertia_ += mass_kg * c.x_m * c.x_m;
  extra_force_n_[static_cast<std::size_t>(i)] -= mass_kg * params_.gravity_mps2;
  // The wheel now sits lower, in equilibrium under a larger tyre load; the
  // ride metric's Fz_dyn is about that load (docs/equations.md section 1).
  loaded_static_load_n_ = static_tyre_loads_n(extra_force_n_);
}

double FullCar::spring_stiffness(std::size_t i, double within_step) const {
  const double base =
      springs_[i].fitted() ? springs_[i].stiffness_npm(within_step) : params_.corners[i].spring_stiffness_npm;
  return base * spring_scale_[i];
}

std::vector<double> FullCar::static_tyre_loads_n(const std::vector<double>& extra_body_force_n) const {
  // Generalised coordinates q = [zc, theta, phi, zW_i]; D_i = e_i^T q.
  const auto n = static_cast<Eigen::Index>(params_.corners.size());
  const Eigen::Index size = 3 + n;
  Eigen::MatrixXd stiffness = Eigen::MatrixXd::Zero(size, size);
  Eigen::VectorXd load = Eigen::VectorXd::Zero(size);
  std::vector<Eigen::VectorXd> e(static_cast<std::size_t>(n), Eigen::VectorXd::Zero(size));
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& c = params_.corners[static_cast<std::size_t>(i)];
    auto& ei = e[static_cast<std::size_t>(i)];
    ei[0] = -1.0;
    ei[1] = c.x_m;
    ei[2] = -c.y_m;
    ei[3 + i] = 1.0;
    stiffness += c.spring_stiffness_npm * ei * ei.transpose();
    stiffness(3 + i, 3 + i) += c.tyre.stiffness_npm;
    load[3 + i] = -c.wheel_mass_kg * params_.gravity_mps2;
    // A vertical force at the corner's body point: (F, -x F, y F).
    const double f = extra_body_force_n[static_cast<std::size_t>(i)];
    load[0] += f;
    load[1] += -c.x_m * f;
    load[2] += c.y_m * f;
  }
  for (const auto& bar : params_.anti_roll_bars) {
    const Eigen::VectorXd diff = e[static_cast<std::size_t>(bar.left)] - e[static_cast<std::size_t>(bar.right)];
    stiffness += bar.stiffness_npm * diff * diff.transpose();
  }
  load[0] -= params_.body_mass_kg * params_.gravity_mps2;
  const Eigen::VectorXd q = stiffness.ldlt().solve(load);
  std::vector<double> loads(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    loads[static_cast<std::size_t>(i)] = -params_.corners[static_cast<std::size_t>(i)].tyre.stiffness_npm * q[3 + i];
  }
  return loads;
}

void FullCar::solve_static_loads() {
  static_load_n_ = static_tyre_loads_n(std::vector<double>(params_.corners.size(), 0.0));
  loaded_static_load_n_ = static_load_n_;
}

std::vector<double> FullCar::static_sprung_masses_kg() const {
  auto loads = static_tyre_loads_n(extra_force_n_);
  for (std::size_t i = 0; i < loads.size(); ++i) {
    loads[i] = loads[i] / params_.gravity_mps2 - params_.corners[i].wheel_mass_kg;
  }
  return loads;
}

void FullCar::derivative(const Eigen::VectorXd& x, Eigen::VectorXd& dx, double within_step) {
  const std::size_t n = params_.corners.size();
  const auto m = static_cast<Eigen::Index>(3 + n);
  const double zc = x[0], theta = x[1], phi = x[2];
  const double vz = x[m], vtheta = x[m + 1], vphi = x[m + 2];
  for (std::size_t i = 0; i < n; ++i) {
    const auto& c = params_.corners[i];
    const auto k = static_cast<Eigen::Index>(i);
    const double d = x[3 + k] - (zc - c.x_m * theta + c.y_m * phi);
    const double ddot = x[m + 3 + k] - (vz - c.x_m * vtheta + c.y_m * vphi);
    force_scratch_[i] =
        spring_stiffness(i, within_step) * d + dampers_[i].force(ddot, within_step) + actives_[i].force_n(within_step);
    deflection_scratch_[i] = d;
  }
  for (const auto& bar : params_.anti_roll_bars) {
    const auto l = static_cast<std::size_t>(bar.left), r = static_cast<std::size_t>(bar.right);
    const double f = bar.stiffness_npm * (deflection_scratch_[l] - deflection_scratch_[r]);
    force_scratch_[l] += f;
    force_scratch_[r] -= f;
  }
  const double g = params_.gravity_mps2;
  const double h = params_.cog_height_m;
  double heave_force = 0, pitch_moment = 0, roll_moment = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& c = params_.corners[i];
    const auto k = static_cast<Eigen::Index>(i);
    const double on_body = force_scratch_[i] + extra_force_n_[i];
    heave_force += on_body;
    pitch_moment += -c.x_m * on_body;
    roll_moment += c.y_m * on_body;
    const auto tyre = c.tyre.force(road_[i], x[3 + k], x[m + 3 + k], static_load_n_[i]);
    dx[3 + k] = x[m + 3 + k];
    dx[m + 3 + k] = (tyre.dynamic_n - force_scratch_[i]) / c.wheel_mass_kg;
  }
  // The whole sprung mass, loads included (taken at the centre of
  // gravity's height): a load leans into a curve with the body.
  pitch_moment += mass_kg_ * h * (-longitudinal_accel_mps2_.at(within_step) + g * theta);
  roll_moment += mass_kg_ * h * (lateral_accel_mps2_.at(within_step) + g * phi);
  dx[0] = vz;
  dx[1] = vtheta;
  dx[2] = vphi;
  dx[m] = heave_force / mass_kg_;
  dx[m + 1] = pitch_moment / pitch_inertia_;
  dx[m + 2] = roll_moment / roll_inertia_;
}

void FullCar::update_outputs() {
  derivative(x_, dx_, 1.0);
  const std::size_t n = params_.corners.size();
  const auto m = static_cast<Eigen::Index>(3 + n);
  body_ = BodyTruth{x_[0], x_[1], x_[2], x_[m], x_[m + 1], x_[m + 2], dx_[m], dx_[m + 1], dx_[m + 2]};
  for (std::size_t i = 0; i < n; ++i) {
    const auto& c = params_.corners[i];
    const auto k = static_cast<Eigen::Index>(i);
    CornerTruth& t = truth_[i];
    t.body_m = x_[0] - c.x_m * x_[1] + c.y_m * x_[2];
    t.body_velocity_mps = x_[m] - c.x_m * x_[m + 1] + c.y_m * x_[m + 2];
    t.body_accel_mps2 = dx_[m] - c.x_m * dx_[m + 1] + c.y_m * dx_[m + 2];
    t.wheel_m = x_[3 + k];
    t.wheel_velocity_mps = x_[m + 3 + k];
    t.wheel_accel_mps2 = dx_[m + 3 + k];
    t.deflection_m = t.wheel_m - t.body_m;
    t.deflection_velocity_mps = t.wheel_velocity_mps - t.body_velocity_mps;
    t.road_m = road_[i].height_m;
    const auto tyre = c.tyre.force(road_[i], t.wheel_m, t.wheel_velocity_mps, static_load_n_[i]);
    // About the static load now: an added load is not a dynamic one.
    t.tyre_dynamic_n = tyre.dynamic_n + static_load_n_[i] - loaded_static_load_n_[i];
    t.lifted = tyre.lifted;
    t.damper_force_n = dampers_[i].force(t.deflection_velocity_mps);
    t.suspension_force_n = force_scratch_[i];
    t.active_force_n = actives_[i].force_n();
    t.active_power_w = actives_[i].power_w(t.deflection_velocity_mps);
    t.damping_nspm = dampers_[i].realised_damping_nspm();
    t.spring_stiffness_npm = spring_stiffness(i);
  }
}

}  // namespace suspension::dynamics
