// The raw Fast DDS round trip the distributed loop is measured against:
// the same payload (SensorSample out, DamperCommand back), the same topics,
// QoS and partition, but an echo instead of a corner service.
//   dds_pingpong peer               answers every FL sample, until SIGTERM
//   dds_pingpong ping N [RATE_HZ]   N round trips paced at RATE_HZ (1000),
//                                   prints p50 / p99 / max in microseconds
// Run it inside tools/netns-run (tools/bench/distributed-loop does).

#include "dds/participant.h"
#include "dds/topics.h"
#include "dds/wakeup.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace dds = suspension::dds;
using suspension::DamperCommand;
using suspension::SensorSample;
using Clock = std::chrono::steady_clock;
std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) {
  g_stop.store(true);
}

int peer() {
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  dds::Participant participant(dds::ParticipantOptions{.name = "pingpong-peer"});
  dds::TopicTiming timing{};
  dds::TopicWriter<DamperCommand> commands(participant, dds::Topic<DamperCommand>::name,
                                           dds::Topic<DamperCommand>::qos(timing));
  std::uint64_t counter = 0;
  // Answered on the delivering thread, as the corner node does.
  dds::ReaderEvents<SensorSample> events;
  events.on_data = [&](const SensorSample& s, const dds::SampleMeta&) {
    DamperCommand c;
    c.corner_id(s.corner_id());
    c.counter(++counter);
    c.answers_sequence(s.sequence_number());
    c.answers_sample_time_ns(s.sample_time_ns());
    c.damping_demand_nspm(1500);
    commands.write(c);
  };
  dds::TopicReader<SensorSample> samples(participant, dds::Topic<SensorSample>::name,
                                         dds::Topic<SensorSample>::qos(timing), events, "FL");
  while (!g_stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return 0;
}

int ping(int n, double rate_hz) {
  dds::Participant participant(dds::ParticipantOptions{.name = "pingpong-ping"});
  dds::TopicTiming timing{};
  dds::Wakeup wakeup;
  dds::TopicWriter<SensorSample> samples(participant, dds::Topic<SensorSample>::name,
                                         dds::Topic<SensorSample>::qos(timing), dds::WriterEvents{}, "FL");
  dds::TopicReader<DamperCommand> commands(participant, dds::Topic<DamperCommand>::name,
                                           dds::Topic<DamperCommand>::qos(timing),
                                           dds::ReaderEvents<DamperCommand>::waking([&] { wakeup.notify(); }));
  const auto give_up = Clock::now() + std::chrono::seconds(20);
  while ((samples.matched_readers() < 1 || commands.matched_writers() < 1) && Clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (samples.matched_readers() < 1) {
    std::fprintf(stderr, "dds_pingpong: no peer found\n");
    return 1;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  std::vector<double> rtt_us;
  rtt_us.reserve(static_cast<std::size_t>(n));
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / rate_hz));
  const auto start = Clock::now();
  int lost = 0;
  for (int i = 1; i <= n; ++i) {
    std::this_thread::sleep_until(start + period * i);
    SensorSample s;
    s.corner_id("FL");
    s.sequence_number(static_cast<std::uint64_t>(i));
    s.sample_time_ns(i);
    s.validity(5);
    const auto sent = Clock::now();
    samples.write(s);
    bool answered = false;
    const auto timeout = sent + std::chrono::milliseconds(50);
    while (!answered && Clock::now() < timeout) {
      commands.take([&](const DamperCommand& c, const dds::SampleMeta&) {
        if (c.answers_sequence() == static_cast<std::uint64_t>(i)) answered = true;
      });
      if (!answered) wakeup.wait_until(timeout);
    }
    if (answered)
      rtt_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - sent).count());
    else
      ++lost;
  }
  std::sort(rtt_us.begin(), rtt_us.end());
  auto at = [&](double p) { return rtt_us.empty() ? 0.0 : rtt_us[static_cast<std::size_t>(p * (rtt_us.size() - 1))]; };
  std::printf("raw ping-pong: %zu round trips at %.0f Hz: p50 %.0f us, p99 %.0f us, max %.0f us, lost %d\n",
              rtt_us.size(), rate_hz, at(0.5), at(0.99), rtt_us.empty() ? 0.0 : rtt_us.back(), lost);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  try {
    if (mode == "peer") return peer();
    if (mode == "ping") return ping(argc > 2 ? std::stoi(argv[2]) : 10000, argc > 3 ? std::stod(argv[3]) : 1000.0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dds_pingpong: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr, "usage: dds_pingpong peer | ping N [RATE_HZ]\n");
  return 2;
}
