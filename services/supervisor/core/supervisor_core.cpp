#include "supervisor/core/supervisor_core.h"

#include "config/vehicle_config.h"
#include "dynamics/vehicle_params.h"
#include "estimation/estimator_config.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace suspension::supervisor {
namespace {

constexpr double kGravity = 9.81;

estimation::VehicleEstimatorParams vehicle_estimator_params(const config::VehicleConfig& vehicle) {
  estimation::VehicleEstimatorParams p;
  for (const auto& c : vehicle.corner()) p.corners.push_back({c.x_m(), c.y_m(), c.spring_stiffness_npm()});
  for (const auto& bar : vehicle.anti_roll_bar()) {
    p.bars.push_back({*config::corner_index(vehicle, bar.left_corner()),
                      *config::corner_index(vehicle, bar.right_corner()), bar.stiffness_npm()});
  }
  const auto& e = vehicle.estimator();
  p.cog_height_m = vehicle.body().cog_height_m();
  p.dt_s = 1.0 / vehicle.sample_rate_hz();
  p.derivative_cutoff_hz = e.derivative_cutoff_hz();
  p.filter_cutoff_hz = e.filter_cutoff_hz();
  p.stick_velocity_mps = e.stick_velocity_mps();
  p.stick_hold_s = e.stick_hold_s();
  p.min_speed_mps = e.min_speed_mps();
  p.standstill = estimation::standstill_excitation_params(estimation::estimator_settings(e));
  p.forgetting = e.vehicle_forgetting_factor();
  return p;
}

std::vector<control::CornerPosition> positions(const config::VehicleConfig& vehicle) {
  std::vector<control::CornerPosition> out;
  for (const auto& c : vehicle.corner()) out.push_back({c.x_m(), c.y_m()});
  return out;
}

bool same_status(const VehicleHealthOut& a, const VehicleHealthOut& b) {
  if (a.health != b.health || a.corners.size() != b.corners.size() || a.faults.size() != b.faults.size()) return false;
  for (std::size_t i = 0; i < a.corners.size(); ++i) {
    const auto &x = a.corners[i], &y = b.corners[i];
    if (x.health != y.health || x.alive != y.alive || x.active_faults != y.active_faults) return false;
  }
  for (std::size_t i = 0; i < a.faults.size(); ++i) {
    const auto &x = a.faults[i], &y = b.faults[i];
    if (x.corner != y.corner || x.fault.type != y.fault.type || x.fault.phase != y.fault.phase) return false;
  }
  return true;
}

ManoeuvrePreviewParams preview_params(const config::VehicleConfig& vehicle) {
  ManoeuvrePreviewParams p;
  p.preview_s = vehicle.supervisor().feedforward_preview_s();
  p.wheelbase_m = config::wheelbase_m(vehicle);
  p.lateral_time_constant_s = vehicle.handling().lateral_response_time_constant_s();
  p.longitudinal_time_constant_s = vehicle.handling().longitudinal_response_time_constant_s();
  p.deceleration_per_brake_pressure_mps2ppa = config::brake_deceleration_mps2ppa(vehicle);
  return p;
}

AccelConsistencyParams consistency_params(const config::VehicleConfig& vehicle, const control::BodyModes& modes) {
  AccelConsistencyParams p;
  p.enabled = vehicle.diagnosis().enabled();
  p.dt_s = 1.0 / vehicle.sample_rate_hz();
  p.time_constant_s = vehicle.supervisor().accel_consistency_time_constant_s();
  p.floor_mps2 = vehicle.supervisor().accel_consistency_threshold_mps2();
  p.max_threshold_mps2 = vehicle.supervisor().accel_consistency_max_threshold_mps2();
  for (int i = 0; i < modes.corner_count(); ++i) p.redundant_share.push_back(modes.redundant_share(i));
  p.learn_period_s = vehicle.diagnosis().learn_period_s();
  p.threshold_sigma = vehicle.diagnosis().threshold_sigma();
  p.confirm_time_s = vehicle.diagnosis().confirm_time_s();
  p.heal_time_s = vehicle.diagnosis().heal_time_s();
  return p;
}

// The codes the supervisor's own checks confirm: per corner, the
// accelerometer check and what it isolates, the force balance and what it
// isolates; for the vehicle (no corner), the two checks before isolation
// and what the force balance could not explain. A corner not heard is not
// stored: the supervisor cannot tell a lost corner from a vehicle that is
// being switched off (that needs the vehicle's operation-cycle signal).
std::vector<diagnosis::FaultMemory::Supported> memory_codes(const config::VehicleConfig& vehicle) {
  const int corner_count = vehicle.corner_size();
  const auto positions = diagnosis::code_positions(vehicle);
  std::vector<diagnosis::FaultMemory::Supported> codes;
  auto add = [&](int corner, config::FaultType type) {
    const int position = corner < 0 ? -1 : positions[static_cast<std::size_t>(corner)];
    codes.push_back(
        {diagnosis::fault_code(position, type), type, diagnosis::severity_of(type) == diagnosis::Severity::kCritical});
  };
  for (const auto type : {config::ACCEL_CONSISTENCY, config::VEHICLE_PARITY, config::UNKNOWN_FAULT}) add(-1, type);
  for (int i = 0; i < corner_count; ++i) {
    for (const auto type : {config::ACCEL_CONSISTENCY, config::BODY_ACCEL_OFFSET, config::BODY_ACCEL_GAIN,
                            config::VEHICLE_PARITY, config::DEFLECTION_OFFSET, config::DEFLECTION_GAIN,
                            config::DAMPING_CHANGE, config::FRICTION_INCREASE, config::SPRING_STIFFNESS_CHANGE}) {
      add(i, type);
    }
  }
  return codes;
}

}  // namespace

VehicleParityParams vehicle_parity_params(const config::VehicleConfig& vehicle) {
  VehicleParityParams p;
  p.model = vehicle_estimator_params(vehicle);
  // The force balance models semi-active dampers and fixed springs; an
  // active actuator's or a variable spring's force it does not know.
  p.enabled = vehicle.diagnosis().enabled() && vehicle.corner_size() >= 3;
  p.corner_sensor_bandwidth_hz = std::numeric_limits<double>::infinity();
  for (const auto& c : vehicle.corner()) {
    const auto& a = c.damper_actuator();
    if (a.kind() != config::DamperActuator::SEMI_ACTIVE || c.active_actuator().fitted() ||
        c.variable_spring().fitted()) {
      p.enabled = false;
    }
    p.valves.push_back({a.damping_min_nspm(), a.damping_max_nspm(), a.time_constant_s(), a.dead_time_s(),
                        vehicle.controller().passive_damping_nspm(), a.command_timeout_s(),
                        a.fail_safe_damping_nspm()});
    p.nominal_friction_n.push_back(0.5 * (c.damper().friction_compression_n() + c.damper().friction_rebound_n()));
    p.tyre_stiffness_npm.push_back(c.tyre().stiffness_npm());
    p.corner_sensor_bandwidth_hz = std::min({p.corner_sensor_bandwidth_hz, c.sensors().body_accel().bandwidth_hz(),
                                             c.sensors().deflection().bandwidth_hz()});
  }
  p.nominal_body_mass_kg = vehicle.body().mass_kg();
  const auto& tolerance = vehicle.diagnosis().tolerance();
  p.min_damping_change = tolerance.damping();
  p.min_friction_n = tolerance.friction_n();
  p.min_spring_change = tolerance.spring();
  p.learn_period_s = vehicle.diagnosis().force_balance_learn_period_s();
  p.refine_period_s = vehicle.diagnosis().learn_period_s();
  p.heal_time_s = vehicle.diagnosis().heal_time_s();
  return p;
}

SupervisorCore::SupervisorCore(const config::VehicleConfig& vehicle)
    : config_(vehicle.supervisor()),
      period_s_(1.0 / vehicle.dds().supervisor_rate_hz()),
      dt_s_(1.0 / vehicle.sample_rate_hz()),
      body_mass_kg_(vehicle.body().mass_kg()),
      cog_height_m_(vehicle.body().cog_height_m()),
      corners_(static_cast<std::size_t>(vehicle.corner_size())),
      code_positions_(diagnosis::code_positions(vehicle)),
      sensor_modes_(positions(vehicle)),
      redundancy_modes_(positions(vehicle)),
      actuator_modes_(positions(vehicle)),
      velocity_leak_(std::exp(-dt_s_ / vehicle.supervisor().modal_velocity_time_constant_s())),
      consistency_(consistency_params(vehicle, redundancy_modes_), vehicle.corner_size()),  // declared after it
      parity_(vehicle_parity_params(vehicle)),
      memory_(diagnosis::fault_memory_params(vehicle.diagnosis()), memory_codes(vehicle)),
      last_accel_mps2_(static_cast<std::size_t>(vehicle.corner_size()), std::nan("")),
      last_deflection_m_(static_cast<std::size_t>(vehicle.corner_size()), std::nan("")),
      held_accel_mps2_(static_cast<std::size_t>(vehicle.corner_size()), std::nan("")),
      held_deflection_m_(static_cast<std::size_t>(vehicle.corner_size()), std::nan("")),
      held_run_(static_cast<std::size_t>(vehicle.corner_size()), 0),
      filled_accel_mps2_(static_cast<std::size_t>(vehicle.corner_size())),
      filled_deflection_m_(static_cast<std::size_t>(vehicle.corner_size())),
      damping_demand_nspm_(static_cast<std::size_t>(vehicle.corner_size()), std::nan("")),
      preview_(preview_params(vehicle)),
      demands_(static_cast<std::size_t>(vehicle.corner_size())),
      scratch_accel_(static_cast<std::size_t>(vehicle.corner_size())),
      scratch_forces_(static_cast<std::size_t>(vehicle.corner_size())),
      redundant_scratch_(static_cast<std::size_t>(vehicle.corner_size())),
      usable_(static_cast<std::size_t>(vehicle.corner_size()), true),
      vehicle_estimator_(vehicle_estimator_params(vehicle)),
      nominal_corner_masses_kg_(dynamics::corner_sprung_masses_kg(vehicle)),
      static_alpha_(1.0 -
                    std::exp(-1.0 / (vehicle.sample_rate_hz() * vehicle.estimator().static_mass_time_constant_s()))),
      mean_deflection_m_(static_cast<std::size_t>(vehicle.corner_size()), 0.0) {
  for (int i = 0; i < vehicle.corner_size(); ++i) {
    const auto& c = vehicle.corner(i);
    corner_ids_.push_back(c.id());
    auto& slot = corners_[static_cast<std::size_t>(i)];
    slot.force_limit_n =
        c.active_actuator().fitted() ? c.active_actuator().force_limit_n() : config_.semi_active_force_limit_n();
    slot.fail_safe_damping_nspm = c.damper_actuator().fail_safe_damping_nspm();
    slot.pending.reserve(4);
  }
  for (const auto& bar : vehicle.anti_roll_bar()) {
    const int l = *config::corner_index(vehicle, bar.left_corner());
    const int r = *config::corner_index(vehicle, bar.right_corner());
    corners_[static_cast<std::size_t>(l)].partner = r;
    corners_[static_cast<std::size_t>(r)].partner = l;
  }
  health_.corners.assign(corners_.size(), CornerStatusOut{});
}

void SupervisorCore::observe_motion(const VehicleMotionIn& motion) {
  if (!motion.valid || !std::isfinite(motion.longitudinal_accel_mps2) || !std::isfinite(motion.lateral_accel_mps2)) {
    return;  // the node counts it; the last valid motion stands
  }
  // The slope since the previous one: the force balance extrapolates the
  // accelerations between VehicleMotion's ticks (held, a lane change's
  // roll moment would be 10 ms old at the end of each).
  const double dt = 1e-9 * static_cast<double>(motion.sample_time_ns - motion_.sample_time_ns);
  const bool slope_known = motion_.valid && dt > 0 && dt < 0.1;
  motion_slope_[0] = slope_known ? (motion.longitudinal_accel_mps2 - motion_.longitudinal_accel_mps2) / dt : 0.0;
  motion_slope_[1] = slope_known ? (motion.lateral_accel_mps2 - motion_.lateral_accel_mps2) / dt : 0.0;
  motion_ = motion;
}

void SupervisorCore::observe_samples(const double* received_accel_mps2, const double* received_deflection_m,
                                     const bool* lost, double t_s) {
  t_s_ = t_s;
  std::copy(received_accel_mps2, received_accel_mps2 + last_accel_mps2_.size(), last_accel_mps2_.begin());
  std::copy(received_deflection_m, received_deflection_m + last_deflection_m_.size(), last_deflection_m_.begin());
  bool any_held = false;
  for (std::size_t i = 0; i < held_run_.size(); ++i) {
    const bool arrived = std::isfinite(received_accel_mps2[i]) && std::isfinite(received_deflection_m[i]);
    if (arrived) {
      held_accel_mps2_[i] = filled_accel_mps2_[i] = received_accel_mps2[i];
      held_deflection_m_[i] = filled_deflection_m_[i] = received_deflection_m[i];
      held_run_[i] = 0;
    } else if (lost != nullptr && lost[i] && held_run_[i] < kMaxHeldSamples && std::isfinite(held_accel_mps2_[i])) {
      filled_accel_mps2_[i] = held_accel_mps2_[i];
      filled_deflection_m_[i] = held_deflection_m_[i];
      ++held_run_[i];
      ++held_samples_;
      any_held = true;
    } else {
      // Invalid (the sensor says so), or lost for too long: no value, and
      // none held across it.
      filled_accel_mps2_[i] = filled_deflection_m_[i] = held_accel_mps2_[i] = held_deflection_m_[i] = std::nan("");
    }
  }
  const double* body_accel_mps2 = filled_accel_mps2_.data();
  const double* deflection_m = filled_deflection_m_.data();
  update_modes(body_accel_mps2, deflection_m, any_held);
  bool every_corner = true;
  for (int i = 0; i < vehicle_estimator_.corner_count(); ++i) {
    every_corner = every_corner && std::isfinite(body_accel_mps2[i]) && std::isfinite(deflection_m[i]);
  }
  if (every_corner) {
    for (std::size_t i = 0; i < mean_deflection_m_.size(); ++i) {
      mean_deflection_m_[i] += static_alpha_ * (deflection_m[i] - mean_deflection_m_[i]);
    }
    vehicle_estimator_.step(body_accel_mps2, deflection_m, motion_.longitudinal_accel_mps2, motion_.lateral_accel_mps2,
                            motion_.speed_mps, t_s);
  }
  // While the accelerometer check sees something it has not yet put at a
  // corner, the force balance's inertia side is not to be trusted; once it
  // has, the balance goes on without that accelerometer.
  const auto accel_phase = consistency_.fault().phase();
  const int faulty_accel = consistency_.faulty_corner();
  const bool accel_suspect =
      accel_phase != diagnosis::FaultPhase::kNone && accel_phase != diagnosis::FaultPhase::kHealed && faulty_accel < 0;
  parity_.set_faulty_accelerometer(faulty_accel);
  // Nor while a corner is in fail-safe (its own signal checks found a
  // sensor faulty) or lost: its deflection or acceleration is not the car's.
  bool corner_out = false;
  for (const auto& c : health_.corners)
    corner_out = corner_out || c.health == Health::kFailSafe || c.health == Health::kLost;
  const double since_s =
      motion_.valid ? std::clamp(t_s - 1e-9 * static_cast<double>(motion_.sample_time_ns), 0.0, 0.1) : 0.0;
  // The force balance every sample, a corner's missing too: it counts the
  // valves' unheard demands on every one, and starts its tests again after
  // samples it could not use.
  parity_.observe(body_accel_mps2, deflection_m, damping_demand_nspm_.data(),
                  motion_.longitudinal_accel_mps2 + motion_slope_[0] * since_s,
                  motion_.lateral_accel_mps2 + motion_slope_[1] * since_s, motion_.speed_mps,
                  accel_suspect || corner_out, t_s);
}

void SupervisorCore::observe_damping_demands(const double* damping_nspm) {
  for (std::size_t i = 0; i < damping_demand_nspm_.size(); ++i) damping_demand_nspm_[i] = damping_nspm[i];
}

void SupervisorCore::update_modes(const double* body_accel_mps2, const double* deflection_m, bool any_held) {
  bool all = true;
  // An accelerometer the vehicle check has isolated leaves the modal
  // estimate (three corners still determine the three modes), not the
  // redundancy, which needs every corner and shows when it heals.
  const int faulty = consistency_.faulty_corner();
  for (std::size_t i = 0; i < usable_.size(); ++i) {
    const bool finite = std::isfinite(body_accel_mps2[i]) && std::isfinite(deflection_m[i]);
    all = all && finite;
    usable_[i] = finite && static_cast<int>(i) != faulty;
  }
  // A held value is the body's acceleration of a sample ago: near enough
  // for the modes, not for the redundancy, whose residual it moves by the
  // acceleration's change (on a class C road at 20 m/s, five held samples
  // at one corner confirmed ACCEL_CONSISTENCY there, and a 5 s loss of its
  // samples then isolated a good accelerometer as BODY_ACCEL_GAIN).
  if (all && !any_held && redundancy_modes_.redundant_count() > 0) {
    redundancy_modes_.redundant_part(body_accel_mps2, redundant_scratch_.data());
    consistency_.observe(redundant_scratch_.data(), body_accel_mps2, t_s_);
    body_.accel_consistency_residual_mps2 = consistency_.residual_mps2();
  }
  if (!sensor_modes_.set_usable(usable_)) return;  // fewer than three corners: hold the last estimate
  for (std::size_t i = 0; i < usable_.size(); ++i) scratch_accel_[i] = usable_[i] ? body_accel_mps2[i] : 0.0;
  const Eigen::Vector3d accel = sensor_modes_.modal(scratch_accel_.data());
  // Drift-free integration: a leaky integrator (high-pass at the time
  // constant), as the corners' body velocity estimate.
  modal_velocity_ = velocity_leak_ * modal_velocity_ + dt_s_ * accel;
  for (std::size_t i = 0; i < usable_.size(); ++i) scratch_accel_[i] = usable_[i] ? deflection_m[i] : 0.0;
  // D = zW - zB: the body relative to the wheels is -D.
  const Eigen::Vector3d relative = -sensor_modes_.modal(scratch_accel_.data());
  body_.heave_accel_mps2 = accel[0];
  body_.heave_velocity_mps = modal_velocity_[0];
  body_.heave_m = relative[0];
  body_.pitch_rate_radps = modal_velocity_[1];
  body_.pitch_rad = relative[1];
  body_.roll_rate_radps = modal_velocity_[2];
  body_.roll_rad = relative[2];
}

void SupervisorCore::observe_corner_report(int corner, const CornerReportIn& report) {
  if (corner < 0 || corner >= corner_count()) return;
  corners_[static_cast<std::size_t>(corner)].pending.push_back(report);
}

void SupervisorCore::mark_corner_lost(int corner) {
  if (corner < 0 || corner >= corner_count()) return;
  corners_[static_cast<std::size_t>(corner)].marked_lost = true;
}

Health SupervisorCore::vehicle_health(int degraded_corners, bool any_fault) const {
  if (degraded_corners > static_cast<int>(config_.max_degraded_corners())) return Health::kFailSafe;
  return degraded_corners > 0 || any_fault ? Health::kDegraded : Health::kOk;
}

bool SupervisorCore::apply_losses() {
  if (health_.corners.size() != corners_.size()) return false;  // before the first tick
  bool changed = false;
  int degraded_corners = 0;
  for (std::size_t i = 0; i < corners_.size(); ++i) {
    auto& status = health_.corners[i];
    if (corners_[i].marked_lost && status.alive) {
      status = CornerStatusOut{};
      status.alive = false;
      status.health = Health::kLost;
      // Its faults as last reported stay listed until the next tick, which
      // leaves out a lost corner's own.
      changed = true;
    }
    if (status.health == Health::kLost || status.health == Health::kFailSafe) ++degraded_corners;
  }
  if (!changed) return false;
  health_.health = vehicle_health(degraded_corners, health_.health != Health::kOk);
  health_changed_ = true;
  return true;
}

void SupervisorCore::update_health(double t_s) {
  // Built in the spare copy (its vectors keep their capacity: a tick
  // allocates nothing once the fault list has been as long before).
  VehicleHealthOut& next = next_health_;
  next.corners.assign(corners_.size(), CornerStatusOut{});
  next.faults.clear();
  int degraded_corners = 0;
  bool any_fault = false;
  int suspect_corner = -1;
  for (std::size_t i = 0; i < corners_.size(); ++i) {
    auto& slot = corners_[i];
    // Reports that reflect samples before this tick take effect now.
    for (auto it = slot.pending.begin(); it != slot.pending.end();) {
      if (it->t_s < t_s) {
        if (!slot.reported || it->sequence >= slot.applied.sequence) slot.applied = *it;
        slot.reported = true;
        slot.heard_s = slot.applied.t_s;
        slot.marked_lost = false;
        it = slot.pending.erase(it);
      } else {
        ++it;
      }
    }
    auto& status = next.corners[i];
    // Not heard yet is not lost until the timeout from the first tick.
    const double heard_s = slot.reported ? slot.heard_s : first_tick_s_;
    status.alive = !slot.marked_lost && t_s - heard_s <= config_.corner_timeout_s();
    if (!status.alive) {
      status.health = Health::kLost;
    } else {
      status.health = !slot.reported           ? Health::kOk
                      : slot.applied.fail_safe ? Health::kFailSafe
                                               : slot.applied.faults.health;
      for (const auto& f : slot.applied.faults.faults) {
        next.faults.push_back({static_cast<int>(i), f});
        if (f.phase == diagnosis::FaultPhase::kConfirmed || f.phase == diagnosis::FaultPhase::kLatched) {
          ++status.active_faults;
          any_fault = true;
        }
        if (f.type == config::BODY_ACCEL_OFFSET || f.type == config::BODY_ACCEL_GAIN ||
            f.type == config::PARITY_RESIDUAL) {
          suspect_corner = static_cast<int>(i);
        }
      }
    }
    if (status.health == Health::kLost || status.health == Health::kFailSafe) ++degraded_corners;
    if (status.health == Health::kDegraded) any_fault = true;
  }
  // The vehicle-level accelerometer check, isolated with the corners' own
  // residuals (the redundant combination alone cannot say which of four).
  consistency_.evaluate(t_s, suspect_corner);
  consistency_entries_.clear();
  consistency_.append_entries(consistency_entries_);
  with_vehicle_codes(consistency_entries_);
  for (const auto& [corner, entry] : consistency_entries_) next.faults.push_back({corner, entry});
  if (consistency_.fault().active()) any_fault = true;
  // The vehicle-level force balance (deflection sensors, dampers, springs).
  parity_.evaluate(t_s);
  parity_entries_.clear();
  parity_.append_entries(parity_entries_);
  with_vehicle_codes(parity_entries_);
  for (const auto& [corner, entry] : parity_entries_) next.faults.push_back({corner, entry});
  if (parity_.fault().active()) any_fault = true;
  next.health = vehicle_health(degraded_corners, any_fault);
  const bool memory_changed = record_faults(t_s) || memory_changed_;
  memory_changed_ = false;
  next.operation_cycle = memory_.cycle();
  next.memory.clear();
  for (const auto& r : memory_.records()) {
    if (r.stored()) next.memory.push_back(r);
  }
  health_changed_ = !same_status(next, health_) || memory_changed;
  std::swap(health_, next_health_);
}

void SupervisorCore::with_vehicle_codes(std::vector<std::pair<int, diagnosis::FaultEntry>>& entries) const {
  // The checks number their entries by configuration index; the codes go
  // by the corner's place on the vehicle (diagnosis::code_position).
  for (auto& [corner, entry] : entries) {
    const int position =
        corner >= 0 && corner < corner_count() ? code_positions_[static_cast<std::size_t>(corner)] : -1;
    entry.code = diagnosis::fault_code(position, entry.type);
  }
}

bool SupervisorCore::record_faults(double t_s) {
  if (!memory_.cycle_open()) memory_.begin_cycle();
  bool changed = false;
  for (const auto& r : memory_.records()) {
    const int position = static_cast<int>(r.code / 100) - 1;
    int corner = -1;
    for (std::size_t i = 0; i < code_positions_.size(); ++i) {
      if (code_positions_[i] == position) corner = static_cast<int>(i);
    }
    const diagnosis::FaultEntry* entry = nullptr;
    for (const auto* list : {&consistency_entries_, &parity_entries_}) {
      for (const auto& [c, e] : *list) {
        if (e.code == r.code) entry = &e;
      }
    }
    const bool accel_check =
        r.type == config::ACCEL_CONSISTENCY || r.type == config::BODY_ACCEL_OFFSET || r.type == config::BODY_ACCEL_GAIN;
    const bool tested = accel_check ? consistency_.learned() : parity_.conclusive();
    diagnosis::TestResult result = tested ? diagnosis::TestResult::kClean : diagnosis::TestResult::kNotRun;
    if (entry != nullptr) {
      result = entry->phase == diagnosis::FaultPhase::kConfirmed || entry->phase == diagnosis::FaultPhase::kLatched
                   ? diagnosis::TestResult::kFailed
               : entry->phase == diagnosis::FaultPhase::kSuspected ? diagnosis::TestResult::kSymptom
                                                                   : result;
    }
    diagnosis::FreezeFrame frame;
    frame.vehicle_speed_mps = motion_.speed_mps;
    if (corner >= 0 && corner < corner_count()) {
      const auto i = static_cast<std::size_t>(corner);
      frame.deflection_m = last_deflection_m_[i];
      frame.body_accel_mps2 = last_accel_mps2_[i];
      frame.damping_command_nspm = damping_demand_nspm_[i];
      frame.body_mass_estimate_kg = corner_body_mass_kg(corner);
    }
    changed |= memory_.report(r.code, result, t_s, frame);
  }
  return changed;
}

diagnosis::ClearResult SupervisorCore::clear_fault_memory(std::uint32_t code) {
  memory_changed_ = true;
  return memory_.clear(code);
}

void SupervisorCore::coordinate() {
  const bool vehicle_fail_safe = health_.health == Health::kFailSafe;
  for (std::size_t i = 0; i < corners_.size(); ++i) {
    const auto h = health_.corners[i].health;
    usable_[i] = h != Health::kLost && h != Health::kFailSafe;
    demands_[i] = CornerDemandOut{};
    demands_[i].fail_safe = vehicle_fail_safe;
  }
  // A corner whose body accelerometer the vehicle-level check isolated is
  // told to fail-safe (the reaction to a faulty sensor, fault_state.h), and
  // leaves the allocation as a corner in fail-safe does.
  // So is one whose deflection sensor the force balance isolated.
  const auto deflection_faulty = parity_.faulty_sensor_corners();
  for (const int faulty : {consistency_.faulty_corner(), deflection_faulty[0], deflection_faulty[1]}) {
    if (faulty < 0) continue;
    demands_[static_cast<std::size_t>(faulty)].fail_safe = true;
    usable_[static_cast<std::size_t>(faulty)] = false;
  }
  // The partner of a corner without control holds the fail-safe damping too.
  for (std::size_t i = 0; i < corners_.size(); ++i) {
    const int p = corners_[i].partner;
    if (!usable_[i] && p >= 0 && usable_[static_cast<std::size_t>(p)]) {
      demands_[static_cast<std::size_t>(p)].damping_demand_nspm = corners_[i].fail_safe_damping_nspm;
    }
  }
  if (vehicle_fail_safe || !config_.coordination() || !actuator_modes_.set_usable(usable_)) return;

  // Modal wrench [F, M_pitch, M_roll] on the body (full_car.cpp signs):
  // skyhook against the rates, springs against the angles, and the
  // manoeuvre moments m h ax (pitch) and m h ay (roll) cancelled by the
  // feed-forward share, taken a preview ahead (manoeuvre_preview.h).
  const double mass = body_mass_kg_;
  const ManoeuvreAccels manoeuvre = motion_.valid ? preview_manoeuvre(preview_, motion_) : ManoeuvreAccels{};
  const double ax = manoeuvre.longitudinal_mps2;
  const double ay = manoeuvre.lateral_mps2;
  Eigen::Vector3d wrench;
  wrench[0] = -config_.heave_skyhook_nspm() * body_.heave_velocity_mps;
  wrench[1] = -config_.pitch_skyhook_nmsprad() * body_.pitch_rate_radps -
              config_.pitch_stiffness_nmprad() * body_.pitch_rad +
              config_.pitch_feedforward_gain() * mass * cog_height_m_ * ax;
  wrench[2] = -config_.roll_skyhook_nmsprad() * body_.roll_rate_radps -
              config_.roll_stiffness_nmprad() * body_.roll_rad -
              config_.roll_feedforward_gain() * mass * cog_height_m_ * ay;
  actuator_modes_.allocate(wrench, scratch_forces_.data());
  // Within each corner's limit, by scaling the whole demand (the wrench's
  // direction is kept: roll is not traded for pitch).
  double scale = 1.0;
  for (std::size_t i = 0; i < corners_.size(); ++i) {
    const double f = std::abs(scratch_forces_[i]);
    if (usable_[i] && f > corners_[i].force_limit_n) scale = std::min(scale, corners_[i].force_limit_n / f);
  }
  for (std::size_t i = 0; i < corners_.size(); ++i) {
    demands_[i].force_demand_n = usable_[i] && std::isfinite(scratch_forces_[i]) ? scale * scratch_forces_[i] : 0.0;
  }
}

const std::vector<CornerDemandOut>& SupervisorCore::step(double t_s) {
  if (first_tick_s_ < 0) first_tick_s_ = t_s;
  update_health(t_s);
  coordinate();
  return demands_;
}

double SupervisorCore::corner_body_mass_kg(int corner) const {
  const double mass = vehicle_estimator_.estimates().body_mass_kg;
  if (vehicle_estimator_.estimates().updates == 0 || !(mass > 0)) return std::nan("");
  // Static load change per corner: spring plus bar on the mean deflections.
  std::vector<double> change_n(mean_deflection_m_.size());
  estimation::spring_and_bar_forces(vehicle_estimator_.params(), mean_deflection_m_, change_n);
  double static_total = 0;
  for (std::size_t i = 0; i < change_n.size(); ++i) {
    static_total += nominal_corner_masses_kg_[i] + change_n[i] / kGravity;
  }
  const auto k = static_cast<std::size_t>(corner);
  const double static_share = nominal_corner_masses_kg_[k] + change_n[k] / kGravity;
  return static_share * mass / static_total;
}

SupervisorSnapshot SupervisorCore::snapshot(double t_s) const {
  SupervisorSnapshot snapshot;
  snapshot.set_format_version(1);
  for (const auto& id : corner_ids_) snapshot.add_corner_ids(id);
  snapshot.set_saved_at_s(t_s);
  if (!parity_.save_references(*snapshot.mutable_force_balance())) snapshot.clear_force_balance();
  if (!consistency_.save_references(*snapshot.mutable_accel_consistency())) snapshot.clear_accel_consistency();
  return snapshot;
}

SupervisorCore::Restored SupervisorCore::restore(const SupervisorSnapshot& snapshot) {
  Restored r;
  std::string why;
  if (snapshot.format_version() != 1) {
    why = "unknown snapshot format " + std::to_string(snapshot.format_version());
  } else if (!std::equal(snapshot.corner_ids().begin(), snapshot.corner_ids().end(), corner_ids_.begin(),
                         corner_ids_.end())) {
    std::string ids;
    for (const auto& id : snapshot.corner_ids()) ids += (ids.empty() ? "" : " ") + id;
    why = "saved for the corners [" + ids + "], not this vehicle's";
  }
  if (!why.empty()) {
    r.force_balance_why = r.accel_consistency_why = why;
    return r;
  }
  if (!snapshot.has_force_balance()) {
    r.force_balance_why = "not in the snapshot (saved before the force balance had learned)";
  } else if (!parity_.enabled()) {
    r.force_balance_why = "the force balance is off for this vehicle";
  } else {
    r.force_balance = parity_.restore_references(snapshot.force_balance(), r.force_balance_why);
  }
  if (!snapshot.has_accel_consistency()) {
    r.accel_consistency_why = "not in the snapshot (saved before the accelerometer check had learned)";
  } else {
    r.accel_consistency = consistency_.restore_references(snapshot.accel_consistency(), r.accel_consistency_why);
  }
  return r;
}

}  // namespace suspension::supervisor
