#pragma once
// Vehicle-level parameter estimation: the three rigid-body equations of the
// full car (heave, pitch, roll; common/dynamics/full_car.h) over every
// corner's D and zB'' at once. A corner's (4.1) is a quarter-car equation:
// on a car its body acceleration also follows the other corners' forces
// through pitch and roll inertia, and the anti-roll bars act on it unseen,
// so per corner the damping and mass come out biased (docs/estimation.md).
// Here the spring and bar forces are known from configuration and
// deflections, the body's modal accelerations are fitted to the corner
// accelerometers, and the unknowns are
// in three regression rows per sample:
//   sum K_i       = M zc''    - sum FD_i           + F0
//   sum -x_i K_i  = Iyy th''  - sum -x_i FD_i      + M h ax  + M0_pitch
//   sum  y_i K_i  = Ixx ph''  - sum  y_i FD_i      - M h ay  + M0_roll
// with K_i = c_i D_i + F_bar_i and FD_i = dB_side Ddot_i + F_i sign(Ddot_i).
//   theta = [M, Iyy, Ixx, F0, M0_pitch, M0_roll, (dB_c, dB_r, F) per corner]
// Friction is one magnitude per corner here: with an offset per side, a
// constant force pattern over the corners that moves neither heave, pitch
// nor roll (the warp) would be unidentifiable. The three constants take the
// weight of a load added after the sensors were zeroed, and any offset.
// (The gravity terms M g h theta, M g h phi are neglected: small on a road,
// a few per cent of the manoeuvre moment in a lane change.) Every column
// passes the regression filter, as in the corner estimator; updates are
// withheld while any corner sticks. Bounded time, no allocation per sample.

#include "estimation/dsfi.h"
#include "estimation/standstill_excitation.h"
#include "estimation/state_variable_filter.h"

#include <Eigen/Core>

#include <vector>

namespace suspension::estimation {

struct VehicleEstimatorParams {
  struct Corner {
    double x_m = 0, y_m = 0;
    double spring_stiffness_npm = 20000;
  };
  struct Bar {
    int left = 0, right = 0;
    double stiffness_npm = 0;
  };
  std::vector<Corner> corners;
  std::vector<Bar> bars;
  double cog_height_m = 0.55;
  double dt_s = 0.001;
  double derivative_cutoff_hz = 100;
  double filter_cutoff_hz = 15;
  double forgetting = 0.9995;
  double initial_covariance = 1e9;
  double stick_velocity_mps = 0.02;
  double stick_hold_s = 0.02;
  double min_speed_mps = 2;
  double min_information = 1.0;
  // Below min_speed_mps, a standing car is estimated while any corner is
  // moved from below (a rig, standstill_excitation.h).
  StandstillExcitationParams standstill;
};

struct VehicleEstimates {
  double body_mass_kg = 0;
  double pitch_inertia_kgm2 = 0;
  double roll_inertia_kgm2 = 0;
  struct CornerDamper {
    double damping_compression_nspm = 0, damping_rebound_nspm = 0;
    double friction_compression_n = 0, friction_rebound_n = 0;  // magnitudes
  };
  std::vector<CornerDamper> corners;
  std::uint64_t updates = 0;
};

// Forces of springs and anti-roll bars on the body at each corner for these
// deflections, K_i = c_i D_i + F_bar_i (both known from configuration).
// `force_n` must have one entry per corner.
template <typename Deflections, typename Forces>
void spring_and_bar_forces(const VehicleEstimatorParams& params, const Deflections& deflection_m, Forces& force_n) {
  for (std::size_t i = 0; i < params.corners.size(); ++i) {
    force_n[i] = params.corners[i].spring_stiffness_npm * deflection_m[i];
  }
  for (const auto& bar : params.bars) {
    const double f = bar.stiffness_npm * (deflection_m[bar.left] - deflection_m[bar.right]);
    force_n[bar.left] += f;
    force_n[bar.right] -= f;
  }
}

class VehicleEstimator {
 public:
  explicit VehicleEstimator(const VehicleEstimatorParams& params);

  // One sample of every corner (arrays of corner_count(), in configuration
  // order) and the manoeuvre accelerations (VehicleMotion; 0 if unknown).
  void step(const double* body_accel_mps2, const double* deflection_m, double longitudinal_accel_mps2,
            double lateral_accel_mps2, double speed_mps, double t_s);

  const VehicleEstimates& estimates() const { return out_; }
  const VehicleEstimatorParams& params() const { return params_; }
  int corner_count() const { return static_cast<int>(params_.corners.size()); }
  int parameter_count() const { return kBodyParams + kCornerParams * corner_count(); }
  static constexpr int kBodyParams = 6;
  static constexpr int kCornerParams = 3;

 private:
  VehicleEstimatorParams params_;
  Eigen::MatrixXd accel_fit_;  // 3 x N: [zc'', th'', ph''] from the corner accelerations
  std::vector<StateVariableFilter> fast_deflection_, fast_accel_;
  std::vector<StateVariableFilter> column_filters_;  // 3 rows x P columns
  std::vector<StateVariableFilter> output_filters_;  // 3 rows
  std::vector<StandstillExcitation> standstill_;     // one per corner
  Dsfi<Eigen::Dynamic> dsfi_;
  Eigen::VectorXd deflection_, velocity_, accel_, known_force_, modal_accel_;
  Eigen::MatrixXd rows_;  // 3 x P, filtered
  Eigen::Vector3d outputs_;
  Eigen::VectorXd row_scratch_;
  double last_stick_s_ = -1e9;
  VehicleEstimates out_;
};

}  // namespace suspension::estimation
