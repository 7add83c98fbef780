#pragma once
// A typed DataWriter with the system's QoS and plain callbacks for its
// events. Callbacks run on a Fast DDS thread: keep them short and
// thread-safe.

#include "dds/participant.h"
#include "dds/qos.h"

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>

#include <atomic>
#include <functional>
#include <string>

namespace suspension::dds {

struct WriterEvents {
  std::function<void(int current_count)> on_matched;                  // readers matched now
  std::function<void(std::uint32_t total_count)> on_deadline_missed;  // we wrote too late
};

template <typename T, typename PubSubType>
class Writer {
 public:
  // `partition`: "" the default one, or a corner's id (per-corner topics).
  Writer(Participant& participant, const std::string& topic_name, const TopicQos& qos, WriterEvents events = {},
         const std::string& partition = "")
      : listener_(std::move(events)) {
    auto* topic = participant.template topic<PubSubType>(topic_name);
    publisher_ = &participant.publisher(partition);
    writer_ =
        publisher_->create_datawriter(topic, qos.writer_qos(), &listener_, eprosima::fastdds::dds::StatusMask::all());
    if (writer_ == nullptr) throw DdsError("cannot create a writer on topic '" + topic_name + "'");
  }
  ~Writer() {
    if (writer_ != nullptr) publisher_->delete_datawriter(writer_);
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // False if the sample could not be written (history full on a reliable
  // topic with a stalled reader, entity deleted).
  bool write(const T& sample) { return writer_->write(const_cast<T*>(&sample)); }

  int matched_readers() const { return listener_.matched.load(); }

  eprosima::fastdds::dds::DataWriter& native() { return *writer_; }

 private:
  class Listener final : public eprosima::fastdds::dds::DataWriterListener {
   public:
    explicit Listener(WriterEvents events) : events_(std::move(events)) {}
    void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                                const eprosima::fastdds::dds::PublicationMatchedStatus& status) override {
      matched.store(status.current_count);
      if (events_.on_matched) events_.on_matched(status.current_count);
    }
    void on_offered_deadline_missed(eprosima::fastdds::dds::DataWriter*,
                                    const eprosima::fastdds::dds::OfferedDeadlineMissedStatus& status) override {
      if (events_.on_deadline_missed) events_.on_deadline_missed(static_cast<std::uint32_t>(status.total_count));
    }
    std::atomic<int> matched{0};

   private:
    WriterEvents events_;
  };

  Listener listener_;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

}  // namespace suspension::dds
