#include "sim/recording_tap.h"

#include "messages/messages.h"

#include <utility>

namespace suspension::sim {

RecordingTap::RecordingTap(recording::BusRecording& recording, std::vector<std::string> corner_ids)
    : recording_(recording),
      corner_ids_(std::move(corner_ids)),
      command_counters_(corner_ids_.size(), 0),
      state_counters_(corner_ids_.size(), 0) {}

void RecordingTap::sensor_sample(int corner, const corner::SensorReading& reading) {
  recording_.write(messages::to_wire(corner_ids_[static_cast<std::size_t>(corner)], reading), reading.sample_time_ns);
}

void RecordingTap::vehicle_motion(const supervisor::VehicleMotionIn& motion, std::int64_t time_ns) {
  recording_.write(messages::to_wire(++motion_counter_, motion), time_ns);
}

void RecordingTap::damper_command(int corner, const corner::ActuatorCommand& command, std::int64_t time_ns) {
  const auto i = static_cast<std::size_t>(corner);
  recording_.write(messages::to_wire(corner_ids_[i], ++command_counters_[i], command), time_ns);
}

void RecordingTap::corner_fault(int corner, std::uint64_t counter, const diagnosis::CornerFaultReport& report,
                                std::int64_t time_ns) {
  recording_.write(messages::to_wire(corner_ids_[static_cast<std::size_t>(corner)], counter, time_ns, report), time_ns);
}

void RecordingTap::corner_state(int corner, const corner::CornerStateOut& state, diagnosis::Health own_health,
                                std::int64_t time_ns) {
  const auto i = static_cast<std::size_t>(corner);
  recording_.write(messages::to_wire(corner_ids_[i], ++state_counters_[i], state, own_health), time_ns);
}

void RecordingTap::supervisor_tick(const std::vector<supervisor::CornerDemandOut>& demands,
                                   const supervisor::BodyMotionOut& body, const supervisor::VehicleHealthOut& health,
                                   bool health_changed, std::int64_t time_ns) {
  for (std::size_t i = 0; i < demands.size() && i < corner_ids_.size(); ++i) {
    recording_.write(messages::to_wire(corner_ids_[i], ++supervisor_counter_, time_ns, demands[i], health.health),
                     time_ns);
  }
  recording_.write(messages::to_wire(++body_counter_, time_ns, body), time_ns);
  // As the supervisor node: on a change, at the first tick, and once a
  // second (of vehicle time here).
  if (health_changed || health_counter_ == 0 || time_ns - last_health_ns_ >= 1'000'000'000) {
    recording_.write(messages::to_wire(++health_counter_, time_ns, health, corner_ids_), time_ns);
    last_health_ns_ = time_ns;
  }
}

}  // namespace suspension::sim
