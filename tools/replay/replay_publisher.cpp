#include "replay/replay_publisher.h"

#include "mcap/mcap_reader.h"
#include "recording/bus_recording.h"
#include "recording/cdr.h"
#include "recording/topic_list.h"

#include <algorithm>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <thread>
#include <utility>

namespace suspension::replay {
namespace {

// One topic's writers: one per partition the recording has (its corners'
// where the topic has them). Each message is decoded once, here, and goes
// to its partition's writer.
class Publisher {
 public:
  virtual ~Publisher() = default;
  // False for bytes that are not the topic's type, or of a partition the
  // scan did not see. A flow-controlled writer (--fast) waits here for its
  // slowest reliable reader, until `stop`.
  virtual bool publish(std::string_view cdr, const std::atomic<bool>& stop) = 0;
};

// The partition a message goes in: its corner's where the topic has them.
template <typename T>
std::string partition_of(const T& message) {
  if constexpr (dds::Topic<T>::per_corner_partition) return message.corner_id().to_string();
  return {};
}

template <typename T>
class TopicPublisher final : public Publisher {
 public:
  TopicPublisher(dds::Participant& participant, const dds::TopicQos& qos, const std::set<std::string>& partitions,
                 bool flow_control)
      : flow_control_(flow_control),
        // A latched writer keeps one sample per instance: the next write
        // replaces one not yet acknowledged, so it is waited for each time
        // (they are few: a state change, a fault report).
        ack_every_(qos.kind == dds::TopicQos::Kind::kStream ? kAckEvery : 1) {
    for (const auto& partition : partitions) {
      writers_.emplace(partition, std::make_unique<PartitionWriter>(participant, qos, partition));
    }
  }
  bool publish(std::string_view cdr, const std::atomic<bool>& stop) override {
    if (!recording::from_cdr(cdr, scratch_)) return false;
    const auto it = writers_.find(partition_of(scratch_));
    if (it == writers_.end()) return false;
    PartitionWriter& w = *it->second;
    w.writer.write(scratch_);
    // Flow control by hand: every kAckEvery samples, wait until each
    // reliable reader has them all, so the writer's history (256, a
    // lossless stream's) never drops one a reader still needs. Best-effort
    // readers are not waited for. (Fast DDS's own, keep-all writers and
    // readers, hung a replay here: the writer waited for acknowledgements
    // that never came.)
    if (flow_control_ && ++w.unacknowledged >= ack_every_) {
      w.unacknowledged = 0;
      while (w.writer.native().wait_for_acknowledgments(eprosima::fastrtps::Duration_t(0, 100'000'000)) !=
                 ReturnCode_t::RETCODE_OK &&
             !stop.load()) {
      }
    }
    return true;
  }

 private:
  static constexpr int kAckEvery = 64;
  struct PartitionWriter {
    PartitionWriter(dds::Participant& participant, const dds::TopicQos& qos, const std::string& partition)
        : writer(participant, dds::Topic<T>::name, qos, dds::WriterEvents{}, partition) {}
    dds::Writer<T, typename dds::Topic<T>::PubSub> writer;
    int unacknowledged = 0;
  };
  bool flow_control_;
  int ack_every_;
  T scratch_;
  std::map<std::string, std::unique_ptr<PartitionWriter>> writers_;
};

bool wanted(const ReplayOptions& options, const std::string& topic) {
  return options.topics.empty() ||
         std::find(options.topics.begin(), options.topics.end(), topic) != options.topics.end();
}

// The partition of a recorded message (decoded for the topics that have
// partitions only); nullopt if it does not decode as its topic's type.
std::optional<std::string> partition_for(const std::string& topic, std::string_view cdr) {
  std::optional<std::string> out;
  recording::for_each_topic_type([&]<typename T>(const char*) {
    if (topic != dds::Topic<T>::name) return;
    if constexpr (dds::Topic<T>::per_corner_partition) {
      T m;
      if (recording::from_cdr(cdr, m)) out = partition_of(m);
    } else {
      out = std::string();
    }
  });
  return out;
}

std::unique_ptr<Publisher> make_publisher(dds::Participant& participant, const std::string& topic,
                                          const std::set<std::string>& partitions, const ReplayOptions& options) {
  std::unique_ptr<Publisher> out;
  recording::for_each_topic_type([&]<typename T>(const char*) {
    if (topic != dds::Topic<T>::name || out) return;
    auto timing = options.timing;
    timing.lossless_streams = timing.lossless_streams || options.fast;
    const auto qos = dds::Topic<T>::qos(timing);
    out = std::make_unique<TopicPublisher<T>>(participant, qos, partitions, options.fast);
  });
  return out;
}

}  // namespace

ReplayResult replay(dds::Participant& participant, const std::string& path, const ReplayOptions& options,
                    const std::atomic<bool>& stop) {
  ReplayResult r;
  // First pass: which writers (topic, partition) the recording needs, so
  // that every one is matched before its first message.
  std::map<std::string, std::set<std::string>> partitions;  // by topic
  std::uint64_t first_log = 0, last_log = 0;
  bool any = false;
  std::string bad;
  const auto scan = mcap::read_file(path, [&](const mcap::MessageView& m) {
    if (!wanted(options, m.channel->topic)) return true;
    std::string why;
    if (!recording::known_topic(m.channel->topic, why)) {
      ++r.skipped_topics[m.channel->topic];  // of another version or another domain: not ours to publish
      return true;
    }
    const auto partition = partition_for(m.channel->topic, m.data);
    if (!partition) {
      bad = m.channel->topic;
      return false;
    }
    partitions[m.channel->topic].insert(*partition);
    if (!any) first_log = m.log_time_ns;
    any = true;
    last_log = std::max(last_log, m.log_time_ns);
    return true;
  });
  if (!scan.complete && scan.messages == 0) {
    r.error = "'" + path + "': " + scan.stopped;
    return r;
  }
  if (!bad.empty()) {
    r.error = "'" + path + "': a " + bad + " message does not decode as its type";
    return r;
  }
  r.recorded_s = any ? 1e-9 * static_cast<double>(last_log - first_log) : 0;
  std::map<std::string, std::unique_ptr<Publisher>> publishers;
  for (const auto& [topic, in] : partitions) publishers[topic] = make_publisher(participant, topic, in, options);
  std::this_thread::sleep_for(options.discovery_wait);

  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  mcap::read_file(path, [&](const mcap::MessageView& m) {
    if (stop.load()) {
      r.interrupted = true;
      return false;
    }
    const std::string& topic = m.channel->topic;
    if (!wanted(options, topic) || r.skipped_topics.contains(topic)) return true;
    if (!options.fast && m.log_time_ns > first_log) {
      const auto due = start + std::chrono::nanoseconds(static_cast<std::int64_t>(
                                   static_cast<double>(m.log_time_ns - first_log) / options.rate));
      std::this_thread::sleep_until(due);
    }
    const auto it = publishers.find(topic);
    if (it == publishers.end() || !it->second || !it->second->publish(m.data, stop)) {
      bad = topic;
      return false;
    }
    ++r.published;
    ++r.per_topic[topic];
    return true;
  });
  r.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  if (!bad.empty()) {
    r.error = "'" + path + "': a " + bad + " message does not decode as its type";
    return r;
  }
  r.ok = true;
  return r;
}

}  // namespace suspension::replay
