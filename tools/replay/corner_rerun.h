#pragma once
// A corner re-run offline on a recording (issue 26): its recorded
// SensorSample, SupervisorCommand and VehicleMotion streams into a fresh
// CornerCore of the given configuration, in-process, no DDS, and its
// commands against the DamperCommands it recorded. The same code and
// configuration give the same commands bit for bit (a lockstep or an
// in-process recording: every input was there when the corner took the
// sample); a changed estimator, controller or parameter shows where its
// commands part from the recorded ones ("what would the new code have
// done on this drive?").
//
// Inputs are matched to a sample as the corner node matches them
// (services/corner/node/corner_node.cpp, demand_for and context_for): the
// newest supervisor demand computed before the sample while it acts
// (corner::demand_acts_on, services/interfaces/corner_io.h), the newest
// VehicleMotion at or before it.

#include "suspension/vehicle_config.pb.h"

#include <cstdint>
#include <optional>
#include <string>

namespace suspension::replay {

struct CommandDifference {
  std::uint64_t sequence = 0;  // the sample the commands answer
  double time_s = 0;
  std::string field;  // the first field that differs
  double recorded = 0, rerun = 0;
};

struct RerunResult {
  bool ok = false;  // the recording was read and the corner is in it
  std::string error;
  std::string corner_id;
  std::uint64_t samples = 0;    // the corner's SensorSamples re-run
  std::uint64_t compared = 0;   // ... that had a recorded DamperCommand
  std::uint64_t identical = 0;  // every field equal to the bit
  std::uint64_t differing = 0;
  std::uint64_t without_recorded = 0;  // samples no recorded command answered
  std::uint64_t refused_inputs = 0;    // recorded commands or motions from_wire refused
  double max_damping_difference_nspm = 0;
  std::optional<CommandDifference> first_difference;
};

RerunResult rerun_corner(const std::string& recording_path, const config::VehicleConfig& vehicle,
                         const std::string& corner_id);

}  // namespace suspension::replay
