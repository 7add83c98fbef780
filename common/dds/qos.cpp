#include "dds/qos.h"

#include <algorithm>

namespace suspension::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;

constexpr std::chrono::milliseconds kLosslessHeartbeat{2};
// A lossless stream's history, writer and reader: what a reader that was
// off the CPU for a while can still have repaired. At the streams' own 4
// to 16 a recorder beside a lockstep run on two cores lost one burst of
// 39 samples per corner in a 16 s run (a stall of about 30 ms); 256 is
// 0.2 s of a lockstep run there.
constexpr int kLosslessDepth = 256;

eprosima::fastrtps::Duration_t to_duration(std::chrono::nanoseconds value) {
  const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(value);
  const auto nanos = value - seconds;
  return eprosima::fastrtps::Duration_t(static_cast<int32_t>(seconds.count()), static_cast<uint32_t>(nanos.count()));
}

// The parts writers and readers share; QoS classes differ but the policies
// are the same types.
template <typename Qos>
void apply(const TopicQos& topic, Qos& qos) {
  switch (topic.kind) {
    case TopicQos::Kind::kStream:
      qos.reliability().kind = topic.lossless ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
      qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
      qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      qos.history().depth = topic.lossless ? std::max(topic.depth, kLosslessDepth) : topic.depth;
      break;
    case TopicQos::Kind::kLatched:
      qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
      qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
      qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      qos.history().depth = topic.depth;
      break;
    case TopicQos::Kind::kReliable:
      qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
      qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
      if (topic.depth <= 0) {
        qos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
      } else {
        qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
        qos.history().depth = topic.depth;
      }
      break;
  }
  if (topic.deadline) qos.deadline().period = to_duration(*topic.deadline);
  qos.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
  qos.liveliness().lease_duration = to_duration(topic.liveliness_lease);
  // Keyed types cannot use data sharing in 2.9.1 and `automatic` falls back
  // silently; say so explicitly. Shared-memory transport still carries them.
  qos.data_sharing().off();
}

}  // namespace

TopicQos TopicQos::stream(std::chrono::nanoseconds deadline_period, int history_depth) {
  TopicQos qos;
  qos.kind = Kind::kStream;
  qos.depth = history_depth;
  qos.deadline = deadline_period;
  return qos;
}

TopicQos TopicQos::latched(int history_depth) {
  TopicQos qos;
  qos.kind = Kind::kLatched;
  qos.depth = history_depth;
  return qos;
}

TopicQos TopicQos::reliable(int history_depth) {
  TopicQos qos;
  qos.kind = Kind::kReliable;
  qos.depth = history_depth;
  return qos;
}

eprosima::fastdds::dds::DataWriterQos TopicQos::writer_qos() const {
  auto qos = fdds::DATAWRITER_QOS_DEFAULT;
  apply(*this, qos);
  // Assert liveliness three times per lease, so one late announcement does
  // not make the writer look dead.
  qos.liveliness().announcement_period = to_duration(liveliness_lease / 3);
  if (kind != Kind::kStream) {
    // Repair fast: the default heartbeat (3 s) stalls a lossy reliable
    // exchange for up to half a second (docs/dds.md, "Reliable repair").
    qos.reliable_writer_qos().times.heartbeatPeriod = to_duration(std::chrono::milliseconds(100));
  } else if (lossless) {
    // Lockstep: every sample waits for its answers, so a datagram lost on
    // the wire stalls the loop until the writer's next heartbeat draws the
    // reader's NACK. At 50 ms a run under 20 % loss moved 0.43 s of vehicle
    // time in a minute; a heartbeat a few sample periods apart and an
    // immediate answer to a NACK repair within milliseconds.
    qos.reliable_writer_qos().times.heartbeatPeriod = to_duration(kLosslessHeartbeat);
    qos.reliable_writer_qos().times.nackResponseDelay = to_duration(std::chrono::nanoseconds(0));
  }
  return qos;
}

eprosima::fastdds::dds::DataReaderQos TopicQos::reader_qos() const {
  auto qos = fdds::DATAREADER_QOS_DEFAULT;
  apply(*this, qos);
  if (kind == Kind::kStream && lossless) {
    // Answer a heartbeat that shows a gap at once (default 5 ms).
    qos.reliable_reader_qos().times.heartbeatResponseDelay = to_duration(std::chrono::nanoseconds(0));
  }
  return qos;
}

}  // namespace suspension::dds
