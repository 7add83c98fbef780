#include "record/bus_recorder.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <thread>

namespace suspension::record {
namespace {

template <typename T>
class TopicTap final : public BusRecorder::Tap {
 public:
  TopicTap(dds::Participant& participant, const dds::TopicQos& qos, const std::string& partition, dds::Wakeup& wakeup)
      : reader_(participant, dds::Topic<T>::name, qos, events(wakeup), partition) {}

  std::uint64_t drain(recording::BusRecording& recording) override {
    return static_cast<std::uint64_t>(reader_.take(
        [&](const T& message, const dds::SampleMeta& meta) { recording.write(message, meta.reception_timestamp_ns); }));
  }
  const char* topic() const override { return dds::Topic<T>::name; }
  int matched() const override { return matched_.load(); }

 private:
  dds::ReaderEvents<T> events(dds::Wakeup& wakeup) {
    auto e = dds::ReaderEvents<T>::waking([&wakeup] { wakeup.notify(); });
    e.on_matched = [this](int count) { matched_.store(count); };
    return e;
  }
  std::atomic<int> matched_{0};
  dds::Reader<T, typename dds::Topic<T>::PubSub> reader_;
};

}  // namespace

BusRecorder::BusRecorder(dds::Participant& participant, recording::BusRecording& recording,
                         const RecorderOptions& options)
    : recording_(recording), options_(options) {
  recording::for_each_topic_type([&]<typename T>(const char*) {
    if (!recording_.records(dds::Topic<T>::name)) return;
    auto qos = dds::Topic<T>::qos(options_.timing);
    // Every message, not the newest: a latched topic's reader kept one
    // (its writers' depth) and lost a VehicleFaultState that came before
    // the recorder had taken the one before it (a fast replay, 18 of 19 in
    // a CI run). History depth is not matched QoS; a late joiner still gets
    // what the writer keeps (one per instance). Keep-all readers stay so.
    if (qos.kind != dds::TopicQos::Kind::kReliable || qos.depth > 0) qos.with_depth(options_.history_depth);
    // The default partition (most topics) and every named one (the
    // per-corner streams).
    for (const char* partition : {"", "*"}) {
      taps_.push_back(std::make_unique<TopicTap<T>>(participant, qos, partition, wakeup_));
    }
  });
}

BusRecorder::~BusRecorder() = default;

void BusRecorder::drain_all() {
  for (auto& tap : taps_) tap->drain(recording_);
}

void BusRecorder::run(const std::atomic<bool>& stop) {
  using Clock = std::chrono::steady_clock;
  auto next_flush = Clock::now() + options_.flush_period;
  while (!stop.load()) {
    wakeup_.wait_for(std::chrono::milliseconds(100));
    drain_all();
    // In batches: woken for every arrival (8600 a second from the sedan),
    // the thread took 26-29 % of a core looking into twenty readers each
    // time. What arrives meanwhile waits in the readers' histories.
    std::this_thread::sleep_for(options_.batch_period);
    if (Clock::now() >= next_flush) {
      recording_.flush();
      next_flush = Clock::now() + options_.flush_period;
    }
  }
  drain_all();
}

std::map<std::string, int> BusRecorder::matched() const {
  std::map<std::string, int> out;
  for (const auto& tap : taps_) out[tap->topic()] += tap->matched();
  return out;
}

}  // namespace suspension::record
