#pragma once
// Sequence and time acceptance for one periodic stream that cannot be
// poisoned by one absurd item.
//
// A receiver that adopts whatever counter or timestamp arrives can be
// silenced by a single sample numbered 2^62: everything real is "old" from
// then on (issue 22 measured a corner and the supervisor going silent for
// the rest of the run). Here an item moves the stream forward only as far as
// the rate allows: at most `max_gap` periods ahead of the last accepted one,
// and with a time that agrees with its sequence (the time advanced by the
// periods skipped, within `time_tolerance_ns`). Anything else is refused and
// counted, never adopted. A stream that really moved (a long outage, a
// writer that renumbered) is re-joined once `resync_count` consecutive
// refused items agree with each other as a stream would: one forged item,
// or a handful of unrelated ones, never does it.
//
// No DDS here; the nodes feed it the wire's numbers.

#include <cstdint>

namespace suspension::bus {

struct StreamGateParams {
  std::int64_t period_ns = 1'000'000;        // nominal interval of one sequence step
  std::uint64_t max_gap = 1000;              // steps an item may be ahead of the last accepted
  std::int64_t time_tolerance_ns = 250'000;  // how far time may stray from sequence * period
  int resync_count = 8;                      // consecutive consistent items that re-join elsewhere
};

enum class Gate : std::uint8_t {
  kFirst,        // the first item: the stream starts here
  kNext,         // accepted, within the gap and consistent in time
  kRepeated,     // the same sequence again
  kOld,          // behind the last accepted
  kImplausible,  // too far ahead, or its time disagrees with its sequence
  kResynced      // the last `resync_count` implausible items agreed: the stream is re-joined here
};

inline bool accepted(Gate g) {
  return g == Gate::kFirst || g == Gate::kNext || g == Gate::kResynced;
}

class StreamGate {
 public:
  explicit StreamGate(const StreamGateParams& params) : p_(params) {}

  Gate admit(std::uint64_t sequence, std::int64_t time_ns) {
    if (!started_) {
      adopt(sequence, time_ns);
      return Gate::kFirst;
    }
    if (sequence == last_sequence_) {
      ++repeated_;
      return Gate::kRepeated;
    }
    if (sequence < last_sequence_) {
      ++old_;
      return Gate::kOld;
    }
    if (consistent(last_sequence_, last_time_ns_, sequence, time_ns)) {
      adopt(sequence, time_ns);
      candidates_ = 0;
      return Gate::kNext;
    }
    ++implausible_;
    // A candidate stream elsewhere: each item must follow the previous
    // candidate as the stream would.
    if (candidates_ > 0 && sequence > candidate_sequence_ &&
        consistent(candidate_sequence_, candidate_time_ns_, sequence, time_ns)) {
      ++candidates_;
    } else {
      candidates_ = 1;
    }
    candidate_sequence_ = sequence;
    candidate_time_ns_ = time_ns;
    if (candidates_ >= p_.resync_count) {
      adopt(sequence, time_ns);
      candidates_ = 0;
      ++resyncs_;
      return Gate::kResynced;
    }
    return Gate::kImplausible;
  }

  // Forget the stream (a new writer is followed): the next item starts it.
  void reset() {
    started_ = false;
    candidates_ = 0;
  }

  bool started() const { return started_; }
  std::uint64_t last_sequence() const { return last_sequence_; }
  std::int64_t last_time_ns() const { return last_time_ns_; }
  std::uint64_t implausible() const { return implausible_; }
  std::uint64_t repeated() const { return repeated_; }
  std::uint64_t old() const { return old_; }
  std::uint64_t resyncs() const { return resyncs_; }

 private:
  // `to` follows `from` as the stream would: ahead by at most max_gap
  // steps, its time advanced by as many periods (overflow-safe: the gap is
  // bounded before it is multiplied).
  bool consistent(std::uint64_t from_sequence, std::int64_t from_time_ns, std::uint64_t to_sequence,
                  std::int64_t to_time_ns) const {
    if (to_sequence <= from_sequence) return false;
    const std::uint64_t steps = to_sequence - from_sequence;
    if (steps > p_.max_gap) return false;
    // Both times are the writer's (vehicle time); a difference that
    // overflows is implausible by itself.
    std::int64_t elapsed = 0;
    if (__builtin_sub_overflow(to_time_ns, from_time_ns, &elapsed)) return false;
    const std::int64_t expected = static_cast<std::int64_t>(steps) * p_.period_ns;
    const std::int64_t error = elapsed - expected;
    return error <= p_.time_tolerance_ns && error >= -p_.time_tolerance_ns;
  }

  void adopt(std::uint64_t sequence, std::int64_t time_ns) {
    started_ = true;
    last_sequence_ = sequence;
    last_time_ns_ = time_ns;
  }

  StreamGateParams p_;
  bool started_ = false;
  std::uint64_t last_sequence_ = 0;
  std::int64_t last_time_ns_ = 0;
  int candidates_ = 0;
  std::uint64_t candidate_sequence_ = 0;
  std::int64_t candidate_time_ns_ = 0;
  std::uint64_t implausible_ = 0;
  std::uint64_t repeated_ = 0;
  std::uint64_t old_ = 0;
  std::uint64_t resyncs_ = 0;
};

}  // namespace suspension::bus
