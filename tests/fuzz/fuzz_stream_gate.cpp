// libFuzzer target: the receivers' acceptance rules (common/bus). Input: a
// stream of 12-byte items (writer, receiver time step, sequence step, time
// step), fed to a FollowedStream as a 1 kHz sample stream. Invariants, each
// a trap when broken:
//  - an accepted item from the writer followed before moves the stream
//    forward by at most max_gap steps with a time that agrees, unless it
//    completed a resync of resync_count agreeing items;
//  - a writer other than the followed one is accepted only after the
//    followed one was quiet for the takeover time, or if it is the senior
//    writer (the first one followed) speaking again;
//  - every item is counted exactly once (accepted or refused by why).

#include "bus/followed_stream.h"

#include <cstddef>
#include <cstdint>
#include <cstring>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace suspension::bus;
  constexpr std::int64_t kMs = 1'000'000;
  StreamGateParams p;
  p.period_ns = kMs;
  p.max_gap = 1000;
  p.time_tolerance_ns = kMs / 4;
  p.resync_count = 8;
  constexpr std::int64_t kSilence = 250 * kMs;
  FollowedStream stream(kSilence, p);
  std::int64_t now = 0;
  std::uint64_t seq = 1;
  std::int64_t time = 0;
  std::uint64_t items = 0;
  bool have = false;
  WriterId followed{}, senior{};
  std::uint64_t last_seq = 0;
  std::int64_t last_time = 0, last_heard = 0;
  for (std::size_t at = 0; at + 12 <= size; at += 12) {
    const std::uint8_t w = data[at] % 4;
    std::uint16_t dnow = 0;
    std::int32_t dseq = 0;
    std::int32_t dtime = 0;
    std::memcpy(&dnow, data + at + 1, 2);
    std::memcpy(&dseq, data + at + 3, 4);
    std::memcpy(&dtime, data + at + 7, 4);
    const bool absurd = (data[at + 11] & 1) != 0;
    // Most of a real stream: the time follows the sequence, give or take.
    const bool in_step = (data[at + 11] & 2) != 0;
    now += static_cast<std::int64_t>(dnow) * 10'000;  // up to 655 ms a step
    const std::uint64_t seq_step = absurd ? static_cast<std::uint64_t>(static_cast<std::uint32_t>(dseq)) << 31
                                          : static_cast<std::uint64_t>(static_cast<std::int64_t>(dseq % 3000));
    seq += seq_step;
    // Wrapping arithmetic: the harness itself must have no overflow.
    std::uint64_t step = 0;
    if (in_step) {
      step = seq_step * static_cast<std::uint64_t>(kMs) +
             static_cast<std::uint64_t>(static_cast<std::int64_t>(dtime % 400'000));
    } else {
      step = absurd ? static_cast<std::uint64_t>(static_cast<std::int64_t>(dtime)) << 30
                    : static_cast<std::uint64_t>(static_cast<std::int64_t>(dtime) * 1000);
    }
    time = static_cast<std::int64_t>(static_cast<std::uint64_t>(time) + step);
    WriterId writer{};
    writer.fill(static_cast<std::uint8_t>(w + 1));
    const auto resyncs_before = stream.counters().resyncs;
    const Admit a = stream.admit(writer, now, seq, time);
    ++items;
    if (have && writer != followed && writer != senior && accepted(a) && now - last_heard <= kSilence) {
      __builtin_trap();
    }
    if (accepted(a)) {
      const bool same = have && writer == followed && a == Admit::kAccepted;
      if (same && stream.counters().resyncs == resyncs_before) {
        if (seq <= last_seq || seq - last_seq > p.max_gap) __builtin_trap();
        std::int64_t elapsed = 0;
        if (__builtin_sub_overflow(time, last_time, &elapsed)) __builtin_trap();
        const std::int64_t error = elapsed - static_cast<std::int64_t>(seq - last_seq) * p.period_ns;
        if (error > p.time_tolerance_ns || error < -p.time_tolerance_ns) __builtin_trap();
      }
      if (!have) senior = writer;
      followed = writer;
      have = true;
      last_seq = seq;
      last_time = time;
    }
    if (have && writer == followed) last_heard = now;
  }
  const auto& c = stream.counters();
  if (c.accepted + c.foreign_writer + c.repeated + c.old + c.implausible != items) __builtin_trap();
  return 0;
}
