#include "estimation/vehicle_estimator.h"

#include <Eigen/Dense>

#include <cmath>

namespace suspension::estimation {

VehicleEstimator::VehicleEstimator(const VehicleEstimatorParams& params)
    : params_(params),
      dsfi_(params.forgetting, params.initial_covariance,
            kBodyParams + kCornerParams * static_cast<int>(params.corners.size())) {
  const auto n = static_cast<Eigen::Index>(params_.corners.size());
  const Eigen::Index p = kBodyParams + kCornerParams * n;
  Eigen::MatrixXd geometry(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& c = params_.corners[static_cast<std::size_t>(i)];
    geometry.row(i) << 1.0, -c.x_m, c.y_m;  // zB_i'' = zc'' - x_i th'' + y_i ph''
  }
  accel_fit_ = geometry.completeOrthogonalDecomposition().pseudoInverse();
  for (Eigen::Index i = 0; i < n; ++i) {
    fast_deflection_.emplace_back(params_.derivative_cutoff_hz, params_.dt_s);
    fast_accel_.emplace_back(params_.derivative_cutoff_hz, params_.dt_s);
    standstill_.emplace_back(params_.standstill, params_.dt_s);
  }
  column_filters_.assign(static_cast<std::size_t>(3 * p), StateVariableFilter(params_.filter_cutoff_hz, params_.dt_s));
  output_filters_.assign(3, StateVariableFilter(params_.filter_cutoff_hz, params_.dt_s));
  deflection_ = velocity_ = accel_ = known_force_ = Eigen::VectorXd::Zero(n);
  modal_accel_ = Eigen::VectorXd::Zero(3);
  rows_ = Eigen::MatrixXd::Zero(3, p);
  row_scratch_ = Eigen::VectorXd::Zero(p);
  out_.corners.assign(static_cast<std::size_t>(n), {});
}

void VehicleEstimator::step(const double* body_accel_mps2, const double* deflection_m, double ax, double ay,
                            double speed_mps, double t_s) {
  const auto n = static_cast<Eigen::Index>(params_.corners.size());
  const Eigen::Index p = kBodyParams + kCornerParams * n;
  bool sticking = false, on_rig = false;
  for (Eigen::Index i = 0; i < n; ++i) {
    auto& fd = fast_deflection_[static_cast<std::size_t>(i)];
    auto& fa = fast_accel_[static_cast<std::size_t>(i)];
    fd.step(deflection_m[i]);
    fa.step(body_accel_mps2[i]);
    deflection_[i] = fd.value();
    if (standstill_[static_cast<std::size_t>(i)].update(speed_mps, deflection_[i])) on_rig = true;
    velocity_[i] = fd.derivative();
    accel_[i] = fa.value();
    if (std::abs(velocity_[i]) < params_.stick_velocity_mps) sticking = true;
  }
  if (sticking) last_stick_s_ = t_s;
  spring_and_bar_forces(params_, deflection_, known_force_);
  modal_accel_ = accel_fit_ * accel_;
  const double h = params_.cog_height_m;

  // Raw rows (heave, pitch, roll), each column then filtered.
  for (int r = 0; r < 3; ++r) {
    row_scratch_.setZero();
    double y = 0;
    if (r == 0) {
      row_scratch_[0] = modal_accel_[0];
    } else if (r == 1) {
      row_scratch_[0] = h * ax;
      row_scratch_[1] = modal_accel_[1];
    } else {
      row_scratch_[0] = -h * ay;
      row_scratch_[2] = modal_accel_[2];
    }
    row_scratch_[3 + r] = 1.0;  // F0, M0_pitch, M0_roll
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto& c = params_.corners[static_cast<std::size_t>(i)];
      // Lever of corner i in this equation: 1, -x_i, y_i.
      const double lever = r == 0 ? 1.0 : (r == 1 ? -c.x_m : c.y_m);
      y += lever * known_force_[i];
      const double v = velocity_[i];
      const Eigen::Index k = kBodyParams + kCornerParams * i;
      // sum lever K = [M..] - sum lever FD  =>  FD columns carry -lever.
      row_scratch_[v >= 0 ? k : k + 1] = -lever * v;
      row_scratch_[k + 2] = -lever * (v >= 0 ? 1.0 : -1.0);
    }
    for (Eigen::Index j = 0; j < p; ++j) {
      auto& f = column_filters_[static_cast<std::size_t>(r * p + j)];
      f.step(row_scratch_[j]);
      rows_(r, j) = f.value();
    }
    output_filters_[static_cast<std::size_t>(r)].step(y);
    outputs_[r] = output_filters_[static_cast<std::size_t>(r)].value();
  }

  const bool slow = std::isfinite(speed_mps) && speed_mps < params_.min_speed_mps && !on_rig;
  if (!slow && t_s - last_stick_s_ >= params_.stick_hold_s) {
    const double forgetting = dsfi_.min_information_diagonal() < params_.min_information ? 1.0 : params_.forgetting;
    for (int r = 0; r < 3; ++r) {
      row_scratch_ = rows_.row(r).transpose();
      dsfi_.update(row_scratch_, outputs_[r], r == 0 ? forgetting : 1.0);
    }
    ++out_.updates;
  }
  const auto& theta = dsfi_.estimate();
  out_.body_mass_kg = theta[0];
  out_.pitch_inertia_kgm2 = theta[1];
  out_.roll_inertia_kgm2 = theta[2];
  for (Eigen::Index i = 0; i < n; ++i) {
    auto& c = out_.corners[static_cast<std::size_t>(i)];
    const Eigen::Index k = kBodyParams + kCornerParams * i;
    c.damping_compression_nspm = theta[k];
    c.damping_rebound_nspm = theta[k + 1];
    c.friction_compression_n = c.friction_rebound_n = std::abs(theta[k + 2]);
  }
}

}  // namespace suspension::estimation
