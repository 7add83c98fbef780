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
  virtual bool publish(std::string_view cdr) = 0;
};

template <typename T>
class TopicPublisher final : public Publisher {
 public:
  TopicPublisher(dds::Participant& participant, const dds::TopicQos& qos, const std::string& partition)
      : writer_(participant, dds::Topic<T>::name, qos, dds::WriterEvents{}, partition) {}
  bool publish(std::string_view cdr) override {
    if (!recording::from_cdr(cdr, scratch_)) return false;
    writer_.write(scratch_);
    return true;
  }

 private:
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
    auto qos = dds::Topic<T>::qos(timing);
    if (qos.kind == dds::TopicQos::Kind::kStream && options.fast) qos.with_depth(256);
    out = std::make_unique<TopicPublisher<T>>(participant, qos, key.second);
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
    if (it == publishers.end() || !it->second->publish(m.data)) {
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
