// Two processes over the default profile, inside the private namespace:
// thousands of SensorSample -> DamperCommand exchanges with nothing lost on
// the reliable topic, then the peer is SIGKILLed and the liveliness-lost
// callback must be seen.
//   dds_exchange_test --peer PATH [gtest flags]

#include "exchange_topics.h"
#include "process.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstring>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace suspension::test {
namespace {

std::string g_peer_path;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

// The test's own side: the "vehicle".
struct VehicleSide {
  std::mutex mutex;
  std::condition_variable changed;
  std::vector<unsigned long long> answered;  // answers_sequence in arrival order
  int alive_writers = 0;
  std::optional<Clock::time_point> lost_at;  // first not-alive increase
  std::optional<Clock::time_point> deadline_missed_at;
  std::string deadline_missed_corner;

  dds::Participant participant{dds::ParticipantOptions{.name = "exchange_test"}};
  dds::Writer<SensorSample, SensorSamplePubSubType> samples{participant, kSensorTopic, exchange_qos()};
  dds::Reader<DamperCommand, DamperCommandPubSubType> commands{participant, kCommandTopic, exchange_qos(), events()};

  dds::ReaderEvents<DamperCommand> events() {
    dds::ReaderEvents<DamperCommand> e;
    e.on_data = [this](const DamperCommand& command, const dds::SampleMeta&) {
      std::lock_guard lock(mutex);
      answered.push_back(command.answers_sequence());
      changed.notify_all();
    };
    e.on_deadline_missed = [this](const DamperCommand& key, std::uint32_t) {
      std::lock_guard lock(mutex);
      if (!deadline_missed_at) {
        deadline_missed_at = Clock::now();
        deadline_missed_corner = key.corner_id();
      }
      changed.notify_all();
    };
    e.on_liveliness_changed = [this](const dds::LivelinessChange& change) {
      std::lock_guard lock(mutex);
      alive_writers = change.alive_count;
      if (change.not_alive_count_change > 0 && !lost_at) lost_at = Clock::now();
      changed.notify_all();
    };
    return e;
  }

  template <typename Predicate>
  bool wait_for(std::chrono::milliseconds timeout, Predicate predicate) {
    std::unique_lock lock(mutex);
    return changed.wait_for(lock, timeout, predicate);
  }
};

bool wait_matched(VehicleSide& side, std::chrono::milliseconds timeout) {
  const auto until = Clock::now() + timeout;
  while (Clock::now() < until) {
    if (side.samples.matched_readers() > 0 && side.commands.matched_writers() > 0) return true;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

TEST(DdsExchange, ThousandsOfSamplesNothingLostThenLivelinessLostOnKill) {
  ASSERT_FALSE(g_peer_path.empty()) << "run with --peer PATH";
  ChildProcess peer({g_peer_path, "FL"});
  VehicleSide side;
  ASSERT_TRUE(wait_matched(side, 15s)) << "peer not discovered over the default profile";

  constexpr unsigned long long kSamples = 4000;
  const auto start = Clock::now();
  for (unsigned long long seq = 1; seq <= kSamples; ++seq) {
    SensorSample sample;
    sample.corner_id("FL");
    sample.sequence_number(seq);
    sample.sample_time_ns(static_cast<long long>(seq) * 1'000'000);
    sample.body_accel_mps2(0.01 * static_cast<double>(seq % 100));
    sample.wheel_accel_mps2(std::nan(""));
    sample.deflection_m(0.001);
    sample.validity(SENSOR_BODY_ACCEL_VALID | SENSOR_DEFLECTION_VALID);
    const auto give_up = Clock::now() + 5s;
    while (!side.samples.write(sample)) {
      ASSERT_LT(Clock::now(), give_up) << "writer blocked at sample " << seq;
    }
  }
  ASSERT_TRUE(side.wait_for(30s, [&] { return side.answered.size() >= kSamples; }))
      << "answers received: " << side.answered.size() << " of " << kSamples;
  const double exchange_s = std::chrono::duration<double>(Clock::now() - start).count();
  {
    std::lock_guard lock(side.mutex);
    ASSERT_EQ(side.answered.size(), kSamples);
    for (unsigned long long i = 0; i < kSamples; ++i) {
      ASSERT_EQ(side.answered[i], i + 1) << "answer " << i << " out of order or missing";
    }
    EXPECT_EQ(side.alive_writers, 1);
  }
  std::printf("exchange: %llu samples answered in %.3f s (%.0f round trips/s)\n", kSamples, exchange_s,
              static_cast<double>(kSamples) / exchange_s);

  // The peer is alive but has nothing more to answer: the per-instance
  // deadline names the corner that went quiet.
  const auto quiet_since = Clock::now();
  ASSERT_TRUE(side.wait_for(3s, [&] { return side.deadline_missed_at.has_value(); })) << "no deadline missed";
  {
    std::lock_guard lock(side.mutex);
    EXPECT_EQ(side.deadline_missed_corner, "FL");
    EXPECT_FALSE(side.lost_at.has_value()) << "a quiet writer is not a lost one";
    std::printf("deadline missed for corner %s %.0f ms after the last answer (deadline 200 ms)\n",
                side.deadline_missed_corner.c_str(),
                std::chrono::duration<double, std::milli>(*side.deadline_missed_at - quiet_since).count());
  }

  const auto killed_at = Clock::now();
  peer.kill(SIGKILL);
  EXPECT_EQ(peer.wait(), 128 + SIGKILL);
  ASSERT_TRUE(side.wait_for(5s, [&] { return side.lost_at.has_value(); })) << "liveliness loss never reported";
  const double detect_ms = std::chrono::duration<double, std::milli>(*side.lost_at - killed_at).count();
  std::printf("liveliness lost reported %.0f ms after SIGKILL (lease 300 ms)\n", detect_ms);
  // Not before the lease could have run out, and not long after it.
  EXPECT_GT(detect_ms, 100.0);
  EXPECT_LT(detect_ms, 1500.0);
}

}  // namespace
}  // namespace suspension::test

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--peer") == 0) suspension::test::g_peer_path = argv[i + 1];
  }
  return RUN_ALL_TESTS();
}
