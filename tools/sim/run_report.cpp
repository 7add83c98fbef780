#include "sim/run_report.h"

#include "sim/diagnosis_score.h"
#include "sim/simulation.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace suspension::sim {
namespace {

// The estimate as the corner states it (CornerState: the same over DDS and
// in-process), next to truth with the same keys (report.proto
// CornerParameters); the core's extras where it runs in-process.
void fill_parameters(const std::optional<corner::CornerStateOut>& state, const corner::CornerCore* core,
                     const dynamics::FullCar& car, int i, const std::vector<double>& sprung_masses,
                     report::CornerReport& out) {
  auto set_if = [](double value, auto setter) {
    if (std::isfinite(value)) setter(value);
  };
  auto* estimate = out.mutable_estimate();
  if (state) {
    set_if(state->damping_compression_nspm, [&](double v) { estimate->set_damping_compression_nspm(v); });
    set_if(state->damping_rebound_nspm, [&](double v) { estimate->set_damping_rebound_nspm(v); });
    set_if(state->body_mass_kg, [&](double v) { estimate->set_body_mass_kg(v); });
    set_if(state->friction_compression_n, [&](double v) { estimate->set_friction_compression_n(v); });
    set_if(state->friction_rebound_n, [&](double v) { estimate->set_friction_rebound_n(v); });
  }
  if (core != nullptr) {
    const auto& e = core->estimator().estimates();
    const auto& p = e.parameters;
    if (std::isfinite(p.segment_damping_nspm[0])) {
      for (double d : p.segment_damping_nspm) estimate->add_segment_damping_nspm(d);
    }
    auto* settled = out.mutable_settled_at();
    if (e.damping_settled) {
      settled->set_damping_compression_s(e.damping_compression_settled_at_s);
      settled->set_damping_rebound_s(e.damping_rebound_settled_at_s);
    }
    if (e.body_mass_settled) settled->set_body_mass_s(e.body_mass_settled_at_s);
  }

  // Truth: what the plant's damper is now (a semi-active valve is linear
  // in Ddot at its realised setting; a passive damper's linear terms).
  auto* truth = out.mutable_truth();
  const auto& damper = car.damper(i);
  const auto& dp = damper.params();
  const double scale = damper.damping_scale();
  if (dp.semi_active) {
    truth->set_damping_compression_nspm(scale * car.corner(i).damping_nspm);
    truth->set_damping_rebound_nspm(scale * car.corner(i).damping_nspm);
    truth->set_friction_compression_n(dp.friction_compression_n + damper.extra_friction_n());
    truth->set_friction_rebound_n(dp.friction_rebound_n + damper.extra_friction_n());
  } else {
    truth->set_damping_compression_nspm(scale * dp.passive.linear_compression_nspm);
    truth->set_damping_rebound_nspm(scale * dp.passive.linear_rebound_nspm);
    truth->set_friction_compression_n(dp.passive.friction_compression_n + damper.extra_friction_n());
    truth->set_friction_rebound_n(dp.passive.friction_rebound_n + damper.extra_friction_n());
  }
  truth->set_body_mass_kg(sprung_masses[static_cast<std::size_t>(i)]);
  truth->set_spring_stiffness_npm(car.corner(i).spring_stiffness_npm);
}

void fill_diagnosis_settings(const config::VehicleConfig& vehicle, report::DiagnosisSettings& out) {
  const auto& d = vehicle.diagnosis();
  out.set_enabled(d.enabled());
  out.set_learn_period_s(d.learn_period_s());
  out.set_threshold_sigma(d.threshold_sigma());
  out.set_confirm_time_s(d.confirm_time_s());
  out.set_heal_time_s(d.heal_time_s());
  out.set_stuck_samples(d.stuck_samples());
}

void fill_controller_settings(const config::VehicleConfig& vehicle, report::ControllerSettings& out) {
  const auto& c = vehicle.controller();
  out.set_kind(config::ControllerConfig::Kind_Name(c.kind()));
  out.set_passive_damping_nspm(c.passive_damping_nspm());
  using K = config::ControllerConfig;
  if (c.kind() == K::SKYHOOK || c.kind() == K::HYBRID) out.set_skyhook_damping_nspm(c.skyhook_damping_nspm());
  if (c.kind() == K::GROUNDHOOK || c.kind() == K::HYBRID) out.set_groundhook_damping_nspm(c.groundhook_damping_nspm());
  if (c.kind() == K::HYBRID) out.set_hybrid_sky_share(c.hybrid_sky_share());
  if (c.kind() == K::LQ || c.kind() == K::ADAPTIVE_LQ) {
    out.set_lq_weight_body_accel(c.lq_weight_body_accel());
    out.set_lq_weight_tyre_load(c.lq_weight_tyre_load());
    out.set_lq_weight_deflection(c.lq_weight_deflection());
    out.set_lq_weight_force(c.lq_weight_force());
  }
  const auto& first = vehicle.corner(0);
  const auto& d = first.damper_actuator();
  out.set_sum_time_constant_s(d.time_constant_s() + d.dead_time_s());
  out.set_damping_min_nspm(d.damping_min_nspm());
  out.set_damping_max_nspm(d.damping_max_nspm());
  std::string actuators = d.kind() == config::DamperActuator::SEMI_ACTIVE ? "semi-active damper" : "passive damper";
  if (first.variable_spring().fitted()) actuators += " + variable spring";
  if (first.active_actuator().fitted()) actuators += " + active actuator";
  out.set_actuators(actuators);
}

void fill_control(const control::CornerController& controller, const CommandStats& stats, report::CornerControl& out) {
  if (control::uses_lq(controller.kind())) {
    for (int k = 0; k < 4; ++k) out.add_lq_gain(controller.design().gain(0, k));
  }
  out.set_design_body_mass_kg(controller.adaptation().design_body_mass_kg);
  out.set_redesigns(static_cast<std::uint32_t>(controller.adaptation().redesigns));
  out.set_fade(controller.fade_estimator().fade());
  if (stats.samples() == 0) return;
  out.set_damping_command_min_nspm(stats.damping_min_nspm());
  out.set_damping_command_max_nspm(stats.damping_max_nspm());
  if (controller.params().active_fitted) {
    out.set_active_force_max_abs_n(stats.active_max_abs_n());
    out.set_actuator_power_mean_w(stats.active_power_mean_w());
    out.set_actuator_power_abs_mean_w(stats.active_power_abs_mean_w());
  }
  if (controller.params().spring_fitted) {
    out.set_spring_stiffness_min_npm(stats.spring_min_npm());
    out.set_spring_stiffness_max_npm(stats.spring_max_npm());
  }
  out.set_damping_reversal_rate_hz(stats.reversal_rate_hz());
  out.set_command_power_above_bandwidth(stats.power_above_bandwidth());
  out.set_limit_violations(static_cast<double>(stats.violations()));
  out.set_damper_power_mean_w(stats.damper_power_mean_w());
}

// The vehicle-level estimates of the in-process supervisor for corner i.
void fill_vehicle_estimate(const InProcessLink& in_process, std::size_t i, report::CornerReport& out) {
  const auto& supervisor = in_process.supervisor();
  const auto& ve = supervisor.vehicle_estimates();
  if (ve.updates == 0) return;
  auto* v = out.mutable_vehicle_estimate();
  const auto& d = ve.corners[i];
  v->set_damping_compression_nspm(d.damping_compression_nspm);
  v->set_damping_rebound_nspm(d.damping_rebound_nspm);
  v->set_friction_compression_n(d.friction_compression_n);
  v->set_friction_rebound_n(d.friction_rebound_n);
  v->set_body_mass_kg(supervisor.corner_body_mass_kg(static_cast<int>(i)));
}

// Each corner's ride, estimates beside truth, and (in-process) commands.
void fill_corners(const Simulation& sim, report::RunReport& r) {
  const auto& vehicle = sim.vehicle();
  const auto& tally = sim.tally();
  const InProcessLink* in_process = sim.in_process_services() ? &sim.in_process() : nullptr;
  const std::vector<double> sprung_masses = sim.car().static_sprung_masses_kg();
  for (std::size_t i = 0; i < tally.corner_metrics.size(); ++i) {
    const int k = static_cast<int>(i);
    const auto& m = tally.corner_metrics[i];
    auto* c = r.add_corners();
    c->set_id(vehicle.corner(k).id());
    c->set_comfort(m.comfort.rms());
    c->set_safety(m.safety.rms());
    c->set_travel_rms_m(m.travel.rms());
    c->set_travel_max_m(m.travel.max_abs());
    c->set_lift_off_s(m.lift_off_s);
    c->set_lift_off_events(m.lift_off_events);
    const corner::CornerCore* core = in_process != nullptr ? &in_process->corner_core(k) : nullptr;
    fill_parameters(sim.services().state(k), core, sim.car(), k, sprung_masses, *c);
    if (core == nullptr) continue;
    fill_vehicle_estimate(*in_process, i, *c);
    fill_control(core->controller(), tally.command_stats[i], *c->mutable_control());
    const double samples = static_cast<double>(sim.samples());
    c->set_estimator_updates_share(samples > 0 ? static_cast<double>(core->estimator().estimates().updates) / samples
                                               : 0.0);
  }
}

// The vehicle's ride (comfort and safety over all corners' samples), the
// rigid body's estimates beside truth.
void fill_vehicle(const Simulation& sim, report::VehicleReport& v) {
  const auto& tally = sim.tally();
  double comfort_sq = 0, safety_sq = 0;
  std::uint64_t count = 0;
  for (const auto& m : tally.corner_metrics) {
    comfort_sq += m.comfort.sum_sq();
    safety_sq += m.safety.sum_sq();
    count += m.comfort.count();
  }
  const double n = std::max<double>(1.0, static_cast<double>(count));
  v.set_comfort(std::sqrt(comfort_sq / n));
  v.set_safety(std::sqrt(safety_sq / n));
  const auto& metrics = tally.vehicle_metrics;
  v.set_roll_rms_rad(metrics.roll.rms());
  v.set_pitch_rms_rad(metrics.pitch.rms());
  v.set_roll_max_rad(metrics.roll.max_abs());
  v.set_pitch_max_rad(metrics.pitch.max_abs());
  v.set_heave_accel_rms_mps2(metrics.heave_accel.rms());
  v.set_actuator_energy_j(metrics.actuator_energy_j);
  v.set_actuator_peak_power_w(metrics.actuator_peak_power_w);
  if (sim.in_process_services() && sim.in_process().supervisor().vehicle_estimates().updates > 0) {
    const auto& ve = sim.in_process().supervisor().vehicle_estimates();
    v.set_body_mass_estimate_kg(ve.body_mass_kg);
    v.set_pitch_inertia_estimate_kgm2(ve.pitch_inertia_kgm2);
    v.set_roll_inertia_estimate_kgm2(ve.roll_inertia_kgm2);
  }
  v.set_late_commands(tally.late_commands);
  const auto& car = sim.car();
  v.set_body_mass_truth_kg(car.total_mass_kg());
  v.set_pitch_inertia_truth_kgm2(car.pitch_inertia_kgm2());
  v.set_roll_inertia_truth_kgm2(car.roll_inertia_kgm2());
}

}  // namespace

report::RunReport build_run_report(const Simulation& sim) {
  const auto& vehicle = sim.vehicle();
  const auto& scenario = sim.scenario();
  const auto& options = sim.options();
  const auto& tally = sim.tally();
  report::RunReport r;
  r.set_scenario(options.scenario_name.empty() ? scenario.name() : options.scenario_name);
  r.set_config(options.config_name);
  r.set_vehicle_name(vehicle.name());
  r.set_seed(scenario.seed());
  r.set_duration_s(sim.time_s());
  if (tally.interrupted) r.set_interrupted(true);
  for (const auto& line : sim.restored()) r.add_restored(line);
  r.set_samples(sim.samples());
  r.set_sample_rate_hz(vehicle.sample_rate_hz());
  r.set_integrator_substeps(scenario.integrator_substeps());
  const auto& cc = vehicle.controller();
  r.set_controller(config::ControllerConfig::Kind_Name(cc.kind()));
  r.set_passive_damping_nspm(cc.passive_damping_nspm());
  fill_controller_settings(vehicle, *r.mutable_controller_settings());
  fill_diagnosis_settings(vehicle, *r.mutable_diagnosis_settings());
  fill_corners(sim, r);
  fill_vehicle(sim, *r.mutable_vehicle());
  score_diagnosis(sim.fault_injector().injected(), tally.faults, sim.services().vehicle_faults(), vehicle, r);
  r.set_wall_time_s(tally.wall_time_s);
  if (tally.wall_time_s > 0) r.set_real_time_factor(sim.time_s() / tally.wall_time_s);
  return r;
}

}  // namespace suspension::sim
