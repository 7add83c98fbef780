#include "dds/participant.h"

#include "dds/profile.h"
#include "dds/profile_text.h"
#include "dds/security_files.h"

#include <fstream>
#include <sstream>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>

namespace suspension::dds {

namespace fdds = eprosima::fastdds::dds;

class Participant::DiscoveryListener final : public fdds::DomainParticipantListener {
 public:
  DiscoveryListener(Participant& owner, std::function<void(const std::string&, bool)> callback)
      : owner_(owner), callback_(std::move(callback)) {}
  void on_publisher_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERY_STATUS;
    std::lock_guard lock(owner_.writers_mutex_);
    switch (info.status) {
      case Status::DISCOVERED_WRITER:
      case Status::CHANGED_QOS_WRITER: {
        std::vector<std::string> names;
        for (const auto& name : info.info.m_qos.m_partition.names()) names.push_back(name);
        owner_.writer_partitions_[info.info.guid()] = std::move(names);
        break;
      }
      case Status::REMOVED_WRITER:
        owner_.writer_partitions_.erase(info.info.guid());
        break;
    }
  }
  void on_participant_discovery(fdds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    if (!callback_) return;
    using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
    const std::string name = info.info.m_participantName.to_string();
    switch (info.status) {
      case Status::DISCOVERED_PARTICIPANT:
        callback_(name, true);
        break;
      case Status::REMOVED_PARTICIPANT:
      case Status::DROPPED_PARTICIPANT:
        callback_(name, false);
        break;
      default:
        break;
    }
  }

 private:
  Participant& owner_;
  std::function<void(const std::string&, bool)> callback_;
};

Participant::Participant(const ParticipantOptions& options) : options_(options) {
  if (options_.profile_file.empty()) options_.profile_file = default_profile_file();
  if (options_.profile_file.empty()) {
    throw DdsError(
        "no DDS profile file: none given and no deploy/dds/local.xml found "
        "(set SUSPENSION_DDS_PROFILE or --dds-profile)");
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  std::ifstream in(options_.profile_file);
  if (!in) throw DdsError("cannot read DDS profile file '" + options_.profile_file + "'");
  std::ostringstream text;
  text << in.rdbuf();
  ProfileEnvironment environment = ProfileEnvironment::of_this_process();
  std::string identity = options_.identity;
  if (identity.empty()) {
    identity = environment.variable("SUSPENSION_IDENTITY").value_or("");
  } else {
    environment.variable = [base = environment.variable, identity](const std::string& name) {
      return name == "SUSPENSION_IDENTITY" ? std::optional<std::string>(identity) : base(name);
    };
  }
  const ExpandedProfile profile = expand_profile(text.str(), options_.profile_file, environment);
  if (!profile.ok()) throw DdsError(profile.error);
  if (factory->load_XML_profiles_string(profile.xml.data(), profile.xml.size()) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("cannot load DDS profiles from '" + options_.profile_file + "' (not valid Fast DDS XML)");
  }
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(options_.profile_name, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("no participant profile '" + options_.profile_name + "' in '" + options_.profile_file + "'");
  }
  Properties properties;
  for (const auto& p : qos.properties().properties()) properties.emplace_back(p.name(), p.value());
  if (const std::string why = check_security_files(properties, identity); !why.empty()) {
    throw DdsError("secured profile '" + options_.profile_file + "': " + why);
  }
  if (!options_.name.empty()) qos.name(options_.name);
  // Discovery callbacks come whatever the mask: participants (for
  // on_participant) and writers (their partitions).
  listener_ = std::make_unique<DiscoveryListener>(*this, options_.on_participant);
  participant_ = factory->create_participant(options_.domain_id, qos, listener_.get(), fdds::StatusMask::none());
  if (participant_ == nullptr) {
    throw DdsError("cannot create a participant on domain " + std::to_string(options_.domain_id) + " with profile '" +
                   options_.profile_name + "'");
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw DdsError("cannot create publisher/subscriber");
  }
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  participant_->set_listener(nullptr);
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

std::chrono::nanoseconds Participant::lease_duration() const {
  return std::chrono::nanoseconds(
      participant_->get_qos().wire_protocol().builtin.discovery_config.leaseDuration.to_ns());
}

std::optional<bool> Participant::writer_in_partition(const eprosima::fastrtps::rtps::GUID_t& writer,
                                                     const std::string& partition) const {
  std::lock_guard lock(writers_mutex_);
  const auto it = writer_partitions_.find(writer);
  if (it == writer_partitions_.end()) return std::nullopt;
  for (const auto& p : it->second) {
    if (p == partition) return true;
  }
  return false;
}

std::string Participant::writer_partition_names(const eprosima::fastrtps::rtps::GUID_t& writer) const {
  std::lock_guard lock(writers_mutex_);
  const auto it = writer_partitions_.find(writer);
  if (it == writer_partitions_.end()) return {};
  std::string names;
  for (const auto& p : it->second) names += (names.empty() ? "" : ",") + (p.empty() ? std::string("<default>") : p);
  return names.empty() ? "<default>" : names;
}

fdds::Topic* Participant::create_topic_locked(const std::string& name, fdds::TypeSupport& type) {
  if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    // Already registered by another topic of the same type is fine.
    if (participant_->find_type(type.get_type_name()).empty()) {
      throw DdsError("cannot register type '" + type.get_type_name() + "'");
    }
  }
  fdds::Topic* topic = participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw DdsError("cannot create topic '" + name + "' of type '" + type.get_type_name() + "'");
  topics_.emplace(name, topic);
  return topic;
}

}  // namespace suspension::dds

namespace suspension::dds {

fdds::Publisher& Participant::publisher(const std::string& partition) {
  if (partition.empty()) return *publisher_;
  std::lock_guard lock(mutex_);
  auto& entry = partition_publishers_[partition];
  if (entry == nullptr) {
    fdds::PublisherQos qos = fdds::PUBLISHER_QOS_DEFAULT;
    qos.partition().push_back(partition.c_str());
    entry = participant_->create_publisher(qos);
    if (entry == nullptr) throw DdsError("cannot create a publisher in partition '" + partition + "'");
  }
  return *entry;
}

fdds::Subscriber& Participant::subscriber(const std::string& partition) {
  if (partition.empty()) return *subscriber_;
  std::lock_guard lock(mutex_);
  auto& entry = partition_subscribers_[partition];
  if (entry == nullptr) {
    fdds::SubscriberQos qos = fdds::SUBSCRIBER_QOS_DEFAULT;
    qos.partition().push_back(partition.c_str());
    entry = participant_->create_subscriber(qos);
    if (entry == nullptr) throw DdsError("cannot create a subscriber in partition '" + partition + "'");
  }
  return *entry;
}

}  // namespace suspension::dds
