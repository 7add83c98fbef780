// The lockstep start gate: it holds the first answer until the writers'
// readers are matched, never waits itself, and gives up after its timeout.
#include "node_support/lockstep_start.h"

#include <gtest/gtest.h>

#include <chrono>

namespace suspension::node {
namespace {

using namespace std::chrono_literals;
using Clock = LockstepStart::Clock;

TEST(LockstepStart, HoldsUntilEveryWriterHasItsReaders) {
  int commands = 0, states = 1;
  LockstepStart start({{"DamperCommand (the vehicle)", [&] { return commands; }, 1},
                       {"CornerState (supervisor, vehicle)", [&] { return states; }, 2}},
                      10'000ms, "corner FL");
  const auto t0 = Clock::time_point{} + 1h;
  EXPECT_FALSE(start.ready(t0));
  EXPECT_EQ(start.missing(), " DamperCommand (the vehicle) 0/1 CornerState (supervisor, vehicle) 1/2");
  commands = 1;
  EXPECT_FALSE(start.ready(t0 + 100ms));
  EXPECT_EQ(start.missing(), " CornerState (supervisor, vehicle) 1/2");
  states = 2;
  EXPECT_TRUE(start.ready(t0 + 200ms));
  EXPECT_EQ(start.missing(), "");
  // Once open it stays open: a reader that leaves later is the loss
  // detection's business, not the start's.
  states = 0;
  EXPECT_TRUE(start.ready(t0 + 300ms));
}

TEST(LockstepStart, GivesUpAfterItsTimeoutFromTheFirstLook) {
  LockstepStart start({{"SupervisorCommand FL (corner, vehicle)", [] { return 1; }, 2}}, 10'000ms, "supervisor");
  const auto t0 = Clock::time_point{} + 1h;
  EXPECT_FALSE(start.ready(t0));
  EXPECT_FALSE(start.ready(t0 + 10'000ms));  // not more than the timeout yet
  EXPECT_TRUE(start.ready(t0 + 10'001ms));
  EXPECT_EQ(start.missing(), " SupervisorCommand FL (corner, vehicle) 1/2");  // still missing, and said so
}

TEST(LockstepStart, OpenAtOnceWhenEverythingIsMatched) {
  LockstepStart start({{"DamperCommand (the vehicle)", [] { return 3; }, 1}}, 0ms, "corner RR");
  EXPECT_TRUE(start.ready(Clock::now()));
}

}  // namespace
}  // namespace suspension::node
