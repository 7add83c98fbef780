#pragma once
// What the simulated vehicle talks to: the corner services and the
// supervisor, however they run. In-process (in_process_link.h) the cores
// are called directly; over DDS (dds_link.h) they are separate processes.
// The simulation is the same either way: it hands over one sample of every
// corner (and VehicleMotion on its ticks) and applies the commands it gets
// back; what the services tell the rest of the vehicle (corner states and
// fault reports) comes back the same way and goes into the report.

#include "diagnosis/fault_report.h"
#include "interfaces/corner_io.h"
#include "interfaces/supervisor_io.h"

#include <cstdint>
#include <optional>
#include <vector>

namespace suspension::sim {

struct SampleExchange {
  std::uint64_t sample = 0;  // index from 0; the sequence number is sample + 1
  std::int64_t time_ns = 0;
  const std::vector<corner::SensorReading>* readings = nullptr;
  const std::vector<bool>* published = nullptr;         // false: the sample is not sent (dropout)
  const supervisor::VehicleMotionIn* motion = nullptr;  // set on VehicleMotion ticks
};

struct CommandSlot {
  bool received = false;  // a command answering this sample arrived in time
  corner::ActuatorCommand command;
};

class ServiceLink {
 public:
  virtual ~ServiceLink() = default;
  // One sample out, the commands that answer it back (commands[i].received
  // false where none arrived in time).
  virtual void exchange(const SampleExchange& sample, std::vector<CommandSlot>& commands) = 0;
  // The newest state of each corner (CornerState), if any.
  virtual const std::optional<corner::CornerStateOut>& state(int corner) const = 0;
  // Fault reports that arrived since the last call (CornerFault), per corner.
  virtual void take_fault_reports(std::vector<std::pair<int, diagnosis::CornerFaultReport>>& out) = 0;
  // Every fault the supervisor's VehicleFaultState listed since the last
  // call: the corners' own again, and the supervisor's vehicle-level ones
  // (corner -1 while it cannot say which).
  virtual void take_vehicle_faults(std::vector<supervisor::VehicleFault>& out) = 0;
  // The newest such list as a whole (what is not at rest now).
  virtual const std::vector<supervisor::VehicleFault>& vehicle_faults() const = 0;
  // After the last sample: wait for what is still on its way.
  virtual void finish() {}
};

}  // namespace suspension::sim
