#include "replay/replay_publisher.h"

#include "mcap/mcap_reader.h"
#include "recording/cdr.h"
#include "recording/topic_list.h"

#include <algorithm>
#include <memory>
#include <set>
#include <thread>
#include <utility>

namespace suspension::replay {
namespace {

class Publisher {
 public:
  virtual ~Publisher() = default;
  // False for bytes that are not the topic's type. A flow-controlled
  // writer (--fast) waits here for its slowest reliable reader, until
  // `stop`.
  virtual bool publish(std::string_view cdr, const std::atomic<bool>& stop) = 0;
};

template <typename T>
class TopicPublisher final : public Publisher {
 public:
  TopicPublisher(dds::Participant& participant, const dds::TopicQos& qos, const std::string& partition,
                 bool flow_control)
      : flow_control_(flow_control), writer_(participant, dds::Topic<T>::name, qos, dds::WriterEvents{}, partition) {}
  bool publish(std::string_view cdr, const std::atomic<bool>& stop) override {
    if (!recording::from_cdr(cdr, scratch_)) return false;
    writer_.write(scratch_);
    // Flow control by hand: every kAckEvery samples, wait until each
    // reliable reader has them all, so the writer's history (256, a
    // lossless stream's) never drops one a reader still needs. Best-effort
    // readers are not waited for. (Fast DDS's own, keep-all writers and
    // readers, hung a replay here: the writer waited for acknowledgements
    // that never came.)
    if (flow_control_ && ++unacknowledged_ >= kAckEvery) {
      unacknowledged_ = 0;
      while (writer_.native().wait_for_acknowledgments(eprosima::fastrtps::Duration_t(0, 100'000'000)) !=
                 ReturnCode_t::RETCODE_OK &&
             !stop.load()) {
      }
    }
    return true;
  }

 private:
  static constexpr int kAckEvery = 64;
  bool flow_control_;
  int unacknowledged_ = 0;
  T scratch_;
  dds::Writer<T, typename dds::Topic<T>::PubSub> writer_;
};

// The partition a message goes in: its corner's where the topic has them.
template <typename T>
std::string partition_of(std::string_view cdr) {
  if constexpr (dds::Topic<T>::per_corner_partition) {
    T m;
    if (recording::from_cdr(cdr, m)) return m.corner_id().to_string();
  }
  return {};
}

using Key = std::pair<std::string, std::string>;  // topic, partition

bool wanted(const ReplayOptions& options, const std::string& topic) {
  return options.topics.empty() ||
         std::find(options.topics.begin(), options.topics.end(), topic) != options.topics.end();
}

// The partition of a recorded message, and a publisher for a (topic,
// partition): by the topic's type.
std::string partition_for(const std::string& topic, std::string_view cdr) {
  std::string out;
  recording::for_each_topic_type([&]<typename T>(const char*) {
    if (topic == dds::Topic<T>::name) out = partition_of<T>(cdr);
  });
  return out;
}

std::unique_ptr<Publisher> make_publisher(dds::Participant& participant, const Key& key, const ReplayOptions& options) {
  std::unique_ptr<Publisher> out;
  recording::for_each_topic_type([&]<typename T>(const char*) {
    if (key.first != dds::Topic<T>::name || out) return;
    auto timing = options.timing;
    timing.lossless_streams = timing.lossless_streams || options.fast;
    const auto qos = dds::Topic<T>::qos(timing);
    out = std::make_unique<TopicPublisher<T>>(participant, qos, key.second, options.fast);
  });
  return out;
}

}  // namespace

ReplayResult replay(dds::Participant& participant, const std::string& path, const ReplayOptions& options,
                    const std::atomic<bool>& stop) {
  ReplayResult r;
  // First pass: which writers (topic, partition) the recording needs, so
  // that every one is matched before its first message.
  std::set<Key> keys;
  std::uint64_t first_log = 0, last_log = 0;
  bool any = false;
  const auto scan = mcap::read_file(path, [&](const mcap::MessageView& m) {
    if (!wanted(options, m.channel->topic)) return true;
    keys.emplace(m.channel->topic, partition_for(m.channel->topic, m.data));
    if (!any) first_log = m.log_time_ns;
    any = true;
    last_log = std::max(last_log, m.log_time_ns);
    return true;
  });
  if (!scan.complete && scan.messages == 0) {
    r.error = "'" + path + "': " + scan.stopped;
    return r;
  }
  r.recorded_s = any ? 1e-9 * static_cast<double>(last_log - first_log) : 0;
  std::map<Key, std::unique_ptr<Publisher>> publishers;
  for (const auto& key : keys) publishers[key] = make_publisher(participant, key, options);
  std::this_thread::sleep_for(options.discovery_wait);

  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  std::string bad;
  mcap::read_file(path, [&](const mcap::MessageView& m) {
    if (stop.load()) {
      r.interrupted = true;
      return false;
    }
    const std::string& topic = m.channel->topic;
    if (!wanted(options, topic)) return true;
    if (!options.fast && m.log_time_ns > first_log) {
      const auto due = start + std::chrono::nanoseconds(static_cast<std::int64_t>(
                                   static_cast<double>(m.log_time_ns - first_log) / options.rate));
      std::this_thread::sleep_until(due);
    }
    const auto it = publishers.find({topic, partition_for(topic, m.data)});
    if (it == publishers.end() || !it->second->publish(m.data, stop)) {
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
