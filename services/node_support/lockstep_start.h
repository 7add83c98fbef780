#pragma once
// The first answer of a lockstep node, held until its writers know their readers.
//
// In lockstep every answer must arrive: the vehicle, or the node waiting for
// it, does not go on without it. But a reader that has matched a writer does
// not mean the writer has matched the reader: discovery runs separately each
// way (across ECUs over unicast UDP, measured 0.4-1.2 s apart at start), and a
// volatile writer sends nothing to a reader it does not know yet. So the
// simulator's own matches are not enough: before its first answer, a
// lockstep node holds it until each writer it answers through has matched
// every reader that waits for it.
//
// It holds, it never waits. The first answer is due on the middleware's
// thread that delivered the sample; sleeping there until matching finished
// (as this once did, up to 10 s) held that reader's lock, and Fast DDS's
// event thread, which also sends the participant's announcements and the
// security handshakes, stopped at the same lock: under a loaded host the
// matching waited for itself, peers let the participant's lease run out,
// and a lockstep run gave up (CI, SecureBus and Distributed lockstep runs).
// The node asks again on each pump; its own loop pumps every few ms.

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace suspension::node {

struct ReadersToMatch {
  std::string what;              // e.g. "DamperCommand (the vehicle)"
  std::function<int()> matched;  // the writer's matched readers now
  int needed = 1;
};

class LockstepStart {
 public:
  using Clock = std::chrono::steady_clock;

  // `who` names the node in the log ("corner FL", "supervisor").
  LockstepStart(std::vector<ReadersToMatch> writers, std::chrono::milliseconds timeout, std::string who);

  // Whether the first answer may go at `now`: every writer has its
  // readers, or `timeout` has passed since the first time this was asked
  // (then what is still missing is logged, once). Once true, always true.
  bool ready(Clock::time_point now);

  // What is still missing, e.g. " CornerState (supervisor, vehicle) 1/2";
  // empty when every writer has its readers.
  std::string missing() const;

 private:
  // " WHAT have/needed" per writer: every one, or only those still short.
  std::string counts(bool only_missing) const;

  std::vector<ReadersToMatch> writers_;
  std::chrono::milliseconds timeout_;
  std::string who_;
  std::optional<Clock::time_point> first_asked_;
  bool open_ = false;
};

}  // namespace suspension::node
