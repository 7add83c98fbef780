#pragma once
// What the bus carried, into MCAP files (common/mcap): one channel per
// topic of the catalog (topic_list.h), named as the DDS topic, message
// encoding "cdr" (the bytes the writer sent), schema the topic's IDL
// ("omgidl", so a viewer decodes the fields with no plugin). Log time:
// when the message was recorded; publish time: the vehicle time it
// carries. Used by suspension-record (from the bus) and by
// suspension-sim --record (what the processes would have sent).

#include "mcap/mcap_writer.h"
#include "recording/cdr.h"
#include "recording/topic_list.h"

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace suspension::recording {

struct RecordingOptions {
  std::string path;                   // FILE.mcap; with a split, FILE_0.mcap, FILE_1.mcap, ...
  std::uint64_t split_bytes = 0;      // start the next file past this size (0: never)
  std::int64_t split_ns = 0;          // ... or past this much log time (0: never)
  std::vector<std::string> topics{};  // topic names to record; empty: every one
  mcap::WriterOptions mcap{};
  std::map<std::string, std::string> metadata{};  // on every channel (the recorder, the vehicle)
};

// A topic name of the catalog, or "" with the known names in `why`.
bool known_topic(const std::string& name, std::string& why);

class BusRecording {
 public:
  // Opens the first file; throws std::runtime_error naming it and the
  // reason (and std::invalid_argument for an unknown topic name).
  explicit BusRecording(RecordingOptions options);
  ~BusRecording();
  BusRecording(const BusRecording&) = delete;
  BusRecording& operator=(const BusRecording&) = delete;

  // Whether messages of that topic are recorded (--topics).
  bool records(const std::string& topic) const { return channels_.count(topic) != 0; }

  template <typename T>
  void write(const T& message, std::int64_t log_time_ns) {
    const char* topic = dds::Topic<T>::name;
    if (!records(topic)) return;
    write_cdr(topic, to_cdr(message), log_time_ns, vehicle_time_ns(message, log_time_ns));
  }
  void write_cdr(const std::string& topic, std::string_view cdr, std::int64_t log_time_ns,
                 std::int64_t publish_time_ns);

  // The open chunk to the file (what a SIGKILL would lose otherwise).
  void flush();
  // Finishes the file (summary, footer); nothing is taken after.
  void finish();

  std::uint64_t count(const std::string& topic) const;  // messages recorded, every file
  std::uint64_t messages() const { return messages_; }
  std::uint64_t bytes() const;  // every file so far
  const std::vector<std::string>& files() const { return files_; }

 private:
  void open_next(std::int64_t log_time_ns);

  RecordingOptions options_;
  std::unique_ptr<mcap::Writer> writer_;
  std::vector<std::string> files_;
  std::map<std::string, std::uint16_t> channels_;  // of the open file
  std::map<std::string, std::uint64_t> counts_;
  std::uint64_t messages_ = 0;
  std::uint64_t bytes_finished_ = 0;  // of the files already finished
  std::int64_t file_start_ns_ = -1;
};

}  // namespace suspension::recording
