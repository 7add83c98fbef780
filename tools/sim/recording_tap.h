#pragma once
// suspension-sim --record: the in-process services' bus (bus_tap.h) as the
// DDS nodes would have written it (services/messages, the same counters)
// into a recording (common/recording), log time the vehicle time.

#include "recording/bus_recording.h"
#include "sim/bus_tap.h"

#include <string>
#include <vector>

namespace suspension::sim {

class RecordingTap final : public BusTap {
 public:
  RecordingTap(recording::BusRecording& recording, std::vector<std::string> corner_ids);

  void sensor_sample(int corner, const corner::SensorReading& reading) override;
  void vehicle_motion(const supervisor::VehicleMotionIn& motion, std::int64_t time_ns) override;
  void damper_command(int corner, const corner::ActuatorCommand& command, std::int64_t time_ns) override;
  void corner_fault(int corner, std::uint64_t counter, const diagnosis::CornerFaultReport& report,
                    std::int64_t time_ns) override;
  void corner_state(int corner, const corner::CornerStateOut& state, diagnosis::Health own_health,
                    std::int64_t time_ns) override;
  void supervisor_tick(const std::vector<supervisor::CornerDemandOut>& demands, const supervisor::BodyMotionOut& body,
                       const supervisor::VehicleHealthOut& health, bool health_changed, std::int64_t time_ns) override;

 private:
  recording::BusRecording& recording_;
  std::vector<std::string> corner_ids_;
  std::vector<std::uint64_t> command_counters_, state_counters_;
  std::uint64_t motion_counter_ = 0, supervisor_counter_ = 0, body_counter_ = 0, health_counter_ = 0;
  std::int64_t last_health_ns_ = 0;
};

}  // namespace suspension::sim
