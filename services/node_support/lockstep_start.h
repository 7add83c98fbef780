#pragma once
// The first answer of a lockstep node, held until its writers know their readers.
//
// In lockstep every answer must arrive: the vehicle, or the node waiting for
// it, does not go on without it. But a reader that has matched a writer does
// not mean the writer has matched the reader: discovery runs separately each
// way (across ECUs over unicast UDP, measured 0.4-1.2 s apart at start), and a
// volatile writer sends nothing to a reader it does not know yet. So the
// simulator's own matches are not enough: before its first answer, a
// lockstep node waits until each writer it answers through has matched every
// reader that waits for it.

#include <chrono>
#include <functional>
#include <string>
#include <vector>

namespace suspension::node {

struct ReadersToMatch {
  std::string what;              // e.g. "DamperCommand (the vehicle)"
  std::function<int()> matched;  // the writer's matched readers now
  int needed = 1;
};

// Waits until every writer has its readers or `timeout` passes; logs, as
// `who`, what is still missing then. True if all matched.
bool await_matched_readers(const std::vector<ReadersToMatch>& writers, std::chrono::milliseconds timeout,
                           const std::string& who);

}  // namespace suspension::node
