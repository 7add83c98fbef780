// The multi-process tests' children (process.h): a child that does not end
// by the test's deadline fails the test, naming it and where its threads
// wait, and is stopped; one that ends is waited on as before.

#include "process.h"

#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>

namespace suspension::test {
namespace {

TEST(ChildProcess, AChildThatEndsGivesItsExitCode) {
  ChildProcess child({"/bin/sh", "-c", "exit 3"});
  EXPECT_EQ(child.wait(), 3);
  EXPECT_EQ(child.wait(), 3);  // again, once reaped
  ChildProcess killed({"/bin/sleep", "30"});
  killed.kill(SIGTERM);
  EXPECT_EQ(killed.wait(), 128 + SIGTERM);
}

// With ctest's TIMEOUT at 25 s the deadline is 5 s after this test process
// started: a child sleeping for a minute is still there then.
TEST(ChildProcess, AChildStillRunningAtTheDeadlineFailsTheTestNamingItAndIsStopped) {
  ASSERT_EQ(::setenv("SUSPENSION_TEST_TIMEOUT_S", "25", 1), 0);
  ChildProcess child({"/bin/sleep", "60"});
  int code = 0;
  EXPECT_NONFATAL_FAILURE(code = child.wait(), "/bin/sleep 60\nwas still running at the test's deadline (5 s");
  EXPECT_EQ(code, 128 + SIGABRT);  // sleep does not catch it
  EXPECT_FALSE(child.alive());
  ::unsetenv("SUSPENSION_TEST_TIMEOUT_S");
}

TEST(ChildProcess, ThreadsOfAProcessNameEachThreadAndWhatItWaitsOn) {
  ChildProcess child({"/bin/sleep", "30"});
  std::string threads;
  for (int i = 0; i < 100 && threads.find(" sleep state S") == std::string::npos; ++i) {
    threads = threads_of(child.pid());  // "sleep" once exec'd, asleep once in nanosleep
    ::usleep(10000);
  }
  EXPECT_NE(threads.find(std::to_string(child.pid()) + " sleep state S wchan "), std::string::npos) << threads;
  EXPECT_NE(threads.find(" syscall "), std::string::npos) << threads;
}

}  // namespace
}  // namespace suspension::test
