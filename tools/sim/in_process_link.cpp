#include "sim/in_process_link.h"

#include "config/vehicle_config.h"
#include "corner/snapshot/corner_snapshot_file.h"
#include "files/message_file.h"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace suspension::sim {

using supervisor::to_demand;
using supervisor::to_report;

InProcessLink::InProcessLink(const config::VehicleConfig& vehicle)
    : supervisor_(vehicle),
      supervisor_every_(config::samples_per_period(vehicle.sample_rate_hz(), vehicle.dds().supervisor_rate_hz())) {
  const auto n = static_cast<std::size_t>(vehicle.corner_size());
  for (int i = 0; i < vehicle.corner_size(); ++i) {
    corners_.emplace_back(vehicle, i);
    corner_ids_.push_back(vehicle.corner(i).id());
  }
  demands_.assign(n, corner::SupervisorDemand{});
  states_.assign(n, std::nullopt);
  accel_.assign(n, 0.0);
  deflection_.assign(n, 0.0);
  lost_ = std::make_unique<bool[]>(n);
  damping_demand_.assign(n, std::nan(""));
}

void InProcessLink::exchange(const SampleExchange& sample, std::vector<CommandSlot>& commands) {
  const auto& readings = *sample.readings;
  const auto& published = *sample.published;
  const double t_s = static_cast<double>(sample.time_ns) * 1e-9;
  if (sample.motion != nullptr) {
    context_ = {sample.motion->speed_mps, sample.motion->longitudinal_accel_mps2, sample.motion->lateral_accel_mps2};
    supervisor_.observe_motion(*sample.motion);
    if (tap_ != nullptr) tap_->vehicle_motion(*sample.motion, sample.time_ns);
  }
  // Each corner node publishes its (latched) fault report as it starts.
  if (tap_ != nullptr && sample.sample == 0) {
    for (std::size_t i = 0; i < corners_.size(); ++i) {
      tap_->corner_fault(static_cast<int>(i), corners_[i].fault_counter(), corners_[i].fault_report(), 0);
    }
  }
  // The corners answer with the supervisor's demand of its last tick.
  for (std::size_t i = 0; i < corners_.size(); ++i) {
    commands[i].received = published[i];
    if (!published[i]) continue;
    auto& core = corners_[i];
    const int corner = static_cast<int>(i);
    if (tap_ != nullptr) tap_->sensor_sample(corner, readings[i]);
    commands[i].command = core.step(readings[i], demands_[i], context_);
    if (tap_ != nullptr) tap_->damper_command(corner, commands[i].command, sample.time_ns);
    if (core.faults_changed()) {
      fault_reports_.emplace_back(corner, core.fault_report());
      if (tap_ != nullptr) tap_->corner_fault(corner, core.fault_counter(), core.fault_report(), sample.time_ns);
    }
    if (core.state_due(readings[i].sequence_number)) {
      states_[i] = core.state();
      supervisor_.observe_corner_report(corner, to_report(*states_[i], core.fault_report()));
      if (tap_ != nullptr) tap_->corner_state(corner, *states_[i], core.fault_report().health, sample.time_ns);
    }
  }
  // The supervisor sees every corner's sample (missing or invalid: NaN).
  for (std::size_t i = 0; i < readings.size(); ++i) {
    const bool valid = published[i] && (readings[i].validity & corner::kBodyAccelValid) != 0 &&
                       (readings[i].validity & corner::kDeflectionValid) != 0;
    accel_[i] = valid ? readings[i].body_accel_mps2 : std::nan("");
    deflection_[i] = valid ? readings[i].deflection_m : std::nan("");
    lost_[i] = !published[i];  // as the node has it: a sample not sent never arrives
  }
  supervisor_.observe_samples(accel_.data(), deflection_.data(), lost_.get(), t_s);
  // What the valves were told answering this sample acts from the next on
  // (the supervisor reads DamperCommand as the actuators do).
  for (std::size_t i = 0; i < commands.size(); ++i) {
    damping_demand_[i] = commands[i].received ? commands[i].command.damping_demand_nspm : std::nan("");
  }
  supervisor_.observe_damping_demands(damping_demand_.data());
  if (sample.sample % supervisor_every_ == 0) {
    const auto& out = supervisor_.step(t_s);
    for (std::size_t i = 0; i < demands_.size(); ++i) demands_[i] = to_demand(out[i]);
    // As the VehicleFaultState the node publishes on a change lists them
    // (the corners' faults again, and the supervisor's own).
    if (supervisor_.health_changed()) {
      latest_vehicle_faults_ = supervisor_.health().faults;
      for (const auto& f : supervisor_.health().faults) vehicle_faults_.push_back(f);
    }
    if (tap_ != nullptr) {
      tap_->supervisor_tick(out, supervisor_.body_motion(), supervisor_.health(), supervisor_.health_changed(),
                            sample.time_ns);
    }
  }
}

void InProcessLink::take_vehicle_faults(std::vector<supervisor::VehicleFault>& out) {
  out.swap(vehicle_faults_);
  vehicle_faults_.clear();
}

void InProcessLink::take_fault_reports(std::vector<std::pair<int, diagnosis::CornerFaultReport>>& out) {
  out.swap(fault_reports_);
  fault_reports_.clear();
}

std::vector<std::string> InProcessLink::restore(const std::string& dir) {
  std::vector<std::string> said;
  for (std::size_t i = 0; i < corners_.size(); ++i) {
    const std::string path = dir + "/" + corner_ids_[i] + ".snapshot";
    const std::string who = "corner " + corner_ids_[i];
    corner::CornerSnapshot snapshot;
    std::string why;
    if (!corner::load_snapshot(path, snapshot, why)) {
      std::string line = who;
      line += ": nothing restored: ";
      line += why;
      said.push_back(std::move(line));
      continue;
    }
    said.push_back(
        who + " estimator: " + (corners_[i].restore_estimator(snapshot, why) ? "restored" : "not restored: " + why));
    said.push_back(
        who + " diagnosis: " + (corners_[i].restore_diagnosis(snapshot, why) ? "restored" : "not restored: " + why));
  }
  const std::string path = dir + "/supervisor.snapshot";
  supervisor::SupervisorSnapshot snapshot;
  std::string why;
  if (!files::load_message(path, "supervisor snapshot", snapshot, why)) {
    said.push_back("supervisor: nothing restored: " + why);
    return said;
  }
  const auto r = supervisor_.restore(snapshot);
  said.push_back(std::string("supervisor force balance: ") +
                 (r.force_balance ? "restored" : "not restored: " + r.force_balance_why));
  said.push_back(std::string("supervisor accelerometer check: ") +
                 (r.accel_consistency ? "restored" : "not restored: " + r.accel_consistency_why));
  return said;
}

void InProcessLink::save(const std::string& dir, double t_s) const {
  std::string why;
  for (std::size_t i = 0; i < corners_.size(); ++i) {
    if (!corner::save_snapshot(corners_[i].snapshot(t_s), dir + "/" + corner_ids_[i] + ".snapshot", why)) {
      throw std::runtime_error("snapshot of corner " + corner_ids_[i] + ": " + why);
    }
  }
  if (!files::save_message(supervisor_.snapshot(t_s), dir + "/supervisor.snapshot", why)) {
    throw std::runtime_error("supervisor snapshot: " + why);
  }
}

}  // namespace suspension::sim
