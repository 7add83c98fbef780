#pragma once
// A typed DataReader with the system's QoS. Samples reach the caller either
// through `on_data` (on a Fast DDS thread, as they arrive) or by `take()`
// from the caller's own thread (lockstep loops); events (matched, deadline
// missed per instance, liveliness changed) as plain callbacks.
//
// Never block in on_data (in particular, never write to a reliable topic
// and wait there): it runs on the receive thread that also delivers the
// acknowledgements such a write waits for. Hand the sample to your own
// thread, or use take() from it.

#include "dds/participant.h"
#include "dds/qos.h"

#include "bus/writer_follower.h"
#include "log/log_throttle.h"

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace suspension::dds {

// What the middleware says about one sample.
struct SampleMeta {
  std::int64_t source_timestamp_ns = 0;  // writer's clock when written
  std::int64_t reception_timestamp_ns = 0;
  eprosima::fastrtps::rtps::GUID_t writer;  // which writer sent it
};

// A writer's GUID as the bus rules see it (common/bus): prefix, then entity.
inline bus::WriterId writer_id(const eprosima::fastrtps::rtps::GUID_t& guid) {
  bus::WriterId id{};
  for (std::size_t i = 0; i < 12; ++i) id[i] = guid.guidPrefix.value[i];
  for (std::size_t i = 0; i < 4; ++i) id[12 + i] = guid.entityId.value[i];
  return id;
}

// The GUID as Fast DDS prints it, for a log line naming a refused writer.
inline std::string writer_name(const bus::WriterId& id) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < id.size(); ++i) {
    if (i == 12) {
      out += '|';
    } else if (i > 0) {
      out += '.';
    }
    out += kHex[id[i] >> 4];
    out += kHex[id[i] & 15];
  }
  return out;
}

struct LivelinessChange {
  int alive_count = 0;      // writers alive now
  int not_alive_count = 0;  // writers matched but not alive now
  int alive_count_change = 0;
  int not_alive_count_change = 0;
};

template <typename T>
struct ReaderEvents {
  std::function<void(const T&, const SampleMeta&)> on_data;  // absent: use take()
  // Without on_data: told that samples wait for take() (wake your thread;
  // do not take here).
  std::function<void()> on_available;
  std::function<void(int current_count)> on_matched;  // writers matched now
  // The instance (only its key fields are meaningful) whose deadline passed.
  std::function<void(const T& key, std::uint32_t total_count)> on_deadline_missed;
  std::function<void(const LivelinessChange&)> on_liveliness_changed;
  // A sample refused before it was handed over (its corner is not its
  // writer's partition), said in a sentence; called for the first ten and
  // then every tenfold, with the count.
  std::function<void(const std::string& why)> on_refused;

  // The same events, refusals said through `report`.
  ReaderEvents with_refusals(std::function<void(const std::string& why)> report) && {
    on_refused = std::move(report);
    return std::move(*this);
  }

  // Every sample handed to `on_data` on the middleware's thread.
  static ReaderEvents delivering(std::function<void(const T&, const SampleMeta&)> on_data) {
    ReaderEvents e;
    e.on_data = std::move(on_data);
    return e;
  }
  // Events that only wake the owner's thread (it takes the samples), and
  // optionally report missed deadlines.
  // `wake` is moved below; clang-tidy 14 misses the move of a non-dependent
  // parameter in a class template.
  // NOLINTNEXTLINE(performance-unnecessary-value-param)
  static ReaderEvents waking(std::function<void()> wake,
                             std::function<void(const T& key, std::uint32_t total_count)> deadline = {}) {
    ReaderEvents e;
    e.on_available = std::move(wake);
    e.on_deadline_missed = std::move(deadline);
    return e;
  }
};

// The key of each instance a reader has seen, by instance handle: Fast DDS
// 2.9's DataReader::get_key_value does not fill the key in, and a deadline
// report must say which corner went quiet. A handful of instances (one per
// corner): a short vector, searched linearly, grown only on a new instance.
template <typename T>
class InstanceKeys {
 public:
  void remember(const eprosima::fastrtps::rtps::InstanceHandle_t& handle, const T& sample) {
    std::lock_guard lock(mutex_);
    for (const auto& entry : keys_) {
      if (entry.first == handle) return;
    }
    keys_.emplace_back(handle, sample);
  }
  // A sample of that instance (only its key fields are meaningful).
  bool find(const eprosima::fastrtps::rtps::InstanceHandle_t& handle, T& key) const {
    std::lock_guard lock(mutex_);
    for (const auto& entry : keys_) {
      if (entry.first == handle) {
        key = entry.second;
        return true;
      }
    }
    return false;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<std::pair<eprosima::fastrtps::rtps::InstanceHandle_t, T>> keys_;
};

// A reader of every corner's partition ("*") takes a corner's message only
// from a writer in that corner's partition: a writer FR's permissions let
// publish in FR only (docs/security.md) cannot speak for FL by naming FL in
// the message. A writer not discovered yet (or of this participant) cannot
// be told apart and is let through to the receivers' own rules.
template <typename T>
class CornerPartitionCheck {
 public:
  CornerPartitionCheck(const Participant& participant, const std::string& topic_name, bool enabled,
                       std::function<void(const std::string&)> report)
      : participant_(participant), topic_(topic_name), enabled_(enabled), report_(std::move(report)) {}

  bool admits(const T& sample, const SampleMeta& meta) {
    if constexpr (requires { sample.corner_id(); }) {
      if (!enabled_) return true;
      const std::string corner = sample.corner_id().to_string();  // a corner id: short-string buffer, no heap
      if (participant_.writer_in_partition(meta.writer, corner).value_or(true)) return true;
      const std::uint64_t n = ++refused_;
      if (report_ && log::worth_logging(n)) {
        report_(topic_ + " for " + corner + " from writer " + writer_name(writer_id(meta.writer)) + " in partition " +
                participant_.writer_partition_names(meta.writer) + ": refused, not that corner's partition (" +
                std::to_string(n) + " so far)");
      }
      return false;
    } else {
      (void)sample, (void)meta;
      return true;
    }
  }
  std::uint64_t refused() const { return refused_.load(); }

 private:
  const Participant& participant_;
  std::string topic_;
  bool enabled_;
  std::function<void(const std::string&)> report_;
  std::atomic<std::uint64_t> refused_{0};
};

template <typename T, typename PubSubType>
class Reader {
 public:
  // `partition`: "" the default one, a corner's id, "*" every named one.
  Reader(Participant& participant, const std::string& topic_name, const TopicQos& qos, ReaderEvents<T> events = {},
         const std::string& partition = "")
      : check_(participant, topic_name, partition == "*", events.on_refused), listener_(std::move(events), check_) {
    auto* topic = participant.template topic<PubSubType>(topic_name);
    subscriber_ = &participant.subscriber(partition);
    reader_ =
        subscriber_->create_datareader(topic, qos.reader_qos(), &listener_, eprosima::fastdds::dds::StatusMask::all());
    if (reader_ == nullptr) throw DdsError("cannot create a reader on topic '" + topic_name + "'");
  }
  ~Reader() {
    if (reader_ != nullptr) {
      reader_->set_listener(nullptr);
      subscriber_->delete_datareader(reader_);
    }
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // Takes every sample waiting, oldest first; returns how many. Only for
  // readers made without on_data.
  template <typename Visitor>
  int take(Visitor&& visit) {
    int count = 0;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader_->take_next_sample(&scratch_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const SampleMeta meta = to_meta(info);
      if (!check_.admits(scratch_, meta)) continue;
      listener_.keys.remember(info.instance_handle, scratch_);
      visit(static_cast<const T&>(scratch_), meta);
      ++count;
    }
    return count;
  }

  int matched_writers() const { return listener_.matched.load(); }
  // Samples refused because their corner was not their writer's partition.
  std::uint64_t refused_foreign_partition() const { return check_.refused(); }

  eprosima::fastdds::dds::DataReader& native() { return *reader_; }

 private:
  static SampleMeta to_meta(const eprosima::fastdds::dds::SampleInfo& info) {
    SampleMeta meta;
    meta.source_timestamp_ns = info.source_timestamp.to_ns();
    meta.reception_timestamp_ns = info.reception_timestamp.to_ns();
    meta.writer = eprosima::fastrtps::rtps::iHandle2GUID(info.publication_handle);
    return meta;
  }

  class Listener final : public eprosima::fastdds::dds::DataReaderListener {
   public:
    Listener(ReaderEvents<T> events, CornerPartitionCheck<T>& check) : events_(std::move(events)), check_(check) {}

    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
      if (!events_.on_data) {  // the owner calls take()
        if (events_.on_available) events_.on_available();
        return;
      }
      eprosima::fastdds::dds::SampleInfo info;
      while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        const SampleMeta meta = to_meta(info);
        if (!check_.admits(sample_, meta)) continue;
        keys.remember(info.instance_handle, sample_);
        events_.on_data(sample_, meta);
      }
    }
    void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                                 const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override {
      matched.store(status.current_count);
      if (events_.on_matched) events_.on_matched(status.current_count);
    }
    void on_requested_deadline_missed(eprosima::fastdds::dds::DataReader*,
                                      const eprosima::fastdds::dds::RequestedDeadlineMissedStatus& status) override {
      if (!events_.on_deadline_missed) return;
      T key{};
      keys.find(status.last_instance_handle, key);  // unseen instance: an empty key
      events_.on_deadline_missed(key, static_cast<std::uint32_t>(status.total_count));
    }
    void on_liveliness_changed(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::LivelinessChangedStatus& status) override {
      if (!events_.on_liveliness_changed) return;
      events_.on_liveliness_changed(LivelinessChange{status.alive_count, status.not_alive_count,
                                                     status.alive_count_change, status.not_alive_count_change});
    }

    std::atomic<int> matched{0};
    InstanceKeys<T> keys;

   private:
    ReaderEvents<T> events_;
    CornerPartitionCheck<T>& check_;
    T sample_{};  // reused: no allocation per sample for bounded types
  };

  CornerPartitionCheck<T> check_;
  Listener listener_;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  T scratch_{};
};

}  // namespace suspension::dds
