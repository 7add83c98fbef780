#pragma once
// Every topic type of the catalog (dds/topic_catalog.h) once, with the IDL
// file that defines it: what a recorder subscribes to, a recording's
// channels, and what a replay decodes all come from this one list.

#include "dds/topic_catalog.h"

namespace suspension::recording {

// Calls visit.template operator()<T>(idl_file) for each topic type T.
template <typename Visitor>
void for_each_topic_type(Visitor&& visit) {
  visit.template operator()<SensorSample>("SensorSample");
  visit.template operator()<DamperCommand>("DamperCommand");
  visit.template operator()<CornerState>("CornerState");
  visit.template operator()<CornerFault>("CornerFault");
  visit.template operator()<SupervisorCommand>("SupervisorCommand");
  visit.template operator()<VehicleMotion>("VehicleMotion");
  visit.template operator()<BodyMotion>("BodyMotion");
  visit.template operator()<VehicleFaultState>("VehicleFaultState");
  visit.template operator()<FaultClearRequest>("FaultClear");
  visit.template operator()<FaultClearReply>("FaultClear");
}

// The vehicle time a message carries, as the recording's publish time (a
// fault-clear request or reply carries none: `otherwise`).
inline std::int64_t vehicle_time_ns(const SensorSample& m, std::int64_t) {
  return m.sample_time_ns();
}
inline std::int64_t vehicle_time_ns(const DamperCommand& m, std::int64_t) {
  return m.answers_sample_time_ns();
}
inline std::int64_t vehicle_time_ns(const CornerState& m, std::int64_t) {
  return m.sample_time_ns();
}
inline std::int64_t vehicle_time_ns(const CornerFault& m, std::int64_t) {
  return m.sample_time_ns();
}
inline std::int64_t vehicle_time_ns(const SupervisorCommand& m, std::int64_t) {
  return m.sample_time_ns();
}
inline std::int64_t vehicle_time_ns(const VehicleMotion& m, std::int64_t) {
  return m.sample_time_ns();
}
inline std::int64_t vehicle_time_ns(const BodyMotion& m, std::int64_t) {
  return m.sample_time_ns();
}
inline std::int64_t vehicle_time_ns(const VehicleFaultState& m, std::int64_t) {
  return m.sample_time_ns();
}
inline std::int64_t vehicle_time_ns(const FaultClearRequest&, std::int64_t otherwise) {
  return otherwise;
}
inline std::int64_t vehicle_time_ns(const FaultClearReply&, std::int64_t otherwise) {
  return otherwise;
}

}  // namespace suspension::recording
