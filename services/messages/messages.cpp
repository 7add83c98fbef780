#include "messages/messages.h"

#include <cmath>
#include <limits>

namespace suspension::messages {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

FaultStatus to_status(diagnosis::FaultPhase phase) {
  switch (phase) {
    case diagnosis::FaultPhase::kConfirmed:
      return FAULT_CONFIRMED;
    case diagnosis::FaultPhase::kLatched:
      return FAULT_LATCHED;
    case diagnosis::FaultPhase::kHealed:
      return FAULT_HEALED;
    default:
      return FAULT_SUSPECTED;
  }
}

diagnosis::FaultPhase from_status(FaultStatus status) {
  switch (status) {
    case FAULT_CONFIRMED:
      return diagnosis::FaultPhase::kConfirmed;
    case FAULT_LATCHED:
      return diagnosis::FaultPhase::kLatched;
    case FAULT_HEALED:
      return diagnosis::FaultPhase::kHealed;
    default:
      return diagnosis::FaultPhase::kSuspected;
  }
}

ParameterEstimate parameter(double value, double std_dev, bool settled) {
  ParameterEstimate p;
  p.value(value);
  p.std_dev(std_dev);
  p.settled(settled);
  return p;
}

ActiveFault to_fault(const std::string& corner_id, const diagnosis::FaultEntry& f) {
  ActiveFault out;
  out.corner_id(corner_id);
  out.code(f.code);
  out.fault_type(static_cast<std::uint16_t>(f.type));
  out.fault_name(config::FaultType_Name(f.type));
  out.status(to_status(f.phase));
  out.severity(f.severity);
  out.first_seen_ns(to_ns(f.first_seen_s));
  out.confirmed_ns(f.confirmed_s > 0 ? to_ns(f.confirmed_s) : 0);
  out.last_change_ns(to_ns(f.last_change_s));
  return out;
}

ActuatorMode to_mode(corner::ActuatorMode mode) {
  switch (mode) {
    case corner::ActuatorMode::kFailSafe:
      return ACTUATOR_FAIL_SAFE;
    case corner::ActuatorMode::kPassive:
      return ACTUATOR_PASSIVE;
    default:
      return ACTUATOR_NORMAL;
  }
}

corner::ActuatorMode from_mode(ActuatorMode mode) {
  switch (mode) {
    case ACTUATOR_FAIL_SAFE:
      return corner::ActuatorMode::kFailSafe;
    case ACTUATOR_PASSIVE:
      return corner::ActuatorMode::kPassive;
    default:
      return corner::ActuatorMode::kNormal;
  }
}

}  // namespace

std::int64_t to_ns(double t_s) {
  return std::isfinite(t_s) ? std::llround(t_s * 1e9) : 0;
}

::suspension::Health to_wire(diagnosis::Health health) {
  switch (health) {
    case diagnosis::Health::kOk:
      return HEALTH_OK;
    case diagnosis::Health::kDegraded:
      return HEALTH_DEGRADED;
    case diagnosis::Health::kFailSafe:
      return HEALTH_FAIL_SAFE;
    case diagnosis::Health::kLost:
      return HEALTH_LOST;
  }
  return HEALTH_LOST;
}

diagnosis::Health from_wire(::suspension::Health health) {
  switch (health) {
    case HEALTH_OK:
      return diagnosis::Health::kOk;
    case HEALTH_DEGRADED:
      return diagnosis::Health::kDegraded;
    case HEALTH_FAIL_SAFE:
      return diagnosis::Health::kFailSafe;
    default:
      return diagnosis::Health::kLost;
  }
}

corner::SensorReading from_wire(const SensorSample& sample) {
  corner::SensorReading r;
  r.sequence_number = sample.sequence_number();
  r.sample_time_ns = sample.sample_time_ns();
  r.body_accel_mps2 = sample.body_accel_mps2();
  r.wheel_accel_mps2 = sample.wheel_accel_mps2();
  r.deflection_m = sample.deflection_m();
  r.validity = static_cast<std::uint16_t>(sample.validity() & 0x0F);
  return r;
}

SensorSample to_wire(const std::string& corner_id, const corner::SensorReading& reading) {
  SensorSample s;
  s.corner_id(corner_id);
  s.sequence_number(reading.sequence_number);
  s.sample_time_ns(reading.sample_time_ns);
  s.body_accel_mps2(reading.body_accel_mps2);
  s.wheel_accel_mps2(reading.wheel_accel_mps2);
  s.deflection_m(reading.deflection_m);
  s.validity(reading.validity);
  return s;
}

DamperCommand to_wire(const std::string& corner_id, std::uint64_t counter, const corner::ActuatorCommand& command) {
  DamperCommand c;
  c.corner_id(corner_id);
  c.counter(counter);
  c.answers_sequence(command.answers_sequence);
  c.answers_sample_time_ns(command.answers_sample_time_ns);
  c.mode(to_mode(command.mode));
  c.damping_demand_nspm(command.damping_demand_nspm);
  c.valve_current_a(command.valve_current_a);
  c.active_force_n(command.active_force_n);
  c.spring_stiffness_demand_npm(command.spring_stiffness_demand_npm);
  return c;
}

bool from_wire(const DamperCommand& command, corner::ActuatorCommand& out, std::string& why) {
  if (!std::isfinite(command.damping_demand_nspm()) || command.damping_demand_nspm() < 0) {
    why = "damping demand " + std::to_string(command.damping_demand_nspm()) + " N s/m is not a damping";
    return false;
  }
  if (std::isinf(command.valve_current_a())) {  // NaN: no current (the damping demand drives the valve)
    why = "valve current is infinite";
    return false;
  }
  // NaN: no such actuator fitted (corner_io.h); infinite is nobody's demand.
  if (std::isinf(command.active_force_n())) {
    why = "active force is infinite";
    return false;
  }
  const double spring = command.spring_stiffness_demand_npm();
  if (std::isinf(spring) || spring < 0) {
    why = "spring demand " + std::to_string(spring) + " N/m is not a stiffness";
    return false;
  }
  out.answers_sequence = command.answers_sequence();
  out.answers_sample_time_ns = command.answers_sample_time_ns();
  out.mode = from_mode(command.mode());
  out.damping_demand_nspm = command.damping_demand_nspm();
  out.valve_current_a = command.valve_current_a();
  out.active_force_n = command.active_force_n();
  out.spring_stiffness_demand_npm = command.spring_stiffness_demand_npm();
  return true;
}

SupervisorCommand to_wire(const std::string& corner_id, std::uint64_t counter, std::int64_t time_ns,
                          const supervisor::CornerDemandOut& demand, diagnosis::Health vehicle_health) {
  SupervisorCommand c;
  c.corner_id(corner_id);
  c.counter(counter);
  c.sample_time_ns(time_ns);
  c.force_demand_n(demand.force_demand_n);
  c.damping_demand_nspm(demand.damping_demand_nspm);
  c.vehicle_health(to_wire(vehicle_health));
  c.fail_safe(demand.fail_safe);
  return c;
}

bool from_wire(const SupervisorCommand& command, corner::SupervisorDemand& out, std::string& why) {
  if (!std::isfinite(command.force_demand_n())) {
    why = "force demand is not finite";
    return false;
  }
  const double floor = command.damping_demand_nspm();
  if (!std::isnan(floor) && (!std::isfinite(floor) || floor < 0)) {
    why = "damping floor " + std::to_string(floor) + " N s/m is not a damping";
    return false;
  }
  out.valid = true;
  out.force_demand_n = command.force_demand_n();
  out.damping_demand_nspm = floor;
  out.fail_safe = command.fail_safe();
  return true;
}

VehicleMotion to_wire(std::uint64_t counter, const interfaces::VehicleMotionIn& motion) {
  VehicleMotion m;
  m.counter(counter);
  m.sample_time_ns(motion.sample_time_ns);
  m.speed_mps(motion.speed_mps);
  m.longitudinal_accel_mps2(motion.longitudinal_accel_mps2);
  m.lateral_accel_mps2(motion.lateral_accel_mps2);
  m.yaw_rate_radps(motion.yaw_rate_radps);
  m.steering_angle_rad(motion.steering_angle_rad);
  m.brake_pressure_pa(motion.brake_pressure_pa);
  m.brake_active(motion.brake_active);
  return m;
}

bool from_wire(const VehicleMotion& motion, interfaces::VehicleMotionIn& out, std::string& why) {
  for (const double v : {motion.longitudinal_accel_mps2(), motion.lateral_accel_mps2()}) {
    // 30 m/s^2 is three times what a tyre can transmit.
    if (!std::isfinite(v) || std::abs(v) > 30) {
      why = "acceleration " + std::to_string(v) + " m/s^2 is not one a car has";
      return false;
    }
  }
  if (!std::isnan(motion.speed_mps()) && (!std::isfinite(motion.speed_mps()) || std::abs(motion.speed_mps()) > 150)) {
    why = "speed " + std::to_string(motion.speed_mps()) + " m/s is not one a car has";
    return false;
  }
  out.valid = true;
  out.sample_time_ns = motion.sample_time_ns();
  out.speed_mps = motion.speed_mps();
  out.longitudinal_accel_mps2 = motion.longitudinal_accel_mps2();
  out.lateral_accel_mps2 = motion.lateral_accel_mps2();
  out.yaw_rate_radps = motion.yaw_rate_radps();
  out.brake_active = motion.brake_active();
  // The steering and the brake only sharpen the feed-forward: a bad one is
  // dropped (NaN, said in why) and the accelerations are still taken.
  // About 1 rad is beyond any road wheel's lock; 40 MPa beyond any brake.
  out.steering_angle_rad = motion.steering_angle_rad();
  if (!std::isfinite(out.steering_angle_rad) || std::abs(out.steering_angle_rad) > 1.0) {
    why = "steering angle " + std::to_string(out.steering_angle_rad) + " rad is not one a road wheel has";
    out.steering_angle_rad = std::nan("");
  }
  out.brake_pressure_pa = motion.brake_pressure_pa();
  if (!std::isfinite(out.brake_pressure_pa) || out.brake_pressure_pa < 0 || out.brake_pressure_pa > 40e6) {
    why += std::string(why.empty() ? "" : "; ") + "brake pressure " + std::to_string(out.brake_pressure_pa) +
           " Pa is not one a brake has";
    out.brake_pressure_pa = std::nan("");
  }
  return true;
}

CornerState to_wire(const std::string& corner_id, std::uint64_t counter, const corner::CornerStateOut& s,
                    diagnosis::Health own_health) {
  CornerState out;
  out.corner_id(corner_id);
  out.counter(counter);
  out.sample_time_ns(s.sample_time_ns);
  out.deflection_m(s.deflection_m);
  out.deflection_velocity_mps(s.deflection_velocity_mps);
  out.body_velocity_mps(s.body_velocity_mps);
  out.body_accel_mps2(s.body_accel_mps2);
  out.body_mass_kg(parameter(s.body_mass_kg, s.body_mass_std_kg, s.body_mass_settled));
  out.spring_stiffness_npm(parameter(s.spring_stiffness_npm, kNan, false));
  out.damping_compression_nspm(parameter(s.damping_compression_nspm, kNan, s.damping_settled));
  out.damping_rebound_nspm(parameter(s.damping_rebound_nspm, kNan, s.damping_settled));
  out.friction_compression_n(parameter(s.friction_compression_n, kNan, s.damping_settled));
  out.friction_rebound_n(parameter(s.friction_rebound_n, kNan, s.damping_settled));
  out.information_condition(s.information_condition);
  out.excitation(static_cast<ExcitationStatus>(s.excitation));
  out.parity_residual(s.parity_residual_mps2);
  out.parity_residual_normalised(s.parity_residual_normalised);
  out.controller_mode(s.mode == corner::ActuatorMode::kFailSafe  ? CONTROLLER_FAIL_SAFE
                      : s.mode == corner::ActuatorMode::kPassive ? CONTROLLER_PASSIVE
                      : s.supervisor_lost                        ? CONTROLLER_LOCAL
                                                                 : CONTROLLER_NORMAL);
  out.damping_command_nspm(s.damping_command_nspm);
  out.rejected_samples(static_cast<std::uint32_t>(s.rejected_samples));
  out.rejected_commands(static_cast<std::uint32_t>(s.rejected_commands));
  out.invalid_samples(static_cast<std::uint32_t>(s.invalid_samples));
  out.answers_sequence(s.sequence);
  out.fault_counter(s.fault_counter);
  out.supervisor_lost(s.supervisor_lost);
  out.own_health(to_wire(own_health));
  return out;
}

corner::CornerStateOut from_wire(const CornerState& in) {
  corner::CornerStateOut s;
  s.sequence = in.answers_sequence();
  s.sample_time_ns = in.sample_time_ns();
  s.deflection_m = in.deflection_m();
  s.deflection_velocity_mps = in.deflection_velocity_mps();
  s.body_velocity_mps = in.body_velocity_mps();
  s.body_accel_mps2 = in.body_accel_mps2();
  s.body_mass_kg = in.body_mass_kg().value();
  s.body_mass_std_kg = in.body_mass_kg().std_dev();
  s.body_mass_settled = in.body_mass_kg().settled();
  s.spring_stiffness_npm = in.spring_stiffness_npm().value();
  s.damping_compression_nspm = in.damping_compression_nspm().value();
  s.damping_rebound_nspm = in.damping_rebound_nspm().value();
  s.damping_settled = in.damping_compression_nspm().settled();
  s.friction_compression_n = in.friction_compression_n().value();
  s.friction_rebound_n = in.friction_rebound_n().value();
  s.information_condition = in.information_condition();
  s.excitation = static_cast<int>(in.excitation());
  s.parity_residual_mps2 = in.parity_residual();
  s.parity_residual_normalised = in.parity_residual_normalised();
  s.mode = in.controller_mode() == CONTROLLER_FAIL_SAFE ? corner::ActuatorMode::kFailSafe
           : in.controller_mode() == CONTROLLER_PASSIVE ? corner::ActuatorMode::kPassive
                                                        : corner::ActuatorMode::kNormal;
  s.supervisor_lost = in.supervisor_lost();
  s.damping_command_nspm = in.damping_command_nspm();
  s.rejected_samples = in.rejected_samples();
  s.rejected_commands = in.rejected_commands();
  s.invalid_samples = in.invalid_samples();
  s.fault_counter = in.fault_counter();
  return s;
}

CornerFault to_wire(const std::string& corner_id, std::uint64_t counter, std::int64_t time_ns,
                    const diagnosis::CornerFaultReport& report) {
  CornerFault out;
  out.corner_id(corner_id);
  out.counter(counter);
  out.sample_time_ns(time_ns);
  out.health(to_wire(report.health));
  for (const auto& f : report.faults) {
    if (out.faults().size() >= 32) break;  // the topic's bound; 14 types per corner fit
    out.faults().push_back(to_fault(corner_id, f));
  }
  out.operation_cycle(report.operation_cycle);
  for (const auto& r : report.memory) {
    if (out.memory().size() >= 32) break;
    out.memory().push_back(to_wire(r));
  }
  return out;
}

StoredFault to_wire(const diagnosis::DtcRecord& r) {
  StoredFault out;
  out.code(r.code);
  out.fault_type(static_cast<std::uint16_t>(r.type));
  out.fault_name(config::FaultType_Name(r.type));
  out.status(r.status);
  out.occurrences(r.occurrences);
  out.first_cycle(r.first.cycle);
  out.first_ns(to_ns(r.first.time_s));
  out.last_cycle(r.last.cycle);
  out.last_ns(to_ns(r.last.time_s));
  out.passed_cycles(r.passed_cycles);
  FreezeFrame f;
  const auto& ff = r.freeze_frame;
  f.time_s(ff.time_s);
  f.deflection_m(ff.deflection_m);
  f.deflection_velocity_mps(ff.deflection_velocity_mps);
  f.body_accel_mps2(ff.body_accel_mps2);
  f.damping_command_nspm(ff.damping_command_nspm);
  f.vehicle_speed_mps(ff.vehicle_speed_mps);
  f.parity_residual_mps2(ff.parity_residual_mps2);
  f.body_mass_estimate_kg(ff.body_mass_estimate_kg);
  f.damping_estimate_nspm(ff.damping_estimate_nspm);
  f.spring_estimate_npm(ff.spring_estimate_npm);
  out.freeze_frame(f);
  return out;
}

bool from_wire(const StoredFault& in, diagnosis::DtcRecord& r, std::string& why) {
  if (!config::FaultType_IsValid(in.fault_type())) {
    why = "stored fault " + std::to_string(in.code()) + " has fault type " + std::to_string(in.fault_type()) +
          ", not one of suspension.config.FaultType";
    return false;
  }
  r.code = in.code();
  r.type = static_cast<config::FaultType>(in.fault_type());
  r.status = in.status();
  r.occurrences = in.occurrences();
  r.first = {in.first_cycle(), static_cast<double>(in.first_ns()) * 1e-9};
  r.last = {in.last_cycle(), static_cast<double>(in.last_ns()) * 1e-9};
  r.passed_cycles = in.passed_cycles();
  const auto& f = in.freeze_frame();
  auto& ff = r.freeze_frame;
  ff.time_s = f.time_s();
  ff.deflection_m = f.deflection_m();
  ff.deflection_velocity_mps = f.deflection_velocity_mps();
  ff.body_accel_mps2 = f.body_accel_mps2();
  ff.damping_command_nspm = f.damping_command_nspm();
  ff.vehicle_speed_mps = f.vehicle_speed_mps();
  ff.parity_residual_mps2 = f.parity_residual_mps2();
  ff.body_mass_estimate_kg = f.body_mass_estimate_kg();
  ff.damping_estimate_nspm = f.damping_estimate_nspm();
  ff.spring_estimate_npm = f.spring_estimate_npm();
  return true;
}

FaultClearRequest to_wire(const diagnosis::ClearRequest& r) {
  FaultClearRequest out;
  out.request_id(r.request_id);
  out.requester(r.requester.substr(0, 63));
  out.target(r.target.substr(0, 15));
  out.code(r.code);
  return out;
}

bool from_wire(const FaultClearRequest& in, diagnosis::ClearRequest& out, std::string& why) {
  out.request_id = in.request_id();
  out.requester = in.requester().to_string();
  out.target = in.target().to_string();
  out.code = in.code();
  if (out.requester.empty()) {
    why = "clear request " + std::to_string(out.request_id) + " names no requester";
    return false;
  }
  return true;
}

FaultClearReply to_wire(const diagnosis::ClearReply& r) {
  FaultClearReply out;
  out.request_id(r.request_id);
  out.requester(r.requester.substr(0, 63));
  out.responder(r.responder.substr(0, 15));
  out.cleared(r.result.cleared);
  for (const auto code : r.result.codes) {
    if (out.cleared_codes().size() >= 128) break;
    out.cleared_codes().push_back(code);
  }
  out.reason(r.result.reason.substr(0, 127));
  return out;
}

diagnosis::ClearReply from_wire(const FaultClearReply& in) {
  diagnosis::ClearReply r;
  r.request_id = in.request_id();
  r.requester = in.requester().to_string();
  r.responder = in.responder().to_string();
  r.result.cleared = in.cleared();
  r.result.codes.assign(in.cleared_codes().begin(), in.cleared_codes().end());
  r.result.reason = in.reason().to_string();
  return r;
}

diagnosis::FaultEntry from_wire(const ActiveFault& f) {
  diagnosis::FaultEntry e;
  e.type = config::FaultType_IsValid(f.fault_type()) ? static_cast<config::FaultType>(f.fault_type())
                                                     : config::UNKNOWN_FAULT;
  e.code = f.code();
  e.phase = from_status(f.status());
  e.severity = f.severity();
  e.first_seen_s = static_cast<double>(f.first_seen_ns()) * 1e-9;
  e.confirmed_s = static_cast<double>(f.confirmed_ns()) * 1e-9;
  e.last_change_s = static_cast<double>(f.last_change_ns()) * 1e-9;
  return e;
}

diagnosis::CornerFaultReport from_wire(const CornerFault& in) {
  diagnosis::CornerFaultReport r;
  r.health = from_wire(in.health());
  for (const auto& f : in.faults()) r.faults.push_back(from_wire(f));
  r.operation_cycle = in.operation_cycle();
  for (const auto& m : in.memory()) {
    diagnosis::DtcRecord record;
    std::string why;
    if (from_wire(m, record, why)) r.memory.push_back(record);
  }
  return r;
}

BodyMotion to_wire(std::uint64_t counter, std::int64_t time_ns, const supervisor::BodyMotionOut& b) {
  BodyMotion out;
  out.counter(counter);
  out.sample_time_ns(time_ns);
  out.heave_m(b.heave_m);
  out.heave_velocity_mps(b.heave_velocity_mps);
  out.heave_accel_mps2(b.heave_accel_mps2);
  out.pitch_rad(b.pitch_rad);
  out.pitch_rate_radps(b.pitch_rate_radps);
  out.roll_rad(b.roll_rad);
  out.roll_rate_radps(b.roll_rate_radps);
  out.accel_consistency_residual_mps2(b.accel_consistency_residual_mps2);
  return out;
}

VehicleFaultState to_wire(std::uint64_t counter, std::int64_t time_ns, const supervisor::VehicleHealthOut& health,
                          const std::vector<std::string>& corner_ids) {
  VehicleFaultState out;
  out.counter(counter);
  out.sample_time_ns(time_ns);
  out.health(to_wire(health.health));
  for (std::size_t i = 0; i < health.corners.size() && i < 16; ++i) {
    CornerStatus s;
    s.corner_id(corner_ids[i]);
    s.health(to_wire(health.corners[i].health));
    s.alive(health.corners[i].alive);
    s.active_faults(health.corners[i].active_faults);
    out.corners().push_back(s);
  }
  for (const auto& f : health.faults) {
    if (out.faults().size() >= 128) break;
    const std::string id = f.corner >= 0 ? corner_ids[static_cast<std::size_t>(f.corner)] : std::string();
    out.faults().push_back(to_fault(id, f.fault));
  }
  out.operation_cycle(health.operation_cycle);
  for (const auto& r : health.memory) {
    if (out.memory().size() >= 64) break;
    out.memory().push_back(to_wire(r));
  }
  return out;
}

}  // namespace suspension::messages
