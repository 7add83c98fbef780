#include "estimation/estimator_config.h"

namespace suspension::estimation {
namespace {

DamperModelKind damper_model(config::EstimatorConfig::DamperModel model) {
  switch (model) {
    case config::EstimatorConfig::LINEAR:
      return DamperModelKind::kLinear;
    case config::EstimatorConfig::NONLINEAR:
      return DamperModelKind::kNonlinear;
    case config::EstimatorConfig::PIECEWISE_SIX:
      break;
  }
  return DamperModelKind::kPiecewiseSix;
}

}  // namespace

EstimatorSettings estimator_settings(const config::EstimatorConfig& c) {
  EstimatorSettings s;
  s.algorithm = c.algorithm() == config::EstimatorConfig::RLS ? EstimationAlgorithm::kRls : EstimationAlgorithm::kDsfi;
  s.damper_model = damper_model(c.damper_model());
  s.forgetting_factor = c.forgetting_factor();
  s.breakpoint_v13_mps = c.breakpoint_v13_mps();
  s.breakpoint_v35_mps = c.breakpoint_v35_mps();
  s.breakpoint_v24_mps = c.breakpoint_v24_mps();
  s.breakpoint_v46_mps = c.breakpoint_v46_mps();
  s.filter_cutoff_hz = c.filter_cutoff_hz();
  s.min_speed_mps = c.min_speed_mps();
  s.excitation_window_s = c.excitation_window_s();
  s.min_body_accel_std_mps2 = c.min_body_accel_std_mps2();
  s.min_deflection_std_m = c.min_deflection_std_m();
  s.settle_band = c.settle_band();
  s.settle_time_s = c.settle_time_s();
  s.static_mass_estimate = c.static_mass_estimate();
  s.static_mass_time_constant_s = c.static_mass_time_constant_s();
  s.use_wheel_accel = c.use_wheel_accel();
  s.initial_covariance = c.initial_covariance();
  s.min_information = c.min_information();
  s.body_velocity_time_constant_s = c.body_velocity_time_constant_s();
  s.derivative_cutoff_hz = c.derivative_cutoff_hz();
  s.stick_velocity_mps = c.stick_velocity_mps();
  s.stick_hold_s = c.stick_hold_s();
  s.excitation_lookahead_s = c.excitation_lookahead_s();
  s.side_velocity_half_window_s = c.side_velocity_half_window_s();
  s.noise_compensation = c.noise_compensation();
  s.noise_variance_time_constant_s = c.noise_variance_time_constant_s();
  s.standstill_speed_mps = c.standstill_speed_mps();
  s.standstill_settle_s = c.standstill_settle_s();
  s.rig_band_cutoff_hz = c.rig_band_cutoff_hz();
  s.min_rig_deflection_std_m = c.min_rig_deflection_std_m();
  s.min_rig_band_share = c.min_rig_band_share();
  return s;
}

}  // namespace suspension::estimation
