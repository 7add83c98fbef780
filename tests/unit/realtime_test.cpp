// --rt-priority: its parsing, and that it puts the calling thread under
// SCHED_FIFO where the right exists, or says why not and leaves it running.
#include "node_support/realtime.h"

#include <gtest/gtest.h>

#include <sched.h>

#include <thread>

namespace suspension::node {
namespace {

TEST(Realtime, PriorityIsZeroOrOneToNinetyNine) {
  int p = -1;
  EXPECT_TRUE(parse_rt_priority("0", p));
  EXPECT_EQ(p, 0);
  EXPECT_TRUE(parse_rt_priority("40", p));
  EXPECT_EQ(p, 40);
  EXPECT_TRUE(parse_rt_priority("99", p));
  for (const char* bad : {"", "-1", "100", "4o", " 4", "1e1", "040"}) EXPECT_FALSE(parse_rt_priority(bad, p)) << bad;
}

TEST(Realtime, ZeroChangesNothing) {
  int policy = -1;
  std::thread([&] {
    const auto outcome = enter_realtime(0, "test");
    EXPECT_FALSE(outcome.scheduled);
    EXPECT_FALSE(outcome.memory_locked);
    policy = sched_getscheduler(0);
  }).join();
  EXPECT_EQ(policy, SCHED_OTHER);
}

TEST(Realtime, AThreadGoesUnderFifoOrIsToldWhyNot) {
  // In a thread of its own: the policy is per thread, and the test runner's
  // other threads must stay as they are.
  RealtimeOutcome outcome;
  int policy = -1;
  sched_param param{};
  std::thread([&] {
    outcome = enter_realtime(7, "test", /*lock_memory=*/false);
    policy = sched_getscheduler(0);
    sched_getparam(0, &param);
  }).join();
  if (outcome.scheduled) {
    EXPECT_EQ(policy, SCHED_FIFO);
    EXPECT_EQ(param.sched_priority, 7);
  } else {
    EXPECT_EQ(policy, SCHED_OTHER);
    EXPECT_NE(outcome.detail.find("SCHED_FIFO 7"), std::string::npos) << outcome.detail;
  }
  EXPECT_FALSE(outcome.memory_locked);
}

}  // namespace
}  // namespace suspension::node
