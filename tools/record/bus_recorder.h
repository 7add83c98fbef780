#pragma once
// suspension-record's DDS side: a reader on every recorded topic, in the
// default partition and in every named one ("*": the per-corner
// partitions), and one thread that takes what arrived and writes it to the
// recording (common/recording) with its reception time. Late-joiner state
// (the transient-local fault topics) arrives as the first samples of those
// readers.

#include "dds/participant.h"
#include "dds/topics.h"
#include "dds/wakeup.h"
#include "recording/bus_recording.h"

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace suspension::record {

struct RecorderOptions {
  dds::TopicTiming timing{};
  // Per instance and reader: what waits for the recording thread while it
  // is off the CPU.
  int history_depth = 2048;
  std::chrono::milliseconds batch_period{10};    // the thread takes what arrived at most this often
  std::chrono::milliseconds flush_period{1000};  // the open chunk to the file at least this often
};

class BusRecorder {
 public:
  BusRecorder(dds::Participant& participant, recording::BusRecording& recording, const RecorderOptions& options);
  ~BusRecorder();
  BusRecorder(const BusRecorder&) = delete;
  BusRecorder& operator=(const BusRecorder&) = delete;

  // Takes and writes on the calling thread until `stop` is set; what is
  // still waiting in the readers then is written too.
  void run(const std::atomic<bool>& stop);

  // Writers matched on each topic (both partitions), for the start-up log.
  std::map<std::string, int> matched() const;

  class Tap {
   public:
    virtual ~Tap() = default;
    virtual std::uint64_t drain(recording::BusRecording& recording) = 0;
    virtual const char* topic() const = 0;
    virtual int matched() const = 0;
  };

 private:
  void drain_all();

  recording::BusRecording& recording_;
  RecorderOptions options_;
  dds::Wakeup wakeup_;
  std::vector<std::unique_ptr<Tap>> taps_;
};

}  // namespace suspension::record
