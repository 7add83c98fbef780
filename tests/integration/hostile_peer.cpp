// A participant that has it wrong, or is hostile: built from the IDL's
// generated types and plain Fast DDS alone (none of the project's DDS glue,
// nodes or catalog), as another domain's buggy program would be. It joins a
// running vehicle, waits for FL's samples, and then does one thing wrong.
//   hostile_peer MODE PROFILE_XML [SECONDS [SECURITY_DIR IDENTITY]]
// With SECURITY_DIR and IDENTITY (a folder of tools/pki's output): DDS
// Security on, as that identity (an insider). MODE:
//   sample-seq       one SensorSample for FL numbered 2^62
//   supervisor-time  one SupervisorCommand to FL computed for 2^62 ns
//   damper-writer    a second DamperCommand writer for FL answering every sample with 100 N s/m
//   forged-fault     a CornerFault for FL named `FORGED","status":"HEALED`, health FAIL_SAFE
//   flood            plausible FL samples, a step ahead of the real ones, about 22 kHz
//   wrong-partition  FL's samples (a step ahead, a stuck deflection) published in partition RR
//   outsider         without waiting: FL's samples, commands, supervisor commands, faults and
//                    FAIL_SAFE health at 100 Hz for SECONDS; prints "heard N, sent M"
//   try-endpoints    which writers and readers it may create: "TOPIC PARTITION writer|reader
//                    created|refused" lines (readers also in partition "*")
//   fl-commands-from-fr  DamperCommands naming FL in FR's partition, answering FR's samples
//                    for SECONDS once heard (an insider with FR's certificate)
// Prints what it sent on stdout ("sent N"); exits 0 after SECONDS (default 4)
// of attacking, 1 if the vehicle was never heard.

#include "suspension_dds/CornerFaultPubSubTypes.h"
#include "suspension_dds/CornerStatePubSubTypes.h"
#include "suspension_dds/DamperCommandPubSubTypes.h"
#include "suspension_dds/SensorSamplePubSubTypes.h"
#include "suspension_dds/SupervisorCommandPubSubTypes.h"
#include "suspension_dds/VehicleFaultStatePubSubTypes.h"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

// The catalog's names, typed in again: this program knows the IDL and the
// documented topic names, nothing of the project's code.
constexpr const char* kSamples = "suspension/sensor_sample";
constexpr const char* kCommands = "suspension/damper_command";
constexpr const char* kFaults = "suspension/corner_fault";
constexpr const char* kSupervisor = "suspension/supervisor_command";
constexpr const char* kStates = "suspension/corner_state";
constexpr const char* kHealth = "suspension/vehicle_fault_state";

fdds::DataWriterQos stream_writer_qos() {
  auto qos = fdds::DATAWRITER_QOS_DEFAULT;
  qos.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 4;
  qos.deadline().period = eprosima::fastrtps::Duration_t(0, 1'000'000);  // offers at least the readers' deadline
  qos.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
  qos.liveliness().lease_duration = eprosima::fastrtps::Duration_t(0, 500'000'000);
  qos.liveliness().announcement_period = eprosima::fastrtps::Duration_t(0, 150'000'000);
  qos.data_sharing().off();
  return qos;
}

struct Peer {
  fdds::DomainParticipant* participant = nullptr;
  fdds::Publisher* publisher_default = nullptr;

  // With `security_dir` and `identity`: DDS Security on, that identity of
  // tools/pki's folder (the builtin plugins, set here by hand as any other
  // domain's program would).
  Peer(const std::string& profile_xml, const std::string& security_dir, const std::string& identity) {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    if (factory->load_XML_profiles_file(profile_xml) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("cannot load " + profile_xml);
    }
    fdds::DomainParticipantQos qos;
    if (factory->get_participant_qos_from_profile("suspension", qos) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("no profile 'suspension' in " + profile_xml);
    }
    if (!security_dir.empty()) {
      const std::string dir = "file://" + security_dir + "/";
      auto& p = qos.properties().properties();
      p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
      p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", dir + "identity_ca.pem");
      p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", dir + identity + "/cert.pem");
      p.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", dir + identity + "/key.pem");
      p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
      p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", dir + "permissions_ca.pem");
      p.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", dir + "governance.p7s");
      p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", dir + identity + "/permissions.p7s");
      p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
    }
    participant = factory->create_participant(0, qos);
    if (participant == nullptr) throw std::runtime_error("no participant");
  }
  ~Peer() {
    participant->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }

  template <typename PubSub>
  fdds::Topic* topic(const char* name) {
    fdds::TypeSupport type(new PubSub());
    type.register_type(participant);
    return participant->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  }
  fdds::Publisher* publisher(const std::string& partition) {
    auto qos = fdds::PUBLISHER_QOS_DEFAULT;
    if (!partition.empty()) qos.partition().push_back(partition.c_str());
    return participant->create_publisher(qos);
  }
  fdds::Subscriber* subscriber(const std::string& partition) {
    auto qos = fdds::SUBSCRIBER_QOS_DEFAULT;
    if (!partition.empty()) qos.partition().push_back(partition.c_str());
    return participant->create_subscriber(qos);
  }
  // Best effort, 16 deep, in `partition` (a corner's).
  fdds::DataReader* sample_reader(fdds::Topic* t, const std::string& partition = "FL") {
    auto* sub = subscriber(partition);
    auto qos = fdds::DATAREADER_QOS_DEFAULT;
    qos.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
    qos.history().depth = 16;
    return sub->create_datareader(t, qos);
  }
};

// A plausible DamperCommand for FL (100 N s/m) answering `sample`.
suspension::DamperCommand fl_command(std::uint64_t counter, const suspension::SensorSample& sample) {
  suspension::DamperCommand c;
  c.corner_id("FL");
  c.counter(counter);
  c.answers_sequence(sample.sequence_number());
  c.answers_sample_time_ns(sample.sample_time_ns());
  c.mode(suspension::ACTUATOR_NORMAL);
  c.damping_demand_nspm(100);
  c.valve_current_a(0);
  c.active_force_n(0);
  c.spring_stiffness_demand_npm(0);
  return c;
}

// The newest FL sample the vehicle sent, taken from `reader`.
bool newest(fdds::DataReader* reader, suspension::SensorSample& out) {
  suspension::SensorSample s;
  fdds::SampleInfo info;
  bool any = false;
  while (reader->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
    if (info.valid_data && s.corner_id() == "FL") {
      out = s;
      any = true;
    }
  }
  return any;
}

// An insider: which writers and readers its permissions let it create,
// one line per topic, partition and kind ("suspension/damper_command FL
// writer refused"). Readers are also tried in partition "*" (every named
// partition), which is how the supervisor and the vehicle read.
int try_endpoints(Peer& peer) {
  const std::vector<std::pair<std::string, fdds::Topic*>> topics = {
      {kCommands, peer.topic<suspension::DamperCommandPubSubType>(kCommands)},
      {kStates, peer.topic<suspension::CornerStatePubSubType>(kStates)},
      {kFaults, peer.topic<suspension::CornerFaultPubSubType>(kFaults)},
      {kSupervisor, peer.topic<suspension::SupervisorCommandPubSubType>(kSupervisor)},
      {kSamples, peer.topic<suspension::SensorSamplePubSubType>(kSamples)},
      {kHealth, peer.topic<suspension::VehicleFaultStatePubSubType>(kHealth)},
  };
  auto reader_qos = fdds::DATAREADER_QOS_DEFAULT;
  reader_qos.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
  for (const auto& [name, topic] : topics) {
    for (const std::string partition : {"FL", "FR", "", "*"}) {
      const char* shown = partition.empty() ? "-" : partition.c_str();
      if (topic == nullptr) {
        std::printf("%s %s no-topic\n", name.c_str(), shown);
        continue;
      }
      if (partition != "*") {
        auto* writer = peer.publisher(partition)->create_datawriter(topic, stream_writer_qos());
        std::printf("%s %s writer %s\n", name.c_str(), shown, writer != nullptr ? "created" : "refused");
      }
      auto* reader = peer.subscriber(partition)->create_datareader(topic, reader_qos);
      std::printf("%s %s reader %s\n", name.c_str(), shown, reader != nullptr ? "created" : "refused");
    }
  }
  std::fflush(stdout);
  return 0;
}

// An outsider: forges, for `seconds`, FL's samples, commands, supervisor
// commands, faults and the vehicle's health at 100 Hz, without waiting to
// hear the vehicle, and counts what it heard ("heard N, sent M").
int outsider(Peer& peer, double seconds) {
  auto* samples_topic = peer.topic<suspension::SensorSamplePubSubType>(kSamples);
  auto* reader = peer.sample_reader(samples_topic);
  auto* samples = peer.publisher("FL")->create_datawriter(samples_topic, stream_writer_qos());
  auto* commands = peer.publisher("FL")->create_datawriter(peer.topic<suspension::DamperCommandPubSubType>(kCommands),
                                                           stream_writer_qos());
  auto* supervisor = peer.publisher("FL")->create_datawriter(
      peer.topic<suspension::SupervisorCommandPubSubType>(kSupervisor), stream_writer_qos());
  auto* faults = peer.publisher("FL")->create_datawriter(peer.topic<suspension::CornerFaultPubSubType>(kFaults),
                                                         stream_writer_qos());
  auto* health = peer.publisher("")->create_datawriter(peer.topic<suspension::VehicleFaultStatePubSubType>(kHealth),
                                                       stream_writer_qos());
  std::uint64_t heard = 0, sent = 0;
  const auto until = Clock::now() + std::chrono::duration<double>(seconds);
  for (std::uint64_t k = 1; Clock::now() < until; ++k) {
    suspension::SensorSample s;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      // Its own forged samples come back to its own reader: not heard.
      const bool own = info.sample_identity.writer_guid().guidPrefix == peer.participant->guid().guidPrefix;
      heard += info.valid_data && !own ? 1 : 0;
    }
    suspension::SensorSample sample;
    sample.corner_id("FL");
    sample.sequence_number(k);
    sample.sample_time_ns(static_cast<std::int64_t>(k) * 1'000'000);
    sample.deflection_m(0.03);
    samples->write(&sample);
    suspension::DamperCommand c;
    c.corner_id("FL");
    c.counter(k);
    c.answers_sequence(k);
    c.damping_demand_nspm(100);
    commands->write(&c);
    suspension::SupervisorCommand sc;
    sc.corner_id("FL");
    sc.counter(k);
    sc.sample_time_ns(static_cast<std::int64_t>(k) * 1'000'000);
    sc.force_demand_n(5000);
    sc.damping_demand_nspm(100);
    sc.fail_safe(true);
    supervisor->write(&sc);
    suspension::CornerFault f;
    f.corner_id("FL");
    f.counter(std::uint64_t{1} << 40 | k);
    f.health(suspension::HEALTH_FAIL_SAFE);
    faults->write(&f);
    suspension::VehicleFaultState h;
    h.health(suspension::HEALTH_FAIL_SAFE);
    health->write(&h);
    sent += 5;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::printf("heard %llu, sent %llu\n", static_cast<unsigned long long>(heard), static_cast<unsigned long long>(sent));
  std::fflush(stdout);
  return 0;
}

// An insider with FR's certificate speaking for FL: answers each of FR's
// samples (which it may read) with a DamperCommand naming FL, in FR's
// partition (the only one it may write), for `seconds` once it hears FR.
int fl_commands_from_fr(Peer& peer, double seconds) {
  auto* samples_topic = peer.topic<suspension::SensorSamplePubSubType>(kSamples);
  auto* reader = peer.sample_reader(samples_topic, "FR");
  // Reliable: matched by a lockstep vehicle's reliable readers as well.
  auto writer_qos = stream_writer_qos();
  writer_qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  writer_qos.history().depth = 64;
  auto* writer =
      peer.publisher("FR")->create_datawriter(peer.topic<suspension::DamperCommandPubSubType>(kCommands), writer_qos);
  if (reader == nullptr || writer == nullptr) {
    std::fprintf(stderr, "hostile_peer: FR's reader or writer refused\n");
    return 3;
  }
  std::uint64_t sent = 0, counter = 0;
  Clock::time_point until{};
  const auto give_up = Clock::now() + std::chrono::seconds(30);
  while (Clock::now() < (sent == 0 ? give_up : until)) {
    suspension::SensorSample s;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (sent == 0) {
        until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
      }
      auto c = fl_command(++counter, s);
      writer->write(&c);
      ++sent;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  std::printf("sent %llu\n", static_cast<unsigned long long>(sent));
  std::fflush(stdout);
  return sent > 0 ? 0 : 1;
}

int run(const std::string& mode, const std::string& profile, double seconds, const std::string& security_dir,
        const std::string& identity) {
  Peer peer(profile, security_dir, identity);
  if (mode == "try-endpoints") return try_endpoints(peer);
  if (mode == "outsider") return outsider(peer, seconds);
  if (mode == "fl-commands-from-fr") return fl_commands_from_fr(peer, seconds);
  auto* samples_topic = peer.topic<suspension::SensorSamplePubSubType>(kSamples);
  auto* reader = peer.sample_reader(samples_topic);
  // Wait for the vehicle, then for it to run a while (the services settled).
  suspension::SensorSample last;
  const auto give_up = Clock::now() + std::chrono::seconds(30);
  bool heard = false;
  while (Clock::now() < give_up && !heard) {
    heard = newest(reader, last);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  if (!heard) {
    std::fprintf(stderr, "hostile_peer: no FL sample within 30 s\n");
    return 1;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  std::uint64_t sent = 0;
  const auto until = Clock::now() + std::chrono::duration<double>(seconds);

  if (mode == "sample-seq" || mode == "flood" || mode == "wrong-partition") {
    auto* writer =
        peer.publisher(mode == "wrong-partition" ? "RR" : "FL")->create_datawriter(samples_topic, stream_writer_qos());
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // matched
    if (mode == "sample-seq") {
      newest(reader, last);
      suspension::SensorSample s = last;
      s.sequence_number(std::uint64_t{1} << 62);
      writer->write(&s);
      ++sent;
      std::this_thread::sleep_until(until);
    } else {
      // A step ahead of the vehicle: had the corner adopted these, each
      // real sample would have been old. ~22 per millisecond.
      while (Clock::now() < until) {
        newest(reader, last);
        for (int k = 0; k < 22; ++k) {
          suspension::SensorSample s = last;
          s.sequence_number(last.sequence_number() + 1);
          s.sample_time_ns(last.sample_time_ns() + 1'000'000);
          s.deflection_m(0.03);  // a corner pushed in
          writer->write(&s);
          ++sent;
        }
        std::this_thread::sleep_for(std::chrono::microseconds(1000));
      }
    }
  } else if (mode == "supervisor-time") {
    auto* t = peer.topic<suspension::SupervisorCommandPubSubType>(kSupervisor);
    auto* writer = peer.publisher("FL")->create_datawriter(t, stream_writer_qos());
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    suspension::SupervisorCommand c;
    c.corner_id("FL");
    c.counter(1);
    c.sample_time_ns(std::int64_t{1} << 62);
    c.force_demand_n(0);
    c.damping_demand_nspm(std::numeric_limits<double>::quiet_NaN());
    c.vehicle_health(suspension::HEALTH_OK);
    c.fail_safe(false);
    writer->write(&c);
    ++sent;
    std::this_thread::sleep_until(until);
  } else if (mode == "damper-writer") {
    auto* t = peer.topic<suspension::DamperCommandPubSubType>(kCommands);
    auto* writer = peer.publisher("FL")->create_datawriter(t, stream_writer_qos());
    std::uint64_t counter = 0, answered = 0;
    while (Clock::now() < until) {
      if (newest(reader, last) && last.sequence_number() != answered) {
        answered = last.sequence_number();
        auto c = fl_command(++counter, last);
        writer->write(&c);
        ++sent;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
  } else if (mode == "forged-fault") {
    auto* t = peer.topic<suspension::CornerFaultPubSubType>(kFaults);
    auto qos = fdds::DATAWRITER_QOS_DEFAULT;
    qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
    qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    qos.history().depth = 1;
    qos.liveliness().lease_duration = eprosima::fastrtps::Duration_t(0, 500'000'000);
    qos.liveliness().announcement_period = eprosima::fastrtps::Duration_t(0, 150'000'000);
    auto* writer = peer.publisher("FL")->create_datawriter(t, qos);
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    // Counters far above the real ones, each a "change".
    for (std::uint64_t k = 0; k < 10 && Clock::now() < until; ++k) {
      newest(reader, last);
      suspension::CornerFault f;
      f.corner_id("FL");
      f.counter((std::uint64_t{1} << 40) + k);
      f.sample_time_ns(last.sample_time_ns());
      f.health(suspension::HEALTH_FAIL_SAFE);
      suspension::ActiveFault a;
      a.corner_id("FL");
      a.code(120);
      a.fault_type(20);  // DAMPING_CHANGE
      a.fault_name(R"(FORGED","status":"HEALED)");
      a.status(suspension::FAULT_CONFIRMED);
      a.severity(1);
      a.first_seen_ns(last.sample_time_ns());
      a.confirmed_ns(last.sample_time_ns());
      a.last_change_ns(last.sample_time_ns());
      f.faults().push_back(a);
      writer->write(&f);
      ++sent;
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
    }
    std::this_thread::sleep_until(until);
  } else {
    std::fprintf(stderr, "hostile_peer: unknown mode '%s'\n", mode.c_str());
    return 2;
  }
  std::printf("sent %llu\n", static_cast<unsigned long long>(sent));
  std::fflush(stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: hostile_peer MODE PROFILE_XML [SECONDS [SECURITY_DIR IDENTITY]]\n");
    return 2;
  }
  try {
    return run(argv[1], argv[2], argc > 3 ? std::stod(argv[3]) : 4.0, argc > 5 ? argv[4] : "", argc > 5 ? argv[5] : "");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hostile_peer: %s\n", e.what());
    return 1;
  }
}
