#pragma once
// A Fast DDS participant made from an XML profile, owning every entity
// created through it. The only place (with writer.h and reader.h) where the
// services meet the Fast DDS API.

#include "dds/qos.h"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace suspension::dds {

// Anything that stops a DDS entity from being created; the message says
// which entity and with what.
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ParticipantOptions {
  std::string profile_file{};  // XML profiles; empty: default_profile_file()
  std::string profile_name = "suspension";
  std::uint32_t domain_id = 0;
  std::string name{};  // participant name seen by other tools
  // Who the program is on a secured bus (corner-FL, supervisor, vehicle,
  // monitor, recorder): ${SUSPENSION_IDENTITY} in the profile, its folder
  // of SUSPENSION_SECURITY_DIR, and the name its certificate must carry.
  // Empty: taken from the environment, if set there.
  std::string identity{};
  // Another participant appeared (true) or went away (false: removed, or
  // its lease expired), by its name. Runs on a Fast DDS thread.
  std::function<void(const std::string& name, bool alive)> on_participant{};
};

class Participant {
 public:
  explicit Participant(const ParticipantOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // The topic of that name, created on first use; its type is registered
  // once. All topics of one name must have one type.
  template <typename PubSubType>
  eprosima::fastdds::dds::Topic* topic(const std::string& name) {
    std::lock_guard lock(mutex_);
    if (auto it = topics_.find(name); it != topics_.end()) return it->second;
    eprosima::fastdds::dds::TypeSupport type(new PubSubType());
    return create_topic_locked(name, type);
  }

  eprosima::fastdds::dds::DomainParticipant& native() { return *participant_; }

  // Whether a remote writer publishes in `partition`, as discovery
  // announced its partitions; nothing for a writer not (yet) discovered or
  // of this participant. No allocation: a reader of every corner's
  // partition asks this for each sample (reader.h). On the secured bus a
  // writer's partitions are what its permissions allowed.
  std::optional<bool> writer_in_partition(const eprosima::fastrtps::rtps::GUID_t& writer,
                                          const std::string& partition) const;
  // The same writer's partitions, comma-separated ("<default>" for the
  // empty one), for a log line; empty if unknown.
  std::string writer_partition_names(const eprosima::fastrtps::rtps::GUID_t& writer) const;
  // The publisher and subscriber of a partition (created on first use;
  // "" is the default partition, "*" on a subscriber matches every named
  // one). Per-corner topics put each corner in its own partition, so a
  // corner's process is never woken by another corner's samples.
  eprosima::fastdds::dds::Publisher& publisher(const std::string& partition = "");
  eprosima::fastdds::dds::Subscriber& subscriber(const std::string& partition = "");
  const ParticipantOptions& options() const { return options_; }
  // How long a peer keeps this participant without hearing from it (the
  // profile's leaseDuration): how late a peer's "left" may come at worst.
  std::chrono::nanoseconds lease_duration() const;

 private:
  eprosima::fastdds::dds::Topic* create_topic_locked(const std::string& name,
                                                     eprosima::fastdds::dds::TypeSupport& type);

  class DiscoveryListener;
  ParticipantOptions options_;
  std::unique_ptr<DiscoveryListener> listener_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  mutable std::mutex writers_mutex_;
  std::map<eprosima::fastrtps::rtps::GUID_t, std::vector<std::string>> writer_partitions_;
  std::map<std::string, eprosima::fastdds::dds::Publisher*> partition_publishers_;
  std::map<std::string, eprosima::fastdds::dds::Subscriber*> partition_subscribers_;
};

}  // namespace suspension::dds
