// What another vehicle domain (chassis control, body, a gateway) does with
// the suspension: publish VehicleMotion for its roll/pitch feed-forward, and
// follow its health through the fault topics. Plain Fast DDS with the
// suspension's topic catalog (names, types, QoS): nothing else of the
// suspension is needed.
//
//   suspension-domain-example --profile FILE [--domain N] [--seconds S] [--publish-motion]
//
// The profile is read by Fast DDS as it is: local.xml works directly; the
// ECU profiles (ecus.xml, discovery.xml) take ${VAR}s the suspension's own
// processes fill in, so expand them first (e.g. `envsubst`).
//
// Prints the vehicle's health and every active fault as they arrive (a late
// joiner gets the current state at once: the fault topics are transient
// local), and with --publish-motion how many suspension readers its
// VehicleMotion reaches.

#include <suspension_dds/topic_catalog.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

namespace fdds = eprosima::fastdds::dds;
using suspension::dds::Topic;

namespace {

const char* health_name(suspension::Health h) {
  switch (h) {
    case suspension::HEALTH_OK:
      return "OK";
    case suspension::HEALTH_DEGRADED:
      return "DEGRADED";
    case suspension::HEALTH_FAIL_SAFE:
      return "FAIL_SAFE";
    case suspension::HEALTH_LOST:
      return "LOST";
  }
  return "?";
}

const char* status_name(suspension::FaultStatus s) {
  switch (s) {
    case suspension::FAULT_SUSPECTED:
      return "suspected";
    case suspension::FAULT_CONFIRMED:
      return "confirmed";
    case suspension::FAULT_LATCHED:
      return "latched";
    case suspension::FAULT_HEALED:
      return "healed";
  }
  return "?";
}

// A topic of the catalog on this participant.
template <typename T>
fdds::Topic* make_topic(fdds::DomainParticipant* participant) {
  fdds::TypeSupport type(new typename Topic<T>::PubSub());
  type.register_type(participant);
  return participant->create_topic(Topic<T>::name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
}

void print(const suspension::VehicleFaultState& s) {
  std::printf("vehicle health %s at %.3f s, %zu active faults\n", health_name(s.health()),
              static_cast<double>(s.sample_time_ns()) * 1e-9, s.faults().size());
  for (const auto& c : s.corners()) {
    std::printf("  corner %s: %s%s, %u faults\n", c.corner_id().c_str(), health_name(c.health()),
                c.alive() ? "" : " (not heard)", c.active_faults());
  }
  for (const auto& f : s.faults()) {
    std::printf("  fault %u %s %s: %s, severity %.2f\n", f.code(), f.corner_id().c_str(), f.fault_name().c_str(),
                status_name(f.status()), f.severity());
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  std::string profile;
  int domain = 0;
  double seconds = 5;
  bool publish_motion = false;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--publish-motion")
      publish_motion = true;
    else if (flag == "--profile" && i + 1 < argc)
      profile = argv[++i];
    else if (flag == "--domain" && i + 1 < argc)
      domain = std::atoi(argv[++i]);
    else if (flag == "--seconds" && i + 1 < argc)
      seconds = std::atof(argv[++i]);
    else {
      std::fprintf(stderr,
                   "usage: suspension-domain-example --profile FILE [--domain N] [--seconds S] [--publish-motion]\n");
      return 2;
    }
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (profile.empty() || factory->load_XML_profiles_file(profile) != ReturnCode_t::RETCODE_OK) {
    std::fprintf(stderr, "suspension-domain-example: cannot load the DDS profile '%s'\n", profile.c_str());
    return 2;
  }
  fdds::DomainParticipantQos participant_qos;
  if (factory->get_participant_qos_from_profile("suspension", participant_qos) != ReturnCode_t::RETCODE_OK) {
    std::fprintf(stderr, "suspension-domain-example: no participant profile 'suspension' in '%s'\n", profile.c_str());
    return 2;
  }
  participant_qos.name("suspension-domain-example");
  fdds::DomainParticipant* participant = factory->create_participant(domain, participant_qos);
  if (participant == nullptr) return 1;

  // The catalog's QoS: the defaults of TopicTiming match the vehicle's
  // default configuration (1 kHz samples, 100 Hz supervisor).
  const suspension::dds::TopicTiming timing;
  fdds::Subscriber* subscriber = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::DataReader* health =
      subscriber->create_datareader(make_topic<suspension::VehicleFaultState>(participant),
                                    Topic<suspension::VehicleFaultState>::qos(timing).reader_qos());
  fdds::DataWriter* motion = nullptr;
  if (publish_motion) {
    fdds::Publisher* publisher = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    motion = publisher->create_datawriter(make_topic<suspension::VehicleMotion>(participant),
                                          Topic<suspension::VehicleMotion>::qos(timing).writer_qos());
  }
  if (health == nullptr || (publish_motion && motion == nullptr)) {
    std::fprintf(stderr, "suspension-domain-example: cannot create the reader or writer\n");
    return 1;
  }

  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  const auto end = start + std::chrono::duration<double>(seconds);
  unsigned long long counter = 0, states = 0;
  bool reported_readers = false;
  while (clock::now() < end) {
    suspension::VehicleFaultState state;
    fdds::SampleInfo info;
    while (health->take_next_sample(&state, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) {
        ++states;
        print(state);
      }
    }
    if (motion != nullptr) {
      // 100 Hz, as a chassis domain would: 20 m/s straight ahead.
      suspension::VehicleMotion m;
      m.counter(++counter);
      m.sample_time_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(clock::now() - start).count());
      m.speed_mps(20.0);
      motion->write(&m);
      if (!reported_readers && clock::now() - start > std::chrono::seconds(1)) {
        fdds::PublicationMatchedStatus matched;
        motion->get_publication_matched_status(matched);
        std::printf("VehicleMotion reaches %d suspension readers\n", matched.current_count);
        std::fflush(stdout);
        reported_readers = true;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::printf("%llu vehicle fault states in %.1f s\n", states, seconds);
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  return states > 0 ? 0 : 3;
}
