#pragma once
// What the in-process services would have put on the bus, as they put it
// (InProcessLink calls these where the DDS nodes write their topics), for
// suspension-sim --record (recording_tap.h): a simulation is looked at
// the same way as a vehicle.

#include "diagnosis/fault_report.h"
#include "interfaces/corner_io.h"
#include "interfaces/supervisor_io.h"

#include <cstdint>
#include <vector>

namespace suspension::sim {

class BusTap {
 public:
  virtual ~BusTap() = default;
  // The vehicle: a corner's SensorSample, the VehicleMotion on its ticks.
  virtual void sensor_sample(int corner, const corner::SensorReading& reading) = 0;
  virtual void vehicle_motion(const supervisor::VehicleMotionIn& motion, std::int64_t time_ns) = 0;
  // A corner: its DamperCommand answering a sample, its CornerFault on a
  // change and its CornerState when due.
  virtual void damper_command(int corner, const corner::ActuatorCommand& command, std::int64_t time_ns) = 0;
  virtual void corner_fault(int corner, std::uint64_t counter, const diagnosis::CornerFaultReport& report,
                            std::int64_t time_ns) = 0;
  virtual void corner_state(int corner, const corner::CornerStateOut& state, diagnosis::Health own_health,
                            std::int64_t time_ns) = 0;
  // The supervisor's tick: every corner's SupervisorCommand, BodyMotion,
  // and VehicleFaultState when it changed (and once a second, as the node).
  virtual void supervisor_tick(const std::vector<supervisor::CornerDemandOut>& demands,
                               const supervisor::BodyMotionOut& body, const supervisor::VehicleHealthOut& health,
                               bool health_changed, std::int64_t time_ns) = 0;
};

}  // namespace suspension::sim
