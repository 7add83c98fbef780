#include "sim/simulation.h"

#include "config/vehicle_config.h"
#include "files/regular_file.h"
#include "sim/run_report.h"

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
      motion_every_(config::samples_per_period(vehicle_in.sample_rate_hz(), vehicle_in.dds().vehicle_motion_rate_hz())),
      tally_(static_cast<std::size_t>(vehicle_in.corner_size())) {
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
  for (const auto& c : vehicle_.corner()) {
    const auto& d = c.damper_actuator();
    // The valve's bandwidth; an active actuator's where it is the one commanded.
    const double t = c.active_actuator().fitted() ? 1.0 / (2 * M_PI * c.active_actuator().bandwidth_hz())
                                                  : d.time_constant_s() + d.dead_time_s();
    tally_.command_stats.emplace_back(d.damping_min_nspm(), d.damping_max_nspm(), t, dt_s_);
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
      if (published_[i]) ++tally_.late_commands;
      if (t - last_command_s_[i] > vehicle_.corner(k).damper_actuator().command_timeout_s()) {
        car_.damper(k).demand_damping(vehicle_.corner(k).damper_actuator().fail_safe_damping_nspm());
        car_.active(k).demand_force(0.0);
      }
    }
  }
}

void Simulation::accumulate_metrics() {
  if (sample_ < warmup_samples_) return;
  double power = 0;
  for (std::size_t i = 0; i < tally_.corner_metrics.size(); ++i) {
    const auto& c = car_.corner(static_cast<int>(i));
    tally_.corner_metrics[i].add(c.body_accel_mps2, c.tyre_dynamic_n, car_.static_load_n(static_cast<int>(i)),
                                 c.deflection_m, c.lifted, dt_s_);
    const auto& cc = vehicle_.corner(static_cast<int>(i));
    tally_.command_stats[i].add(commands_[i].damping_demand_nspm, commands_[i].active_force_n,
                                commands_[i].spring_stiffness_demand_npm, c.damper_force_n * c.deflection_velocity_mps,
                                c.active_power_w, cc.active_actuator().force_limit_n(),
                                cc.variable_spring().stiffness_min_npm(), cc.variable_spring().stiffness_max_npm());
    power += c.active_power_w;
  }
  const auto& b = car_.body();
  tally_.vehicle_metrics.add(b.roll_rad, b.pitch_rad, b.heave_accel_mps2, power, dt_s_);
}

bool Simulation::step() {
  if (sample_ >= total_samples_) return false;
  const std::int64_t time_ns = static_cast<std::int64_t>(sample_) * period_ns_;
  const double t = time_s();
  faults_.update(t, car_, sensors_);
  sample_sensors(time_ns);
  exchange(time_ns);
  tally_.faults.take(*link_);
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
  tally_.interrupted = stopped() && time_s() < duration_s();
  // Stopped: out now, without waiting for the services' last words.
  if (!tally_.interrupted) link_->finish();
  tally_.faults.take(*link_);
  tally_.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (trace_) trace_->flush();
  if (!options_.save_to_dir.empty()) in_process_->save(options_.save_to_dir, time_s());
  return report();
}

report::RunReport Simulation::report() const {
  return build_run_report(*this);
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
