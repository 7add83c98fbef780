#pragma once
// suspension-replay's DDS side: a recording's messages published back on
// their topics (each corner's in its partition where the topic has them,
// dds/topic_catalog.h), at the recorded pace scaled by a rate, or as fast
// as the writers go.

#include "dds/participant.h"
#include "dds/topics.h"

#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace suspension::replay {

struct ReplayOptions {
  double rate = 1;                    // 2: twice as fast as recorded
  bool fast = false;                  // no pacing at all; reliable streams
  std::vector<std::string> topics{};  // only these (empty: every one)
  dds::TopicTiming timing{};
  // After the writers are made, before the first message: for the readers
  // already running to match them.
  std::chrono::milliseconds discovery_wait{1000};
};

struct ReplayResult {
  bool ok = false;
  std::string error;
  bool interrupted = false;
  std::uint64_t published = 0;
  std::map<std::string, std::uint64_t> per_topic;
  std::map<std::string, std::uint64_t> skipped_topics;  // channels of topics not in the catalog
  double recorded_s = 0;                                // log time from the first to the last message
  double wall_s = 0;                                    // how long the publishing took
};

ReplayResult replay(dds::Participant& participant, const std::string& path, const ReplayOptions& options,
                    const std::atomic<bool>& stop);

}  // namespace suspension::replay
