#pragma once
// One periodic stream as a receiver takes it: from the writer it follows
// (writer_follower.h) and only as far as the rate allows (stream_gate.h).
// A new writer taking over starts the stream anew; everything refused is
// counted by why.

#include "bus/stream_gate.h"
#include "bus/writer_follower.h"

#include <cstdint>

namespace suspension::bus {

enum class Admit : std::uint8_t {
  kAccepted,       // the followed writer's next item
  kNewWriter,      // accepted: the first item of a writer followed from now on
  kForeignWriter,  // refused: another writer while the followed one speaks
  kRepeated,       // refused: the same sequence again
  kOld,            // refused: behind the stream
  kImplausible,    // refused: too far ahead, or a time that disagrees with its sequence
};

inline bool accepted(Admit a) {
  return a == Admit::kAccepted || a == Admit::kNewWriter;
}

inline const char* admit_name(Admit a) {
  switch (a) {
    case Admit::kAccepted:
      return "accepted";
    case Admit::kNewWriter:
      return "new writer";
    case Admit::kForeignWriter:
      return "from a second writer";
    case Admit::kRepeated:
      return "repeated";
    case Admit::kOld:
      return "old";
    case Admit::kImplausible:
      return "implausible sequence or time";
  }
  return "?";
}

struct FollowedStreamCounters {
  std::uint64_t accepted = 0, foreign_writer = 0, repeated = 0, old = 0, implausible = 0;
  std::uint64_t new_writers = 0, resyncs = 0;
};

class FollowedStream {
 public:
  FollowedStream(std::int64_t writer_silence_ns, const StreamGateParams& gate)
      : follower_(writer_silence_ns), gate_(gate) {}

  // One item from `writer`, heard at `now_ns` (receiver's monotonic clock),
  // numbered `sequence` and stamped `time_ns` (the writer's time).
  Admit admit(const WriterId& writer, std::int64_t now_ns, std::uint64_t sequence, std::int64_t time_ns) {
    const Follow follow = follower_.admit(writer, now_ns);
    if (follow == Follow::kRefused) {
      ++counters_.foreign_writer;
      return Admit::kForeignWriter;
    }
    const bool new_writer = follow != Follow::kFollowed;
    if (new_writer) {
      gate_.reset();
      ++counters_.new_writers;
    }
    switch (gate_.admit(sequence, time_ns)) {
      case Gate::kRepeated:
        ++counters_.repeated;
        return Admit::kRepeated;
      case Gate::kOld:
        ++counters_.old;
        return Admit::kOld;
      case Gate::kImplausible:
        ++counters_.implausible;
        return Admit::kImplausible;
      case Gate::kResynced:
        ++counters_.resyncs;
        break;
      case Gate::kFirst:
      case Gate::kNext:
        break;
    }
    ++counters_.accepted;
    return new_writer ? Admit::kNewWriter : Admit::kAccepted;
  }

  // The followed writer is known to be gone: the next one is followed.
  void release() { follower_.release(); }

  const WriterFollower& follower() const { return follower_; }
  const StreamGate& gate() const { return gate_; }
  const FollowedStreamCounters& counters() const { return counters_; }
  std::uint64_t refused() const {
    return counters_.foreign_writer + counters_.repeated + counters_.old + counters_.implausible;
  }

 private:
  WriterFollower follower_;
  StreamGate gate_;
  FollowedStreamCounters counters_;
};

}  // namespace suspension::bus
