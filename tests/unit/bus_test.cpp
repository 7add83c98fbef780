// What a receiver takes from the bus (common/bus): the writer it follows,
// and how far a stream's sequence and time may move. Each case is one of
// issue 22's hostile-bus rows, reduced to the rule that answers it.

#include "bus/followed_stream.h"
#include "bus/reports_by_writer.h"
#include "bus/stream_gate.h"
#include "bus/writer_follower.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

namespace suspension::bus {
namespace {

constexpr std::int64_t kMs = 1'000'000;

WriterId writer(std::uint8_t participant, std::uint8_t entity) {
  WriterId id{};
  for (std::size_t i = 0; i < 12; ++i) id[i] = participant;
  id[15] = entity;
  return id;
}

StreamGateParams one_khz() {
  StreamGateParams p;
  p.period_ns = kMs;
  p.max_gap = 1000;
  p.time_tolerance_ns = kMs / 4;
  p.resync_count = 8;
  return p;
}

TEST(WriterFollower, FollowsTheFirstWriterAndRefusesASecondWhileItSpeaks) {
  WriterFollower f(250 * kMs);
  EXPECT_EQ(f.admit(writer(1, 1), 0), Follow::kFirst);
  for (int k = 1; k <= 100; ++k) {
    EXPECT_EQ(f.admit(writer(1, 1), k * kMs), Follow::kFollowed);
    EXPECT_EQ(f.admit(writer(2, 1), k * kMs), Follow::kRefused);  // a peer answering every sample
  }
  EXPECT_EQ(f.refused(), 100u);
  EXPECT_EQ(f.followed(), writer(1, 1));
}

TEST(WriterFollower, ARestartedServiceIsFollowedOnceTheOldOneIsQuiet) {
  WriterFollower f(250 * kMs);
  f.admit(writer(1, 1), 0);
  EXPECT_EQ(f.admit(writer(3, 1), 200 * kMs), Follow::kRefused);  // the old one spoke 200 ms ago
  EXPECT_EQ(f.admit(writer(3, 1), 251 * kMs), Follow::kTakenOver);
  for (int k = 252; k < 2000; ++k) ASSERT_EQ(f.admit(writer(3, 1), k * kMs), Follow::kFollowed);
  EXPECT_EQ(f.takeovers(), 1u);
  EXPECT_EQ(f.returns(), 0u);
}

TEST(WriterFollower, AStalledWriterIsFollowedAgainWhenItSpeaks) {
  // A CI run: the real FL corner was not scheduled for longer than the
  // silence while a peer answered every sample; the peer took the stream
  // and the real commands were refused as foreign from then on.
  WriterFollower f(250 * kMs);
  f.admit(writer(1, 1), 0);
  EXPECT_EQ(f.admit(writer(2, 1), 300 * kMs), Follow::kTakenOver);  // the peer fills the silence
  EXPECT_EQ(f.admit(writer(2, 1), 301 * kMs), Follow::kFollowed);
  EXPECT_EQ(f.admit(writer(1, 1), 302 * kMs), Follow::kReturned);  // the real one is back
  for (int k = 303; k < 400; ++k) {
    ASSERT_EQ(f.admit(writer(1, 1), k * kMs), Follow::kFollowed);
    ASSERT_EQ(f.admit(writer(2, 1), k * kMs), Follow::kRefused);
  }
  EXPECT_EQ(f.returns(), 1u);
  // After a release (the senior writer unmatched) the next one heard is the
  // senior one.
  f.release();
  EXPECT_EQ(f.admit(writer(2, 1), 500 * kMs), Follow::kFirst);
  EXPECT_EQ(f.admit(writer(1, 1), 501 * kMs), Follow::kRefused);
}

TEST(WriterFollower, ReleaseLetsTheNextWriterIn) {
  WriterFollower f(250 * kMs);
  f.admit(writer(1, 1), 0);
  f.release();
  EXPECT_EQ(f.admit(writer(2, 1), kMs), Follow::kFirst);
}

TEST(WriterFollower, WritersOfOneParticipantShareItsPrefix) {
  EXPECT_TRUE(same_participant(writer(1, 1), writer(1, 7)));
  EXPECT_FALSE(same_participant(writer(1, 1), writer(2, 1)));
}

TEST(WriterFollower, OnlyTheFollowedParticipantSpeaksForTheService) {
  WriterFollower states(250 * kMs);
  // Before any state, a late joiner's report may come first.
  EXPECT_TRUE(of_followed_participant(states, writer(9, 3)));
  states.admit(writer(1, 1), 0);
  EXPECT_TRUE(of_followed_participant(states, writer(1, 3)));   // the corner's CornerFault writer
  EXPECT_FALSE(of_followed_participant(states, writer(9, 3)));  // a forged CornerFault
}

TEST(ReportsByWriter, ARestartedCornersFirstReportCountsOnceItsStateIsFollowed) {
  // The old corner (participant 1) is still followed when the restarted
  // one (participant 2) publishes its first report; its state takes over
  // 250 ms later.
  WriterFollower states(250 * kMs);
  ReportsByWriter<int> reports;
  states.admit(writer(1, 1), 0);
  reports.keep(writer(1, 3), 4, 40, states);
  reports.keep(writer(2, 3), 0, 7, states);  // the new corner's restored memory
  const auto* old_owner = reports.of_owner(states);
  ASSERT_NE(old_owner, nullptr);
  EXPECT_EQ(old_owner->count(0), 0u) << "counted before its participant speaks for the corner";
  EXPECT_EQ(states.admit(writer(2, 1), 300 * kMs), Follow::kTakenOver);
  const auto* new_owner = reports.of_owner(states);
  ASSERT_NE(new_owner, nullptr);
  EXPECT_EQ(new_owner->at(0), 7);
  EXPECT_EQ(new_owner->count(4), 0u) << "the old corner's reports are not the new one's";
}

TEST(ReportsByWriter, AReceiverThatPassesReportsOnTakesEachOnceItsParticipantIsFollowed) {
  // The vehicle: the restarted corner (participant 2) reports before its
  // DamperCommands take over from the old corner's (participant 1).
  WriterFollower commands(250 * kMs);
  ReportsByWriter<int> kept;
  commands.admit(writer(1, 1), 0);
  kept.keep(writer(2, 3), 0, 7, commands);
  kept.keep(writer(2, 3), 1, 8, commands);
  EXPECT_TRUE(kept.take_of_owner(commands).by_counter.empty()) << "taken before its participant was followed";
  ASSERT_EQ(commands.admit(writer(2, 1), 300 * kMs), Follow::kTakenOver);
  const auto taken = kept.take_of_owner(commands);
  EXPECT_EQ(taken.writer, writer(2, 3));
  ASSERT_EQ(taken.by_counter.size(), 2u);
  EXPECT_EQ(taken.by_counter.begin()->second, 7) << "in counter order";
  EXPECT_EQ(kept.writers(), 0u);
  EXPECT_TRUE(kept.take_of_owner(commands).by_counter.empty()) << "passed on twice";
}

TEST(ReportsByWriter, AFloodOfOtherWritersNeverEvictsTheFollowedCorner) {
  WriterFollower states(250 * kMs);
  ReportsByWriter<int> reports;
  states.admit(writer(1, 1), 0);
  reports.keep(writer(1, 3), 1, 10, states);
  for (std::uint8_t p = 10; p < 60; ++p) reports.keep(writer(p, 3), 1u << 30, -1, states);
  EXPECT_EQ(reports.writers(), ReportsByWriter<int>::kWriters);
  const auto* owned = reports.of_owner(states);
  ASSERT_NE(owned, nullptr);
  EXPECT_EQ(owned->at(1), 10);
  // And a writer's own counters are bounded: the newest kPerWriter stay.
  for (std::uint64_t c = 2; c < 30; ++c) reports.keep(writer(1, 3), c, static_cast<int>(c), states);
  EXPECT_EQ(owned->size(), ReportsByWriter<int>::kPerWriter);
  EXPECT_EQ(owned->rbegin()->second, 29);
}

TEST(StreamGate, OneAbsurdSequenceIsRefusedAndTheStreamGoesOn) {
  StreamGate g(one_khz());
  EXPECT_EQ(g.admit(1, 0), Gate::kFirst);
  for (std::uint64_t s = 2; s <= 10; ++s) ASSERT_EQ(g.admit(s, static_cast<std::int64_t>(s - 1) * kMs), Gate::kNext);
  // Issue 22: one SensorSample numbered 2^62 silenced FL for the rest of the run.
  EXPECT_EQ(g.admit(std::uint64_t{1} << 62, 10 * kMs), Gate::kImplausible);
  EXPECT_EQ(g.admit(11, 10 * kMs), Gate::kNext);
  EXPECT_EQ(g.last_sequence(), 11u);
  EXPECT_EQ(g.implausible(), 1u);
}

TEST(StreamGate, ATimeThatDisagreesWithItsSequenceIsRefused) {
  StreamGate g(one_khz());
  g.admit(1, 0);
  EXPECT_EQ(g.admit(2, std::int64_t{1} << 62), Gate::kImplausible);  // the next number, an absurd time
  EXPECT_EQ(g.admit(2, std::numeric_limits<std::int64_t>::min()), Gate::kImplausible);  // overflow-safe
  EXPECT_EQ(g.admit(2, kMs), Gate::kNext);
}

TEST(StreamGate, GapsWithinTheBoundAreTheStreamLosingSamples) {
  StreamGate g(one_khz());
  g.admit(1, 0);
  EXPECT_EQ(g.admit(500, 499 * kMs), Gate::kNext);
  EXPECT_EQ(g.admit(1500, 1499 * kMs), Gate::kNext);  // exactly max_gap
  EXPECT_EQ(g.admit(2501, 2500 * kMs), Gate::kImplausible);
}

TEST(StreamGate, RepeatedAndOldAreRefused) {
  StreamGate g(one_khz());
  g.admit(5, 4 * kMs);
  EXPECT_EQ(g.admit(5, 4 * kMs), Gate::kRepeated);
  EXPECT_EQ(g.admit(4, 3 * kMs), Gate::kOld);
}

TEST(StreamGate, AStreamThatReallyMovedIsRejoinedAfterConsistentItemsOnly) {
  StreamGate g(one_khz());
  g.admit(1, 0);
  // A writer that jumped by an hour: seven consistent items are not enough.
  const std::uint64_t base = 3'600'000;
  for (std::uint64_t k = 0; k < 7; ++k) {
    EXPECT_EQ(g.admit(base + k, static_cast<std::int64_t>(base + k - 1) * kMs), Gate::kImplausible);
  }
  EXPECT_EQ(g.admit(base + 7, static_cast<std::int64_t>(base + 6) * kMs), Gate::kResynced);
  EXPECT_EQ(g.admit(base + 8, static_cast<std::int64_t>(base + 7) * kMs), Gate::kNext);
  EXPECT_EQ(g.resyncs(), 1u);
}

TEST(StreamGate, ScatteredForgeriesNeverResynchronise) {
  StreamGate g(one_khz());
  g.admit(1, 0);
  std::uint64_t s = 1;
  for (int k = 0; k < 1000; ++k) {
    // A forged item between every real one, each far and unrelated to the last.
    const std::uint64_t forged = (std::uint64_t{1} << 40) + static_cast<std::uint64_t>(k) * 7919;
    EXPECT_EQ(g.admit(forged, static_cast<std::int64_t>(k) * 3 * kMs), Gate::kImplausible);
    ++s;
    ASSERT_EQ(g.admit(s, static_cast<std::int64_t>(s - 1) * kMs), Gate::kNext);
  }
  EXPECT_EQ(g.resyncs(), 0u);
}

TEST(FollowedStream, AFloodFromASecondWriterLeavesTheRealStreamWhole) {
  FollowedStream stream(250 * kMs, one_khz());
  std::uint64_t taken = 0;
  for (std::uint64_t s = 1; s <= 3000; ++s) {
    const std::int64_t now = static_cast<std::int64_t>(s) * kMs;
    if (accepted(stream.admit(writer(1, 1), now, s, static_cast<std::int64_t>(s - 1) * kMs))) ++taken;
    // A peer that joined the running vehicle: 68 000 plausible samples in
    // 3 s, about 22 forged per real one, each a step ahead of the real.
    for (int k = 0; k < 22; ++k) {
      EXPECT_EQ(stream.admit(writer(9, 1), now, s + 1, static_cast<std::int64_t>(s) * kMs), Admit::kForeignWriter);
    }
  }
  EXPECT_EQ(taken, 3000u);
  EXPECT_EQ(stream.counters().foreign_writer, 3000u * 22u);
}

TEST(FollowedStream, ANewWriterStartsTheStreamAnew) {
  FollowedStream stream(250 * kMs, one_khz());
  EXPECT_EQ(stream.admit(writer(1, 1), 0, 1000, 999 * kMs), Admit::kNewWriter);
  EXPECT_EQ(stream.admit(writer(1, 1), kMs, 1001, 1000 * kMs), Admit::kAccepted);
  // The vehicle restarted (a new participant, numbering from 1) after a silence.
  EXPECT_EQ(stream.admit(writer(2, 1), 400 * kMs, 1, 0), Admit::kNewWriter);
  EXPECT_EQ(stream.admit(writer(2, 1), 401 * kMs, 2, kMs), Admit::kAccepted);
  EXPECT_EQ(stream.counters().new_writers, 2u);
}

}  // namespace
}  // namespace suspension::bus
