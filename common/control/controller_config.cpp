#include "control/controller_config.h"

#include <cmath>

namespace suspension::control {

ControllerSettings controller_settings(const config::ControllerConfig& c) {
  ControllerSettings s;
  // The kinds are the schema's, in its order (controller_settings.h).
  s.kind = static_cast<ControllerKind>(c.kind());
  s.passive_damping_nspm = c.passive_damping_nspm();
  s.skyhook_damping_nspm = c.skyhook_damping_nspm();
  s.groundhook_damping_nspm = c.groundhook_damping_nspm();
  s.hybrid_sky_share = c.hybrid_sky_share();
  s.lq_weight_body_accel = c.lq_weight_body_accel();
  s.lq_weight_tyre_load = c.lq_weight_tyre_load();
  s.lq_weight_deflection = c.lq_weight_deflection();
  s.lq_weight_force = c.lq_weight_force();
  s.adaptation_threshold = c.adaptation_threshold();
  s.min_deflection_velocity_mps = c.min_deflection_velocity_mps();
  s.adaptation_period_s = c.adaptation_period_s();
  s.adaptation_blend_s = c.adaptation_blend_s();
  s.fade_compensation = c.fade_compensation();
  s.fade_forgetting_factor = c.fade_forgetting_factor();
  s.observer_force_intensity_n2ps = c.observer_force_intensity_n2ps();
  s.observer_road_velocity_intensity_m2ps = c.observer_road_velocity_intensity_m2ps();
  s.prediction_horizon_s = c.prediction_horizon_s();
  s.deflection_mean_time_constant_s = c.deflection_mean_time_constant_s();
  s.command_filter_time_constant_s = c.command_filter_time_constant_s();
  s.realisation_horizon_s = c.realisation_horizon_s();
  s.realisation_rate_weight_m2ps2 = c.realisation_rate_weight_m2ps2();
  return s;
}

CornerControllerParams corner_controller_params(const config::VehicleConfig& vehicle, int corner_index,
                                                double body_mass_kg) {
  const auto& corner = vehicle.corner(corner_index);
  const auto& c = vehicle.controller();
  CornerControllerParams p;
  p.settings = controller_settings(c);
  p.dt_s = 1.0 / vehicle.sample_rate_hz();
  p.design.body_mass_kg = body_mass_kg;
  p.design.wheel_mass_kg = corner.unsprung_mass_kg();
  p.design.spring_npm = corner.spring_stiffness_npm();
  p.design.tyre_npm = corner.tyre().stiffness_npm();
  p.design.damping_nspm = c.passive_damping_nspm();
  p.observer.body_mass_kg = body_mass_kg;
  p.observer.wheel_mass_kg = corner.unsprung_mass_kg();
  p.observer.spring_npm = corner.spring_stiffness_npm();
  p.observer.tyre_npm = corner.tyre().stiffness_npm();
  p.observer.dt_s = p.dt_s;
  p.observer.force_intensity_n2ps = c.observer_force_intensity_n2ps();
  p.observer.road_velocity_intensity_m2ps = c.observer_road_velocity_intensity_m2ps();
  const auto& s = corner.sensors();
  // Noise plus quantisation (uniform: step^2 / 12).
  p.observer.deflection_noise_m =
      std::sqrt(std::pow(s.deflection().noise_std_m(), 2) + std::pow(s.deflection().resolution_m(), 2) / 12 + 1e-12);
  p.observer.body_accel_noise_mps2 = std::sqrt(std::pow(s.body_accel().noise_std_mps2(), 2) +
                                               std::pow(s.body_accel().resolution_mps2(), 2) / 12 + 1e-8);
  const auto& d = corner.damper_actuator();
  p.semi_active = d.kind() == config::DamperActuator::SEMI_ACTIVE;
  p.damper.damping_min_nspm = d.damping_min_nspm();
  p.damper.damping_max_nspm = d.damping_max_nspm();
  p.damper.min_deflection_velocity_mps = c.min_deflection_velocity_mps();
  p.valve_time_constant_s = d.time_constant_s();
  p.valve_dead_time_s = d.dead_time_s();
  p.active_fitted = corner.active_actuator().fitted();
  p.active_force_limit_n = corner.active_actuator().force_limit_n();
  p.spring_fitted = corner.variable_spring().fitted();
  p.spring.nominal_npm = corner.spring_stiffness_npm();
  p.spring.min_npm = corner.variable_spring().stiffness_min_npm();
  p.spring.max_npm = corner.variable_spring().stiffness_max_npm();
  return p;
}

}  // namespace suspension::control
