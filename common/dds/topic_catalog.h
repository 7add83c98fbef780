#pragma once
// The topics of the suspension domain: name, type and QoS in one place, so
// that every writer and reader of a topic agrees (docs/dds.md, "Topics and QoS").
// Plain Fast DDS and the generated types only: installed with the topic
// types (find_package(SuspensionTopics)) for other domains' code.

#include "qos.h"

#include "suspension_dds/BodyMotionPubSubTypes.h"
#include "suspension_dds/CornerFaultPubSubTypes.h"
#include "suspension_dds/CornerStatePubSubTypes.h"
#include "suspension_dds/DamperCommandPubSubTypes.h"
#include "suspension_dds/FaultClearPubSubTypes.h"
#include "suspension_dds/SensorSamplePubSubTypes.h"
#include "suspension_dds/SupervisorCommandPubSubTypes.h"
#include "suspension_dds/VehicleFaultStatePubSubTypes.h"
#include "suspension_dds/VehicleMotionPubSubTypes.h"

#include <chrono>

namespace suspension::dds {

// Timing the QoS derive from (vehicle config: sample_rate_hz and dds {}).
struct TopicTiming {
  std::chrono::nanoseconds sample_period = std::chrono::milliseconds(1);
  double sample_deadline_periods = 5;
  std::chrono::nanoseconds corner_state_period = std::chrono::milliseconds(20);
  std::chrono::nanoseconds supervisor_period = std::chrono::milliseconds(10);
  std::chrono::nanoseconds liveliness_lease = std::chrono::milliseconds(500);
  // Lockstep: the per-sample streams lose nothing. Over UDP between ECUs a
  // best-effort sample now and then never arrived (measured: one of 64000
  // in most 16 s runs, each a 5 s stall of the loop); in real time a late
  // sample is worth nothing, so there they stay best effort.
  bool lossless_streams = false;
};

// Specialised below: PubSub, name, qos(timing), and per_corner_partition:
// whether each corner's messages go in a partition named by its id (a
// corner's process is then never woken by another corner's).
template <typename T>
struct Topic;

namespace detail {
inline std::chrono::nanoseconds times(std::chrono::nanoseconds period, double factor) {
  return std::chrono::nanoseconds(static_cast<std::int64_t>(static_cast<double>(period.count()) * factor));
}
}  // namespace detail

template <>
struct Topic<suspension::SensorSample> {
  using PubSub = suspension::SensorSamplePubSubType;
  static constexpr bool per_corner_partition = true;
  static constexpr const char* name = "suspension/sensor_sample";
  static TopicQos qos(const TopicTiming& t) {
    return TopicQos::stream(detail::times(t.sample_period, t.sample_deadline_periods))
        .with_lease(t.liveliness_lease)
        .with_lossless(t.lossless_streams);
  }
};

template <>
struct Topic<suspension::DamperCommand> {
  using PubSub = suspension::DamperCommandPubSubType;
  static constexpr bool per_corner_partition = true;
  static constexpr const char* name = "suspension/damper_command";
  static TopicQos qos(const TopicTiming& t) {
    return TopicQos::stream(detail::times(t.sample_period, t.sample_deadline_periods))
        .with_lease(t.liveliness_lease)
        .with_lossless(t.lossless_streams);
  }
};

template <>
struct Topic<suspension::CornerState> {
  using PubSub = suspension::CornerStatePubSubType;
  static constexpr bool per_corner_partition = true;
  static constexpr const char* name = "suspension/corner_state";
  // Deadline ten periods: the supervisor takes a miss as a lost corner,
  // and three periods were missed by healthy corners under load.
  static TopicQos qos(const TopicTiming& t) {
    return TopicQos::stream(detail::times(t.corner_state_period, 10))
        .with_lease(t.liveliness_lease)
        .with_lossless(t.lossless_streams);
  }
};

template <>
struct Topic<suspension::CornerFault> {
  using PubSub = suspension::CornerFaultPubSubType;
  static constexpr bool per_corner_partition = true;
  static constexpr const char* name = "suspension/corner_fault";
  static TopicQos qos(const TopicTiming& t) { return TopicQos::latched(1).with_lease(t.liveliness_lease); }
};

template <>
struct Topic<suspension::SupervisorCommand> {
  using PubSub = suspension::SupervisorCommandPubSubType;
  static constexpr bool per_corner_partition = true;
  static constexpr const char* name = "suspension/supervisor_command";
  static TopicQos qos(const TopicTiming& t) {
    return TopicQos::stream(detail::times(t.supervisor_period, 3))
        .with_lease(t.liveliness_lease)
        .with_lossless(t.lossless_streams);
  }
};

template <>
struct Topic<suspension::VehicleMotion> {
  using PubSub = suspension::VehicleMotionPubSubType;
  static constexpr bool per_corner_partition = false;
  static constexpr const char* name = "suspension/vehicle_motion";
  static TopicQos qos(const TopicTiming& t) {
    return TopicQos::stream(std::chrono::milliseconds(50))
        .with_lease(t.liveliness_lease)
        .with_lossless(t.lossless_streams);
  }
};

template <>
struct Topic<suspension::BodyMotion> {
  using PubSub = suspension::BodyMotionPubSubType;
  static constexpr bool per_corner_partition = false;
  static constexpr const char* name = "suspension/body_motion";
  static TopicQos qos(const TopicTiming& t) {
    return TopicQos::stream(detail::times(t.supervisor_period, 3))
        .with_lease(t.liveliness_lease)
        .with_lossless(t.lossless_streams);
  }
};

template <>
struct Topic<suspension::VehicleFaultState> {
  using PubSub = suspension::VehicleFaultStatePubSubType;
  static constexpr bool per_corner_partition = false;
  static constexpr const char* name = "suspension/vehicle_fault_state";
  static TopicQos qos(const TopicTiming& t) { return TopicQos::latched(1).with_lease(t.liveliness_lease); }
};

// Clearing fault memories: reliable and volatile both ways, so a service
// that starts later never acts on an old request, and bounded (a flood of
// requests cannot grow a reader's history).
template <>
struct Topic<suspension::FaultClearRequest> {
  using PubSub = suspension::FaultClearRequestPubSubType;
  static constexpr bool per_corner_partition = false;
  static constexpr const char* name = "suspension/fault_clear_request";
  static TopicQos qos(const TopicTiming& t) { return TopicQos::reliable(8).with_lease(t.liveliness_lease); }
};

template <>
struct Topic<suspension::FaultClearReply> {
  using PubSub = suspension::FaultClearReplyPubSubType;
  static constexpr bool per_corner_partition = false;
  static constexpr const char* name = "suspension/fault_clear_reply";
  static TopicQos qos(const TopicTiming& t) { return TopicQos::reliable(32).with_lease(t.liveliness_lease); }
};

}  // namespace suspension::dds
