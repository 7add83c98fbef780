#pragma once
// The few kinds of topic this system has, and the QoS each one gets
// (docs/dds.md, "Topics and QoS"). Writers and readers of one topic must use the
// same TopicQos so that they match.

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <chrono>
#include <optional>

namespace suspension::dds {

struct TopicQos {
  enum class Kind {
    kStream,    // per-sample data: best effort, volatile, keep last `depth`
    kLatched,   // state a late joiner must see: reliable, transient local, keep last `depth` per instance
    kReliable,  // reliable, volatile; depth 0 keeps all (nothing dropped while the reader keeps up)
  };

  Kind kind = Kind::kStream;
  int depth = 1;
  // Maximum time between samples of one instance; a miss is reported to
  // both sides. Absent: no deadline.
  std::optional<std::chrono::nanoseconds> deadline;
  // Automatic liveliness lease of the writer: a writer whose participant
  // stops asserting it for this long is reported not alive.
  std::chrono::nanoseconds liveliness_lease = std::chrono::milliseconds(500);
  // A stream that must lose nothing (lockstep): reliable, still volatile
  // and keep last; a sample lost on the wire is repaired within a heartbeat.
  bool lossless = false;

  static TopicQos stream(std::chrono::nanoseconds deadline, int depth = 4);
  static TopicQos latched(int depth = 1);
  static TopicQos reliable(int depth = 0);

  TopicQos& with_lease(std::chrono::nanoseconds lease) {
    liveliness_lease = lease;
    return *this;
  }
  TopicQos& with_lossless(bool every_sample_must_arrive) {
    lossless = every_sample_must_arrive;
    return *this;
  }
  TopicQos& with_depth(int history_depth) {
    depth = history_depth;
    return *this;
  }
  TopicQos& with_deadline(std::chrono::nanoseconds period) {
    deadline = period;
    return *this;
  }

  eprosima::fastdds::dds::DataWriterQos writer_qos() const;
  eprosima::fastdds::dds::DataReaderQos reader_qos() const;
};

}  // namespace suspension::dds
