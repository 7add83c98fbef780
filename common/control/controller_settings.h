#pragma once
// What the corner's controller is told, as a plain struct: the control
// library takes no configuration types (docs/architecture.md, the tiers).
// The schema (`ControllerConfig` in vehicle_config.proto) says what each
// setting means and holds the defaults; controller_config.h converts, and
// a test holds these defaults equal to the schema's.

#include <string_view>

namespace suspension::control {

// The feedback laws of section 5 (the schema's values, in its order).
enum class ControllerKind { kPassive, kSkyhook, kSkyhookOnOff, kGroundhook, kHybrid, kLq, kAdaptiveLq };

// The schema's name of a kind (reports, benchmark labels).
inline std::string_view controller_kind_name(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::kPassive:
      return "PASSIVE";
    case ControllerKind::kSkyhook:
      return "SKYHOOK";
    case ControllerKind::kSkyhookOnOff:
      return "SKYHOOK_ON_OFF";
    case ControllerKind::kGroundhook:
      return "GROUNDHOOK";
    case ControllerKind::kHybrid:
      return "HYBRID";
    case ControllerKind::kLq:
      return "LQ";
    case ControllerKind::kAdaptiveLq:
      break;
  }
  return "ADAPTIVE_LQ";
}

// LQ and its parameter-adaptive form (Fig. 12) share the state feedback.
constexpr bool uses_lq(ControllerKind kind) {
  return kind == ControllerKind::kLq || kind == ControllerKind::kAdaptiveLq;
}

struct ControllerSettings {
  ControllerKind kind = ControllerKind::kSkyhook;
  double passive_damping_nspm = 1500;
  double skyhook_damping_nspm = 3000;
  double groundhook_damping_nspm = 1000;
  double hybrid_sky_share = 0.8;
  // LQ weights on body acceleration, dynamic tyre load, deflection and force.
  double lq_weight_body_accel = 1;
  double lq_weight_tyre_load = 3e-7;
  double lq_weight_deflection = 1000;
  double lq_weight_force = 1e-8;
  double adaptation_threshold = 0.05;
  double min_deflection_velocity_mps = 0.005;  // (5.4)'s division guard
  double adaptation_period_s = 0.1;
  double adaptation_blend_s = 0.5;
  bool fade_compensation = true;
  double fade_forgetting_factor = 0.9999;
  double observer_force_intensity_n2ps = 4e8;
  double observer_road_velocity_intensity_m2ps = 1.01e-3;
  double prediction_horizon_s = 0.005;
  double deflection_mean_time_constant_s = 2;
  double command_filter_time_constant_s = 0;
  double realisation_horizon_s = 0;
  double realisation_rate_weight_m2ps2 = 0.1;

  bool operator==(const ControllerSettings&) const = default;
};

}  // namespace suspension::control
