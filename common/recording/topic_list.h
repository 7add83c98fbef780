#pragma once
// Every topic type of the catalog (dds/topic_catalog.h) once, with the IDL
// file that defines it: what a recorder subscribes to, a recording's
// channels, and what a replay decodes all come from this one list.

#include "dds/topic_catalog.h"

#include <cstdint>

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

// The vehicle time a message carries, as the recording's publish time: the
// sample it belongs to (a DamperCommand: the sample it answers); a message
// that carries none (a fault-clear request or reply) gets `otherwise`.
template <typename T>
std::int64_t vehicle_time_ns(const T& message, std::int64_t otherwise) {
  if constexpr (requires { message.sample_time_ns(); }) {
    return message.sample_time_ns();
  } else if constexpr (requires { message.answers_sample_time_ns(); }) {
    return message.answers_sample_time_ns();
  } else {
    return otherwise;
  }
}

}  // namespace suspension::recording
