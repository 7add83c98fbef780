#include "sim/simulation.h"

#include "config/vehicle_config.h"
#include "files/regular_file.h"
#include "supervisor/core/vehicle_parity.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>

namespace suspension::sim {
namespace {

// A passive run of the conflict sweep is the same vehicle with the
// controller replaced by the fixed setting.
config::VehicleConfig with_options(config::VehicleConfig vehicle, const SimOptions& options) {
  if (options.passive_damping_nspm) {
    vehicle.mutable_controller()->set_kind(config::ControllerConfig::PASSIVE);
    vehicle.mutable_controller()->set_passive_damping_nspm(*options.passive_damping_nspm);
    vehicle.mutable_supervisor()->set_coordination(false);
  }
  return vehicle;
}

}  // namespace

Simulation::Simulation(const config::VehicleConfig& vehicle_in, const config::Scenario& scenario, SimOptions options,
                       std::unique_ptr<ServiceLink> link)
    : vehicle_(with_options(vehicle_in, options)),
      scenario_(scenario),
      options_(std::move(options)),
      dt_s_(1.0 / vehicle_in.sample_rate_hz()),
      period_ns_(static_cast<std::int64_t>(std::llround(1e9 / vehicle_in.sample_rate_hz()))),
      total_samples_(static_cast<std::uint64_t>(std::llround(scenario.duration_s() * vehicle_in.sample_rate_hz()))),
      warmup_samples_(static_cast<std::uint64_t>(std::llround(scenario.warmup_s() * vehicle_in.sample_rate_hz()))),
      car_(full_car_params(vehicle_), 1.0 / vehicle_.sample_rate_hz(),
           static_cast<int>(scenario.integrator_substeps())),
      road_(scenario, vehicle_),
      drive_(drive_profile(scenario, vehicle_)),
      faults_(scenario, vehicle_),
      link_(std::move(link)),
      motion_every_(
          config::samples_per_period(vehicle_in.sample_rate_hz(), vehicle_in.dds().vehicle_motion_rate_hz())) {
  if (!link_) {
    auto in_process = std::make_unique<InProcessLink>(vehicle_);
    in_process_ = in_process.get();
    in_process->set_tap(options_.bus_tap);
    link_ = std::move(in_process);
  }
  if (!options_.restore_from_dir.empty() || !options_.save_to_dir.empty()) {
    if (in_process_ == nullptr) {
      throw std::invalid_argument(
          "restoring and saving the services' snapshots is for in-process runs "
          "(over DDS the services keep their own: --snapshot)");
    }
    if (!options_.restore_from_dir.empty()) restored_ = in_process_->restore(options_.restore_from_dir);
  }
  const auto n = static_cast<std::size_t>(vehicle_in.corner_size());
  for (int i = 0; i < vehicle_in.corner_size(); ++i) {
    const auto& c = vehicle_in.corner(i);
    tracks_.push_back(c.y_m() >= 0 ? dynamics::Track::kLeft : dynamics::Track::kRight);
    const auto sp = sensor_params(c);
    const auto base = static_cast<std::uint64_t>(i) * 3;
    sensors_.push_back(
        CornerSensors{dynamics::Sensor(sp.body_accel, dt_s_, dynamics::mix_seed(scenario.seed(), base)),
                      dynamics::Sensor(sp.wheel_accel, dt_s_, dynamics::mix_seed(scenario.seed(), base + 1)),
                      dynamics::Sensor(sp.deflection, dt_s_, dynamics::mix_seed(scenario.seed(), base + 2)), false});
    car_.damper(i).demand_damping(vehicle_.controller().passive_damping_nspm());
  }
  readings_.assign(n, corner::SensorReading{});
  slots_.assign(n, CommandSlot{});
  commands_.assign(n, corner::ActuatorCommand{});
  published_.assign(n, false);
  last_command_s_.assign(n, 0.0);
  corner_metrics_.assign(n, dynamics::CornerMetrics{});
  seen_confirmations_.assign(n, {});
  last_fault_reports_.assign(n, diagnosis::CornerFaultReport{});
  for (const auto& c : vehicle_.corner()) {
    const auto& d = c.damper_actuator();
    // The valve's bandwidth; an active actuator's where it is the one commanded.
    const double t = c.active_actuator().fitted() ? 1.0 / (2 * M_PI * c.active_actuator().bandwidth_hz())
                                                  : d.time_constant_s() + d.dead_time_s();
    command_stats_.emplace_back(d.damping_min_nspm(), d.damping_max_nspm(), t, dt_s_);
  }
  if (!options_.trace_path.empty()) {
    std::string why;
    if (!files::writable_output(options_.trace_path, why)) throw std::runtime_error("trace: " + why);
    trace_ = std::make_unique<std::ofstream>(options_.trace_path);
    if (!*trace_) throw std::runtime_error("cannot write trace '" + options_.trace_path + "'");
    write_trace_header();
  }
}

Simulation::~Simulation() = default;

const InProcessLink& Simulation::in_process() const {
  if (in_process_ == nullptr) throw std::logic_error("the services of this simulation are not in-process");
  return *in_process_;
}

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
  if (controller.kind() == config::ControllerConfig::LQ || controller.kind() == config::ControllerConfig::ADAPTIVE_LQ) {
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

}  // namespace

void Simulation::sample_sensors(std::int64_t time_ns) {
  for (std::size_t i = 0; i < sensors_.size(); ++i) {
    const auto& truth = car_.corner(static_cast<int>(i));
    auto& s = sensors_[i];
    corner::SensorReading& r = readings_[i];
    r.sequence_number = sample_ + 1;
    r.sample_time_ns = time_ns;
    r.body_accel_mps2 = s.body_accel.sample(truth.body_accel_mps2);
    r.wheel_accel_mps2 = s.wheel_accel.sample(truth.wheel_accel_mps2);
    r.deflection_m = s.deflection.sample(truth.deflection_m);
    r.validity = 0;
    if (std::isfinite(r.body_accel_mps2)) r.validity |= corner::kBodyAccelValid;
    if (std::isfinite(r.deflection_m)) r.validity |= corner::kDeflectionValid;
    if (s.wheel_accel.fitted()) r.validity |= corner::kWheelAccelFitted;
    if (std::isfinite(r.wheel_accel_mps2)) r.validity |= corner::kWheelAccelValid;
    published_[i] = !s.drop_samples;
  }
}

void Simulation::exchange(std::int64_t time_ns) {
  const double t = time_s();
  SampleExchange out;
  out.sample = sample_;
  out.time_ns = time_ns;
  out.readings = &readings_;
  out.published = &published_;
  if (sample_ % motion_every_ == 0) {
    // VehicleMotion from the other domains, at its own rate.
    const auto& drive = drive_.state();
    motion_.valid = true;
    motion_.sample_time_ns = time_ns;
    motion_.speed_mps = drive.speed_mps;
    motion_.longitudinal_accel_mps2 = drive.longitudinal_accel_mps2;
    motion_.lateral_accel_mps2 = drive.lateral_accel_mps2;
    motion_.yaw_rate_radps = drive.yaw_rate_radps;
    motion_.steering_angle_rad = drive.steering_angle_rad;
    motion_.brake_pressure_pa = drive.brake_pressure_pa;
    motion_.brake_active = drive.brake_pressure_pa > 0.0;
    out.motion = &motion_;
  }
  link_->exchange(out, slots_);
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    const int k = static_cast<int>(i);
    if (slots_[i].received) {
      commands_[i] = slots_[i].command;
      last_command_s_[i] = t;
      // The valve is driven by current where the corner sends one (Fig. 9),
      // by the damping demand otherwise.
      if (std::isfinite(commands_[i].valve_current_a)) {
        car_.damper(k).demand_current(commands_[i].valve_current_a);
      } else {
        car_.damper(k).demand_damping(commands_[i].damping_demand_nspm);
      }
      if (std::isfinite(commands_[i].active_force_n)) car_.active(k).demand_force(commands_[i].active_force_n);
      if (std::isfinite(commands_[i].spring_stiffness_demand_npm)) {
        car_.variable_spring(k).demand_stiffness(commands_[i].spring_stiffness_demand_npm);
      }
    } else {
      // No command for this sample: the actuator holds the last one, and
      // after its timeout goes to its own fail-safe.
      if (published_[i]) ++late_commands_;
      if (t - last_command_s_[i] > vehicle_.corner(k).damper_actuator().command_timeout_s()) {
        car_.damper(k).demand_damping(vehicle_.corner(k).damper_actuator().fail_safe_damping_nspm());
        car_.active(k).demand_force(0.0);
      }
    }
  }
}

void Simulation::watch_fault_reports() {
  link_->take_fault_reports(report_scratch_);
  for (auto& [corner, report] : report_scratch_) {
    const auto c = static_cast<std::size_t>(corner);
    for (const auto& f : report.faults) {
      if (f.confirmed_s <= 0) continue;
      auto& seen = seen_confirmations_[c];
      const auto it = seen.find(static_cast<int>(f.type));
      if (it != seen.end() && it->second == f.confirmed_s) continue;
      seen[static_cast<int>(f.type)] = f.confirmed_s;
      add_confirmation(corner, f.type, f.confirmed_s);
    }
    last_fault_reports_[c] = std::move(report);
  }
  // The supervisor's list: the corners' faults again (the same
  // confirmations, already counted) and its own vehicle-level verdicts,
  // listed again in every state while they hold, at the vehicle until it
  // can say which corner. Each (corner, type, time) counts once.
  link_->take_vehicle_faults(vehicle_fault_scratch_);
  for (const auto& f : vehicle_fault_scratch_) {
    if (f.fault.confirmed_s > 0) add_confirmation(f.corner, f.fault.type, f.fault.confirmed_s);
  }
}

void Simulation::add_confirmation(int corner, config::FaultType type, double at_s) {
  // Over DDS the supervisor's copy of a corner's fault may come before the
  // corner's own report: whichever comes first counts (times to the ns).
  // A vehicle-level confirmation listed again once the supervisor knows the
  // corner is the same one, now with its corner.
  for (auto& c : confirmations_) {
    if (c.type != type || std::abs(c.at_s - at_s) >= 1e-6) continue;
    if (c.corner == corner) return;
    if (c.corner < 0 && corner >= 0) {
      c.corner = corner;
      return;
    }
  }
  confirmations_.push_back({corner, type, at_s});
}

void Simulation::accumulate_metrics() {
  if (sample_ < warmup_samples_) return;
  double power = 0;
  for (std::size_t i = 0; i < corner_metrics_.size(); ++i) {
    const auto& c = car_.corner(static_cast<int>(i));
    corner_metrics_[i].add(c.body_accel_mps2, c.tyre_dynamic_n, car_.static_load_n(static_cast<int>(i)), c.deflection_m,
                           c.lifted, dt_s_);
    const auto& cc = vehicle_.corner(static_cast<int>(i));
    command_stats_[i].add(commands_[i].damping_demand_nspm, commands_[i].active_force_n,
                          commands_[i].spring_stiffness_demand_npm, c.damper_force_n * c.deflection_velocity_mps,
                          c.active_power_w, cc.active_actuator().force_limit_n(),
                          cc.variable_spring().stiffness_min_npm(), cc.variable_spring().stiffness_max_npm());
    power += c.active_power_w;
  }
  const auto& b = car_.body();
  vehicle_metrics_.add(b.roll_rad, b.pitch_rad, b.heave_accel_mps2, power, dt_s_);
}

bool Simulation::step() {
  if (sample_ >= total_samples_) return false;
  const std::int64_t time_ns = static_cast<std::int64_t>(sample_) * period_ns_;
  const double t = time_s();
  faults_.update(t, car_, sensors_);
  sample_sensors(time_ns);
  exchange(time_ns);
  watch_fault_reports();
  accumulate_metrics();
  if (trace_ && sample_ % static_cast<std::uint64_t>(std::max(1, options_.trace_every)) == 0) write_trace_row();

  // Advance the plant over [t, t + dt] with speed held over the sample,
  // and the manoeuvre's accelerations moving to the next sample's (what
  // VehicleMotion reports then).
  const double s0 = drive_.state().distance_m;
  const double v = drive_.state().speed_mps;
  drive_.step(dt_s_);
  const auto& next = drive_.state();
  const dynamics::BodyLoads loads{next.longitudinal_accel_mps2, next.lateral_accel_mps2};
  car_.step(
      [&](double tt, int i) {
        const double x = s0 + v * (tt - t) + vehicle_.corner(i).x_m();
        return road_.at(tracks_[static_cast<std::size_t>(i)], x, v, tt);
      },
      loads);
  check_finite();
  ++sample_;
  if (options_.progress && sample_ % static_cast<std::uint64_t>(vehicle_.sample_rate_hz()) == 0) {
    options_.progress(*this);
  }
  return true;
}

void Simulation::check_finite() const {
  // A plant that turned non-finite is no car any more: stop here, naming
  // where, rather than fill a report with NaN (issue 22). The corners'
  // truths cover every state of a corner; the body's angles cover the rest.
  const double t_next = static_cast<double>(sample_ + 1) * dt_s_;
  for (int i = 0; i < car_.corner_count(); ++i) {
    const auto& c = car_.corner(i);
    const std::pair<const char*, double> values[] = {
        {"body_m", c.body_m},
        {"body_velocity_mps", c.body_velocity_mps},
        {"body_accel_mps2", c.body_accel_mps2},
        {"wheel_m", c.wheel_m},
        {"wheel_velocity_mps", c.wheel_velocity_mps},
        {"deflection_m", c.deflection_m},
        {"tyre_dynamic_n", c.tyre_dynamic_n},
        {"damper_force_n", c.damper_force_n},
        {"active_force_n", c.active_force_n},
    };
    for (const auto& [name, value] : values) {
      if (!std::isfinite(value)) {
        throw NonFiniteState("corner " + vehicle_.corner(i).id() + ": " + name + " became " + std::to_string(value) +
                             " at " + std::to_string(t_next) + " s (sample " + std::to_string(sample_ + 1) + ")");
      }
    }
  }
  const auto& b = car_.body();
  for (const auto& [name, value] : {std::pair<const char*, double>{"roll_rad", b.roll_rad},
                                    {"pitch_rad", b.pitch_rad},
                                    {"heave_accel_mps2", b.heave_accel_mps2}}) {
    if (!std::isfinite(value)) {
      throw NonFiniteState(std::string("body: ") + name + " became " + std::to_string(value) + " at " +
                           std::to_string(t_next) + " s (sample " + std::to_string(sample_ + 1) + ")");
    }
  }
}

report::RunReport Simulation::run() {
  const auto start = std::chrono::steady_clock::now();
  const auto stopped = [this] { return options_.stop != nullptr && options_.stop->load(); };
  while (!stopped() && step()) {
  }
  interrupted_ = stopped() && time_s() < duration_s();
  // Stopped: out now, without waiting for the services' last words.
  if (!interrupted_) link_->finish();
  watch_fault_reports();
  wall_time_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (trace_) trace_->flush();
  if (!options_.save_to_dir.empty()) in_process_->save(options_.save_to_dir, time_s());
  return report();
}

report::RunReport Simulation::report() const {
  report::RunReport r;
  r.set_scenario(options_.scenario_name.empty() ? scenario_.name() : options_.scenario_name);
  r.set_config(options_.config_name);
  r.set_vehicle_name(vehicle_.name());
  r.set_seed(scenario_.seed());
  r.set_duration_s(time_s());
  if (interrupted_) r.set_interrupted(true);
  for (const auto& line : restored_) r.add_restored(line);
  r.set_samples(sample_);
  r.set_sample_rate_hz(vehicle_.sample_rate_hz());
  r.set_integrator_substeps(scenario_.integrator_substeps());
  const auto& cc = vehicle_.controller();
  r.set_controller(config::ControllerConfig::Kind_Name(cc.kind()));
  r.set_passive_damping_nspm(cc.passive_damping_nspm());
  fill_controller_settings(vehicle_, *r.mutable_controller_settings());
  fill_diagnosis_settings(vehicle_, *r.mutable_diagnosis_settings());
  double comfort_sq = 0, safety_sq = 0;
  std::uint64_t count = 0;
  const std::vector<double> sprung_masses = car_.static_sprung_masses_kg();
  for (std::size_t i = 0; i < corner_metrics_.size(); ++i) {
    const auto& m = corner_metrics_[i];
    auto* c = r.add_corners();
    c->set_id(vehicle_.corner(static_cast<int>(i)).id());
    c->set_comfort(m.comfort.rms());
    c->set_safety(m.safety.rms());
    c->set_travel_rms_m(m.travel.rms());
    c->set_travel_max_m(m.travel.max_abs());
    c->set_lift_off_s(m.lift_off_s);
    c->set_lift_off_events(m.lift_off_events);
    const corner::CornerCore* core = in_process_ != nullptr ? &in_process_->corner_core(static_cast<int>(i)) : nullptr;
    fill_parameters(link_->state(static_cast<int>(i)), core, car_, static_cast<int>(i), sprung_masses, *c);
    comfort_sq += m.comfort.sum_sq();
    safety_sq += m.safety.sum_sq();
    count += m.comfort.count();
    if (core == nullptr) continue;
    const auto& supervisor = in_process_->supervisor();
    const auto& ve = supervisor.vehicle_estimates();
    if (ve.updates > 0) {
      auto* v = c->mutable_vehicle_estimate();
      const auto& d = ve.corners[i];
      v->set_damping_compression_nspm(d.damping_compression_nspm);
      v->set_damping_rebound_nspm(d.damping_rebound_nspm);
      v->set_friction_compression_n(d.friction_compression_n);
      v->set_friction_rebound_n(d.friction_rebound_n);
      v->set_body_mass_kg(supervisor.corner_body_mass_kg(static_cast<int>(i)));
    }
    fill_control(core->controller(), command_stats_[i], *c->mutable_control());
    c->set_estimator_updates_share(
        sample_ > 0 ? static_cast<double>(core->estimator().estimates().updates) / static_cast<double>(sample_) : 0.0);
  }
  auto* v = r.mutable_vehicle();
  const double n = std::max<double>(1.0, static_cast<double>(count));
  v->set_comfort(std::sqrt(comfort_sq / n));
  v->set_safety(std::sqrt(safety_sq / n));
  v->set_roll_rms_rad(vehicle_metrics_.roll.rms());
  v->set_pitch_rms_rad(vehicle_metrics_.pitch.rms());
  v->set_roll_max_rad(vehicle_metrics_.roll.max_abs());
  v->set_pitch_max_rad(vehicle_metrics_.pitch.max_abs());
  v->set_heave_accel_rms_mps2(vehicle_metrics_.heave_accel.rms());
  v->set_actuator_energy_j(vehicle_metrics_.actuator_energy_j);
  v->set_actuator_peak_power_w(vehicle_metrics_.actuator_peak_power_w);
  if (in_process_ != nullptr && in_process_->supervisor().vehicle_estimates().updates > 0) {
    const auto& ve = in_process_->supervisor().vehicle_estimates();
    v->set_body_mass_estimate_kg(ve.body_mass_kg);
    v->set_pitch_inertia_estimate_kgm2(ve.pitch_inertia_kgm2);
    v->set_roll_inertia_estimate_kgm2(ve.roll_inertia_kgm2);
  }
  v->set_late_commands(late_commands_);
  v->set_body_mass_truth_kg(car_.total_mass_kg());
  v->set_pitch_inertia_truth_kgm2(car_.pitch_inertia_kgm2());
  v->set_roll_inertia_truth_kgm2(car_.roll_inertia_kgm2());
  fill_diagnosis(r);
  r.set_wall_time_s(wall_time_s_);
  if (wall_time_s_ > 0) r.set_real_time_factor(time_s() / wall_time_s_);
  return r;
}

namespace {

bool is_isolation(config::FaultType type) {
  return type != config::PARITY_RESIDUAL && type != config::SAMPLE_GAP && type != config::ACCEL_CONSISTENCY &&
         type != config::VEHICLE_PARITY;
}

bool is_accelerometer_fault(const std::string& type) {
  return type == "BODY_ACCEL_OFFSET" || type == "BODY_ACCEL_GAIN";
}

// What the vehicle-level force balance covers (its kinds, vehicle_parity.h).
bool is_force_balance_fault(const std::string& type) {
  for (int k = 0; k < supervisor::kParityKinds; ++k) {
    if (type == config::FaultType_Name(supervisor::fault_type(static_cast<supervisor::ParityKind>(k)))) return true;
  }
  return false;
}

// A vehicle-level detection before it can say which corner: of any fault
// of its kind wherever it is.
bool vehicle_level_detection(config::FaultType detected, const std::string& injected) {
  return (detected == config::ACCEL_CONSISTENCY && is_accelerometer_fault(injected)) ||
         ((detected == config::VEHICLE_PARITY || detected == config::UNKNOWN_FAULT) &&
          is_force_balance_fault(injected));
}

// A load is no fault: nothing the diagnosis says is explained by it.
bool is_fault(const std::string& injected) {
  return injected != "BODY_MASS_CHANGE";
}

}  // namespace

// The phase of a fault in the corner's newest report; a fault it no longer
// lists has healed.
std::string Simulation::final_phase(int corner, config::FaultType type) const {
  // The corner's own newest report and the supervisor's list (its own
  // verdicts, such as an accelerometer it isolated, and the corners' again):
  // the strongest phase any of them gives.
  auto rank = [](diagnosis::FaultPhase p) {
    switch (p) {
      case diagnosis::FaultPhase::kConfirmed:
        return 3;
      case diagnosis::FaultPhase::kLatched:
        return 2;
      case diagnosis::FaultPhase::kSuspected:
        return 1;
      default:
        return 0;
    }
  };
  auto phase = diagnosis::FaultPhase::kHealed;
  for (const auto& f : link_->vehicle_faults()) {
    if (f.corner == corner && f.fault.type == type && rank(f.fault.phase) > rank(phase)) phase = f.fault.phase;
  }
  for (const auto& f : last_fault_reports_[static_cast<std::size_t>(corner)].faults) {
    if (f.type == type && rank(f.phase) > rank(phase)) phase = f.phase;
  }
  return diagnosis::phase_name(phase);
}

void Simulation::fill_diagnosis(report::RunReport& r) const {
  // In time order (over DDS the two sources interleave as they arrive).
  auto confirmations = confirmations_;
  std::stable_sort(confirmations.begin(), confirmations.end(), [](const Confirmation& a, const Confirmation& b) {
    return a.at_s != b.at_s ? a.at_s < b.at_s : a.corner != b.corner ? a.corner < b.corner : a.type < b.type;
  });
  const auto injected = faults_.reports();
  auto corner_of = [&](const std::string& id) {
    for (int i = 0; i < vehicle_.corner_size(); ++i) {
      if (vehicle_.corner(i).id() == id) return i;
    }
    return -1;
  };
  for (const auto& f : injected) {
    auto* out = r.add_faults();
    *out = f;
    const int corner = corner_of(f.corner());
    for (const auto& c : confirmations) {
      if (c.at_s < f.injected_at_s()) continue;
      // The vehicle-level check detects an accelerometer fault wherever it
      // is, before it can say which corner (the corners' residuals isolate).
      const bool vehicle_level = vehicle_level_detection(c.type, f.type()) && (c.corner < 0 || c.corner == corner);
      if (c.corner != corner && !vehicle_level) continue;
      if (!out->has_detected_at_s()) {
        out->set_detected_at_s(c.at_s);
        out->set_detected_as(config::FaultType_Name(c.type));
      }
      if (!out->has_isolated_as() && is_isolation(c.type)) {
        out->set_isolated_as(config::FaultType_Name(c.type));
        out->set_isolated_at_s(c.at_s);
      }
    }
    if (out->has_isolated_as() && corner >= 0) {
      config::FaultType type = config::FAULT_NONE;
      config::FaultType_Parse(out->isolated_as(), &type);
      out->set_final_state(final_phase(corner, type));
    } else if (out->has_detected_at_s() && corner >= 0) {
      out->set_final_state(final_phase(corner, config::PARITY_RESIDUAL));
    }
  }
  auto corner_name = [&](int corner) { return corner < 0 ? std::string("vehicle") : vehicle_.corner(corner).id(); };
  for (const auto& c : confirmations) {
    auto* event = r.add_diagnosis_events();
    event->set_corner(corner_name(c.corner));
    event->set_type(config::FaultType_Name(c.type));
    event->set_at_s(c.at_s);
  }
  for (const auto& c : confirmations) {
    bool explained = false;
    for (const auto& f : injected) {
      if (f.injected_at_s() > c.at_s || !is_fault(f.type())) continue;
      if (corner_of(f.corner()) == c.corner) explained = true;
      if (c.corner < 0 && vehicle_level_detection(c.type, f.type())) explained = true;
    }
    if (explained) continue;
    auto* alarm = r.add_false_alarms();
    alarm->set_corner(corner_name(c.corner));
    alarm->set_type(config::FaultType_Name(c.type));
    alarm->set_at_s(c.at_s);
  }
}

void Simulation::write_trace_header() {
  auto& out = *trace_;
  out << "t_s,speed_mps,ax_mps2,ay_mps2,heave_m,pitch_rad,roll_rad";
  for (const auto& c : vehicle_.corner()) {
    const std::string& id = c.id();
    for (const char* name : {"road_m",
                             "body_m",
                             "wheel_m",
                             "deflection_m",
                             "body_accel_mps2",
                             "wheel_accel_mps2",
                             "tyre_dynamic_n",
                             "damper_force_n",
                             "damping_nspm",
                             "lifted",
                             "meas_body_accel_mps2",
                             "meas_wheel_accel_mps2",
                             "meas_deflection_m",
                             "cmd_damping_nspm",
                             "est_damping_compression_nspm",
                             "est_damping_rebound_nspm",
                             "est_body_mass_kg",
                             "est_excitation",
                             "body_velocity_mps",
                             "obs_body_velocity_mps",
                             "obs_deflection_velocity_mps",
                             "obs_tyre_deflection_m",
                             "obs_suspension_force_n",
                             "cmd_active_force_n",
                             "cmd_spring_stiffness_npm",
                             "ctl_fade",
                             "diag_residual_mps2",
                             "diag_mean_score",
                             "diag_variance_score",
                             "diag_isolated",
                             "diag_score_normalised"}) {
      out << ',' << id << '_' << name;
    }
  }
  out << '\n' << std::setprecision(9);
}

void Simulation::write_trace_row() {
  auto& out = *trace_;
  const auto& d = drive_.state();
  const auto& b = car_.body();
  out << time_s() << ',' << d.speed_mps << ',' << d.longitudinal_accel_mps2 << ',' << d.lateral_accel_mps2 << ','
      << b.heave_m << ',' << b.pitch_rad << ',' << b.roll_rad;
  for (std::size_t i = 0; i < readings_.size(); ++i) {
    const auto& c = car_.corner(static_cast<int>(i));
    const auto& r = readings_[i];
    out << ',' << c.road_m << ',' << c.body_m << ',' << c.wheel_m << ',' << c.deflection_m << ',' << c.body_accel_mps2
        << ',' << c.wheel_accel_mps2 << ',' << c.tyre_dynamic_n << ',' << c.damper_force_n << ',' << c.damping_nspm
        << ',' << (c.lifted ? 1 : 0) << ',' << r.body_accel_mps2 << ',' << r.wheel_accel_mps2 << ',' << r.deflection_m
        << ',' << commands_[i].damping_demand_nspm;
    if (in_process_ == nullptr) {
      // Over DDS the simulator sees the corner's states (the newest, at
      // corner_state_rate_hz), not its insides.
      const auto& state = link_->state(static_cast<int>(i));
      if (state) {
        out << ',' << state->damping_compression_nspm << ',' << state->damping_rebound_nspm << ','
            << state->body_mass_kg << ',' << state->excitation;
      } else {
        out << ",nan,nan,nan,nan";
      }
      out << ',' << c.body_velocity_mps << ",nan,nan,nan,nan," << commands_[i].active_force_n << ','
          << commands_[i].spring_stiffness_demand_npm << ",nan";
      if (state) {
        out << ',' << state->parity_residual_mps2 << ",nan,nan,nan," << state->parity_residual_normalised;
      } else {
        out << ",nan,nan,nan,nan,nan";
      }
      continue;
    }
    const auto& core = in_process_->corner_core(static_cast<int>(i));
    const auto& e = core.estimator().estimates();
    out << ',' << e.parameters.damping_compression_nspm << ',' << e.parameters.damping_rebound_nspm << ','
        << e.body_mass_fused_kg << ',' << static_cast<int>(e.excitation);
    const auto& o = core.controller().states();
    out << ',' << c.body_velocity_mps << ',' << o.body_velocity_mps << ',' << o.deflection_velocity_mps << ','
        << o.tyre_deflection_m << ',' << o.suspension_force_n << ',' << commands_[i].active_force_n << ','
        << commands_[i].spring_stiffness_demand_npm << ',' << core.controller().fade_estimator().fade();
    const auto& dg = core.diagnosis();
    const auto& ev = dg.evaluator();
    out << ',' << dg.residual() << ',' << ev.mean_score() << ',' << ev.variance_score() << ','
        << static_cast<int>(dg.isolated()) << ',' << std::max(ev.mean_score(), ev.variance_score()) / ev.threshold();
  }
  out << '\n';
}

}  // namespace suspension::sim
