#pragma once
// Which writer of one stream (one topic, one corner) a receiver follows.
//
// Several writers may publish the same instance: a restarted service, a
// standby, or a participant of another domain that has it wrong. Racing
// them sample by sample let a second DamperCommand writer drive a valve
// (issue 22). The rule here is "the first writer heard, until it has been
// silent for `silence_ns`": a second writer is refused (and counted) while
// the followed one speaks; once it has gone quiet for longer than the
// service's own loss detection, the next writer heard is followed (a
// restarted corner re-joins within that silence).
//
// The first writer stays the senior one: a newcomer only fills its silence.
// When the senior writer speaks again (it was stalled, not gone: a host that
// did not schedule it for longer than `silence_ns`), it is followed again at
// once. Without this, a second writer answering every sample took a stream
// over for good during one host stall of the real writer (a CI run: 171 real
// FL commands refused as foreign). A restarted service's old writer never
// speaks again, so it never comes back; `release()` forgets it.
//
// No DDS here: a writer is a 16-byte id (the RTPS GUID's bytes), so the
// rule is tested and fuzzed without a participant.

#include <array>
#include <cstdint>

namespace suspension::bus {

using WriterId = std::array<std::uint8_t, 16>;

// The participant part of a writer id (the RTPS GUID prefix, 12 bytes):
// writers of one process share it.
inline bool same_participant(const WriterId& a, const WriterId& b) {
  for (std::size_t i = 0; i < 12; ++i) {
    if (a[i] != b[i]) return false;
  }
  return true;
}

enum class Follow : std::uint8_t {
  kFollowed,   // the writer followed
  kFirst,      // the first writer heard: followed from now on
  kTakenOver,  // the followed writer was silent long enough: this one is followed now
  kReturned,   // the senior writer spoke again: followed again, the newcomer refused
  kRefused     // another writer while the followed one speaks
};

class WriterFollower {
 public:
  explicit WriterFollower(std::int64_t silence_ns) : silence_ns_(silence_ns) {}

  // A sample from `writer` at receiver time `now_ns` (monotonic).
  Follow admit(const WriterId& writer, std::int64_t now_ns) {
    if (!following_) {
      follow(writer, now_ns);
      senior_ = writer;
      return Follow::kFirst;
    }
    if (writer == followed_) {
      last_heard_ns_ = now_ns;
      return Follow::kFollowed;
    }
    if (writer == senior_) {
      follow(writer, now_ns);
      ++returns_;
      return Follow::kReturned;
    }
    if (now_ns - last_heard_ns_ > silence_ns_) {
      follow(writer, now_ns);
      ++takeovers_;
      return Follow::kTakenOver;
    }
    ++refused_;
    return Follow::kRefused;
  }

  // The followed writer is known to be gone (unmatched, lease expired):
  // the next writer heard is followed at once, and becomes the senior one.
  void release() { following_ = false; }

  bool following() const { return following_; }
  const WriterId& followed() const { return followed_; }
  std::uint64_t refused() const { return refused_; }
  std::uint64_t takeovers() const { return takeovers_; }
  std::uint64_t returns() const { return returns_; }

 private:
  void follow(const WriterId& writer, std::int64_t now_ns) {
    followed_ = writer;
    following_ = true;
    last_heard_ns_ = now_ns;
  }

  std::int64_t silence_ns_;
  WriterId followed_{};
  WriterId senior_{};  // the first writer heard since the start or the last release()
  bool following_ = false;
  std::int64_t last_heard_ns_ = 0;
  std::uint64_t refused_ = 0;
  std::uint64_t takeovers_ = 0;
  std::uint64_t returns_ = 0;
};

// Whether `writer` may speak for the service `owner` follows: a writer of
// the same participant (a corner's CornerFault writer beside its followed
// CornerState or DamperCommand writer), or anyone while nobody is followed
// yet (a late joiner's transient-local report may come first).
inline bool of_followed_participant(const WriterFollower& owner, const WriterId& writer) {
  return !owner.following() || same_participant(owner.followed(), writer);
}

}  // namespace suspension::bus
