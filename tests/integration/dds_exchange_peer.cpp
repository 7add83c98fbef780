// The "corner" side of the exchange test: answers every SensorSample with a
// DamperCommand naming the sample it answers, and runs until killed.
//   dds_exchange_peer CORNER_ID

#include "exchange_topics.h"

#include <csignal>
#include <cstdio>
#include <string>
#include <thread>

namespace suspension::test {
namespace {
volatile std::sig_atomic_t stop_requested = 0;
void on_signal(int) {
  stop_requested = 1;
}
}  // namespace

int run_peer(const std::string& corner) {
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  try {
    dds::Participant participant(dds::ParticipantOptions{.name = "exchange_peer"});
    dds::Writer<DamperCommand, DamperCommandPubSubType> commands(participant, test::kCommandTopic,
                                                                 test::exchange_qos());
    unsigned long long counter = 0;
    unsigned long long expected = 1;
    unsigned long long out_of_order = 0;
    // Taken on this thread, never answered from inside the listener: a
    // reliable write that waits for acknowledgements would block the very
    // receive thread that must deliver them.
    dds::Reader<SensorSample, SensorSamplePubSubType> samples(participant, test::kSensorTopic, test::exchange_qos());
    while (stop_requested == 0) {
      const int taken = samples.take([&](const SensorSample& sample, const dds::SampleMeta&) {
        if (sample.sequence_number() != expected) ++out_of_order;
        expected = sample.sequence_number() + 1;
        DamperCommand command;
        command.corner_id(sample.corner_id());
        command.counter(++counter);
        command.answers_sequence(sample.sequence_number());
        command.answers_sample_time_ns(sample.sample_time_ns());
        command.mode(ACTUATOR_NORMAL);
        command.damping_demand_nspm(1000.0 + static_cast<double>(sample.sequence_number() % 1000));
        while (!commands.write(command) && stop_requested == 0) std::this_thread::yield();
      });
      if (taken == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    std::printf("peer %s: answered %llu, out of order %llu\n", corner.c_str(), counter, out_of_order);
    return out_of_order == 0 ? 0 : 3;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "dds_exchange_peer: %s\n", error.what());
    return 2;
  }
}

}  // namespace suspension::test

int main(int argc, char** argv) {
  return suspension::test::run_peer(argc > 1 ? argv[1] : "FL");
}
