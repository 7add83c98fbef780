#pragma once
// What the corner's estimator is told, as a plain struct: the algorithm
// library takes no configuration types (docs/architecture.md, the tiers).
// The schema (`EstimatorConfig` in vehicle_config.proto) says what each
// setting means and holds the defaults; estimator_config.h converts, and a
// test holds these defaults equal to the schema's.

#include "estimation/standstill_excitation.h"

#include <string_view>

namespace suspension::estimation {

enum class EstimationAlgorithm { kDsfi, kRls };
enum class DamperModelKind { kPiecewiseSix, kNonlinear, kLinear };

// The model's name as a snapshot records it (the schema's enum names, so
// that snapshots written before the plain settings still restore).
inline std::string_view damper_model_name(DamperModelKind model) {
  switch (model) {
    case DamperModelKind::kLinear:
      return "LINEAR";
    case DamperModelKind::kNonlinear:
      return "NONLINEAR";
    case DamperModelKind::kPiecewiseSix:
      break;
  }
  return "PIECEWISE_SIX";
}

struct EstimatorSettings {
  EstimationAlgorithm algorithm = EstimationAlgorithm::kDsfi;
  DamperModelKind damper_model = DamperModelKind::kPiecewiseSix;
  double forgetting_factor = 0.999;
  // The piecewise damper's breakpoints (4.12)-(4.14): 0 < v13 < v35, v46 < v24 < 0.
  double breakpoint_v13_mps = 0.1;
  double breakpoint_v35_mps = 0.3;
  double breakpoint_v24_mps = -0.1;
  double breakpoint_v46_mps = -0.3;
  double filter_cutoff_hz = 15;  // the regression filter
  // The excitation indicator (Fig. 5).
  double min_speed_mps = 2;
  double excitation_window_s = 1;
  double min_body_accel_std_mps2 = 0.1;
  double min_deflection_std_m = 0.001;
  double settle_band = 0.02;
  double settle_time_s = 0.5;
  bool static_mass_estimate = true;
  double static_mass_time_constant_s = 3;
  bool use_wheel_accel = false;  // (4.4)
  double initial_covariance = 1e6;
  double min_information = 1;
  double body_velocity_time_constant_s = 1;
  double derivative_cutoff_hz = 100;
  double stick_velocity_mps = 0.02;
  double stick_hold_s = 0.02;
  double excitation_lookahead_s = 0.1;
  double side_velocity_half_window_s = 0.01;
  bool noise_compensation = true;
  double noise_variance_time_constant_s = 5;
  // A standing car on a rig (standstill_excitation.h); its window is
  // excitation_window_s.
  double standstill_speed_mps = 0.1;
  double standstill_settle_s = 1;
  double rig_band_cutoff_hz = 4;
  double min_rig_deflection_std_m = 0.001;
  double min_rig_band_share = 0.5;

  bool operator==(const EstimatorSettings&) const = default;
};

// The rig gate's settings (the corner's excitation indicator and the
// supervisor's vehicle estimator share them).
inline StandstillExcitationParams standstill_excitation_params(const EstimatorSettings& s) {
  return {s.standstill_speed_mps, s.standstill_settle_s,      s.rig_band_cutoff_hz,
          s.excitation_window_s,  s.min_rig_deflection_std_m, s.min_rig_band_share};
}

}  // namespace suspension::estimation
