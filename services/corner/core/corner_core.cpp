#include "corner/core/corner_core.h"

#include "control/controller_config.h"
#include "dynamics/vehicle_params.h"
#include "estimation/estimator_config.h"

#include "config/vehicle_config.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace suspension::corner {
namespace {

constexpr double kManoeuvreAccel = 0.5;  // m/s^2, longitudinal or lateral

// Both signals the corner's equations need, flagged valid and finite.
bool signals_valid(const SensorReading& reading) {
  return (reading.validity & kBodyAccelValid) != 0 && (reading.validity & kDeflectionValid) != 0 &&
         std::isfinite(reading.body_accel_mps2) && std::isfinite(reading.deflection_m);
}

dynamics::CurrentMap make_current_map(const config::DamperActuator& actuator) {
  std::vector<dynamics::CurrentMap::Point> points;
  for (const auto& p : actuator.current_map()) points.push_back({p.current_a(), p.damping_nspm()});
  return dynamics::CurrentMap(std::move(points), actuator.damping_min_nspm(), actuator.damping_max_nspm());
}

CornerCoreParams make_params(const config::VehicleConfig& vehicle, int corner_index) {
  const auto& corner = vehicle.corner(corner_index);
  CornerCoreParams p;
  p.passive_damping_nspm = vehicle.controller().passive_damping_nspm();
  p.fail_safe_damping_nspm = corner.damper_actuator().fail_safe_damping_nspm();
  p.damping_min_nspm = corner.damper_actuator().damping_min_nspm();
  p.damping_max_nspm = corner.damper_actuator().damping_max_nspm();
  p.active_fitted = corner.active_actuator().fitted();
  return p;
}

estimation::CornerEstimatorParams estimator_params(const config::VehicleConfig& vehicle, int corner_index) {
  estimation::CornerEstimatorParams p;
  p.settings = estimation::estimator_settings(vehicle.estimator());
  p.dt_s = 1.0 / vehicle.sample_rate_hz();
  p.spring_stiffness_npm = vehicle.corner(corner_index).spring_stiffness_npm();
  p.nominal_body_mass_kg = dynamics::corner_sprung_masses_kg(vehicle)[static_cast<std::size_t>(corner_index)];
  p.corner_id = vehicle.corner(corner_index).id();
  return p;
}

// The codes a corner's memory holds: what its diagnosis can confirm (the
// model-based findings only where corner_model_confirms lets them; else
// the supervisor's force balance confirms them and keeps them).
std::vector<diagnosis::FaultMemory::Supported> memory_codes(const config::VehicleConfig& vehicle, int corner_index) {
  std::vector<diagnosis::FaultMemory::Supported> codes;
  for (const auto type : diagnosis::CornerDiagnosis::kTypes) {
    const bool signal = type == config::SIGNAL_NAN || type == config::SIGNAL_RANGE || type == config::SIGNAL_RATE ||
                        type == config::SENSOR_STUCK || type == config::SAMPLE_GAP;
    if (!signal && !vehicle.diagnosis().corner_model_confirms()) continue;
    codes.push_back({diagnosis::fault_code(diagnosis::code_position(vehicle, corner_index), type), type,
                     diagnosis::severity_of(type) == diagnosis::Severity::kCritical});
  }
  return codes;
}

}  // namespace

CornerCore::CornerCore(const config::VehicleConfig& vehicle, int corner_index)
    : params_(make_params(vehicle, corner_index)),
      corner_index_(corner_index),
      code_position_(diagnosis::code_position(vehicle, corner_index)),
      state_every_(config::samples_per_period(vehicle.sample_rate_hz(), vehicle.dds().corner_state_rate_hz())),
      current_map_(make_current_map(vehicle.corner(corner_index).damper_actuator())),
      estimator_(estimator_params(vehicle, corner_index)),
      controller_(control::corner_controller_params(
          vehicle, corner_index, dynamics::corner_sprung_masses_kg(vehicle)[static_cast<std::size_t>(corner_index)])),
      diagnosis_(diagnosis::corner_diagnosis_params(
          vehicle, corner_index, dynamics::corner_sprung_masses_kg(vehicle)[static_cast<std::size_t>(corner_index)])),
      memory_(diagnosis::fault_memory_params(vehicle.diagnosis()), memory_codes(vehicle, corner_index)),
      diagnosis_enabled_(vehicle.diagnosis().enabled()) {}

bool CornerCore::record_faults(const SensorReading& reading, double vehicle_speed_mps, double t_s) {
  if (!memory_.cycle_open()) memory_.begin_cycle();
  const auto& e = estimator_.estimates();
  diagnosis::FreezeFrame frame;
  frame.deflection_m = reading.deflection_m;
  frame.deflection_velocity_mps = e.deflection_velocity_mps;
  frame.body_accel_mps2 = reading.body_accel_mps2;
  frame.damping_command_nspm = last_command_.damping_demand_nspm;
  frame.vehicle_speed_mps = vehicle_speed_mps;
  frame.parity_residual_mps2 = diagnosis_.residual();
  frame.body_mass_estimate_kg = e.body_mass_fused_kg;
  if (e.updates > 0) {
    frame.damping_estimate_nspm = e.parameters.damping_compression_nspm;
    frame.spring_estimate_npm = e.parameters.spring_stiffness_npm;
  }
  bool changed = false;
  for (const auto& r : memory_.records()) {
    const diagnosis::FaultState& f = diagnosis_.fault(r.type);
    const auto result = f.active()                                       ? diagnosis::TestResult::kFailed
                        : f.phase() == diagnosis::FaultPhase::kSuspected ? diagnosis::TestResult::kSymptom
                        : diagnosis_.tested(r.type)                      ? diagnosis::TestResult::kClean
                                                                         : diagnosis::TestResult::kNotRun;
    changed |= memory_.report(r.code, result, t_s, frame);
  }
  return changed;
}

diagnosis::ClearResult CornerCore::clear_fault_memory(std::uint32_t code) {
  diagnosis::ClearResult result = memory_.clear(code);
  ++fault_counter_;
  return result;
}

ActuatorCommand CornerCore::damping_command(const SensorReading& reading, ActuatorMode mode,
                                            double damping_nspm) const {
  ActuatorCommand command;
  command.answers_sequence = reading.sequence_number;
  command.answers_sample_time_ns = reading.sample_time_ns;
  command.mode = mode;
  command.damping_demand_nspm = std::clamp(damping_nspm, params_.damping_min_nspm, params_.damping_max_nspm);
  command.valve_current_a = current_map_.current_for_damping(command.damping_demand_nspm);
  command.active_force_n = params_.active_fitted ? 0.0 : std::numeric_limits<double>::quiet_NaN();
  return command;
}

ActuatorCommand CornerCore::step(const SensorReading& reading, const SupervisorDemand& demand,
                                 const VehicleContext& vehicle) {
  const double vehicle_speed_mps = vehicle.speed_mps;
  faults_changed_ = false;
  const diagnosis::SampleOrder order = timing_.check(reading.sequence_number);
  if (order == diagnosis::SampleOrder::kRepeated || order == diagnosis::SampleOrder::kOld) {
    // Refused: the command already sent stands (it answers the newest sample).
    ++rejected_samples_;
    return last_command_;
  }
  const double t_s = static_cast<double>(reading.sample_time_ns) * 1e-9;
  if (diagnosis_enabled_) {
    diagnosis::DiagnosisInputs d;
    d.deflection_m = reading.deflection_m;
    d.body_accel_mps2 = reading.body_accel_mps2;
    d.deflection_valid = (reading.validity & kDeflectionValid) != 0;
    d.body_accel_valid = (reading.validity & kBodyAccelValid) != 0;
    d.sample_gap = order == diagnosis::SampleOrder::kGap;
    d.damping_nspm = controller_.fade_estimator().predicted_damping_nspm();
    d.excited = estimator_.estimates().excited;
    d.static_body_mass_kg = estimator_.estimates().body_mass_static_kg;
    // A manoeuvre, and 2.5 s after it (five of the variance test's time
    // constants): its load transfer is not in (6.3).
    if (std::abs(vehicle.longitudinal_accel_mps2) > kManoeuvreAccel ||
        std::abs(vehicle.lateral_accel_mps2) > kManoeuvreAccel) {
      manoeuvre_until_s_ = t_s + 2.5;
    }
    d.manoeuvre = t_s < manoeuvre_until_s_;
    faults_changed_ = diagnosis_.update(d, t_s);
  }
  const bool was_fail_safe = own_fail_safe_;
  supervisor_lost_ = !demand.valid;
  last_reading_ = reading;
  last_command_ = decide(reading, demand, vehicle_speed_mps);
  // The corner's own reasons for fail-safe (not the supervisor's order,
  // which would otherwise feed back through the corner's health): invalid
  // signals or a confirmed fault asking for it. A change is a change of
  // the corner's health verdict.
  own_fail_safe_ = !signals_valid(reading) || (diagnosis_enabled_ && diagnosis_.fail_safe());
  if (own_fail_safe_ != was_fail_safe) faults_changed_ = true;
  if (diagnosis_enabled_ && record_faults(reading, vehicle_speed_mps, t_s)) faults_changed_ = true;
  if (faults_changed_) ++fault_counter_;
  return last_command_;
}

ActuatorCommand CornerCore::decide(const SensorReading& reading, const SupervisorDemand& demand,
                                   double vehicle_speed_mps) {
  const bool valid = signals_valid(reading);
  if (valid) {
    const double wheel = (reading.validity & kWheelAccelValid) != 0 ? reading.wheel_accel_mps2
                                                                    : std::numeric_limits<double>::quiet_NaN();
    // (4.1) holds for a fixed damper: while the controller moves the valve
    // the dynamic estimator would fit an average, so it waits, and the body
    // mass comes from the static source alone (the controller's
    // adaptation uses it).
    const bool damping_varies = controller_.kind() != control::ControllerKind::kPassive ||
                                (demand.valid && std::isfinite(demand.damping_demand_nspm));
    // A suspected fault must not teach the estimator.
    const bool suspect = diagnosis_.fault(config::PARITY_RESIDUAL).phase() != diagnosis::FaultPhase::kNone &&
                         diagnosis_.fault(config::PARITY_RESIDUAL).phase() != diagnosis::FaultPhase::kHealed;
    estimator_.step(reading.body_accel_mps2, wheel, reading.deflection_m, vehicle_speed_mps,
                    static_cast<double>(reading.sample_time_ns) * 1e-9, damping_varies || suspect);
  }
  if (!valid) {
    ++invalid_samples_;
    return damping_command(reading, ActuatorMode::kFailSafe, params_.fail_safe_damping_nspm);
  }
  control::ControlInputs in;
  in.deflection_m = reading.deflection_m;
  in.body_accel_mps2 = reading.body_accel_mps2;
  in.body_mass_estimate_kg = estimator_.estimates().body_mass_fused_kg;
  if (demand.valid) {
    in.supervisor_force_n = std::isfinite(demand.force_demand_n) ? demand.force_demand_n : 0.0;
    in.supervisor_damping_nspm = demand.damping_demand_nspm;
    in.fail_safe = demand.fail_safe;
  }
  // A confirmed sensor fault: the corner's own signals cannot be trusted.
  if (diagnosis_enabled_ && diagnosis_.fail_safe()) in.fail_safe = true;
  in.fail_safe_damping_nspm = params_.fail_safe_damping_nspm;
  const control::ControlOutputs out = controller_.step(in, static_cast<double>(reading.sample_time_ns) * 1e-9);
  const bool passive = controller_.kind() == control::ControllerKind::kPassive;
  ActuatorCommand command = damping_command(reading,
                                            in.fail_safe ? ActuatorMode::kFailSafe
                                            : passive    ? ActuatorMode::kPassive
                                                         : ActuatorMode::kNormal,
                                            out.damping_nspm);
  if (params_.active_fitted) command.active_force_n = out.active_force_n;
  command.spring_stiffness_demand_npm = out.spring_stiffness_npm;
  return command;
}

}  // namespace suspension::corner

namespace suspension::corner {

CornerStateOut CornerCore::state() const {
  const auto& e = estimator_.estimates();
  const auto& p = e.parameters;
  CornerStateOut s;
  s.sequence = last_reading_.sequence_number;
  s.sample_time_ns = last_reading_.sample_time_ns;
  s.deflection_m = e.deflection_m;
  s.deflection_velocity_mps = e.deflection_velocity_mps;
  s.body_velocity_mps = e.body_velocity_mps;
  s.body_accel_mps2 = e.body_accel_mps2;
  s.body_mass_kg = e.body_mass_fused_kg;
  s.body_mass_std_kg = e.body_mass_std_kg;
  s.body_mass_settled = e.body_mass_settled;
  s.spring_stiffness_npm = p.spring_stiffness_npm;
  // The dynamic estimate exists once it has been updated (under a moving
  // valve it waits: corner_core decide()); before that it is unknown.
  const double unknown = std::numeric_limits<double>::quiet_NaN();
  const bool estimated = e.updates > 0;
  s.damping_compression_nspm = estimated ? p.damping_compression_nspm : unknown;
  s.damping_rebound_nspm = estimated ? p.damping_rebound_nspm : unknown;
  s.damping_settled = e.damping_settled;
  s.friction_compression_n = estimated ? p.friction_compression_n : unknown;
  s.friction_rebound_n = estimated ? p.friction_rebound_n : unknown;
  s.information_condition = estimator_.estimator().condition();
  s.excitation = static_cast<int>(e.excitation);
  s.parity_residual_mps2 = diagnosis_.residual();
  const auto& ev = diagnosis_.evaluator();
  s.parity_residual_normalised = std::max(ev.mean_score(), ev.variance_score()) / ev.threshold();
  s.mode = last_command_.mode;
  s.supervisor_lost = supervisor_lost_;
  s.damping_command_nspm = last_command_.damping_demand_nspm;
  s.rejected_samples = rejected_samples_;
  s.invalid_samples = invalid_samples_;
  s.fault_counter = fault_counter_;
  return s;
}

diagnosis::CornerFaultReport CornerCore::fault_report() const {
  auto report = diagnosis::fault_report(diagnosis_.faults(), code_position_, own_fail_safe_);
  report.operation_cycle = memory_.cycle();
  report.memory = diagnosis::stored_records(memory_);
  return report;
}

}  // namespace suspension::corner
