// Logging: levels from the command line, and the rate-limited warning that
// keeps a per-sample problem from flooding the log.

#include "log/logging.h"

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>

#include <sys/stat.h>
#include <unistd.h>

#include <sstream>
#include <string>

namespace suspension::log {
namespace {

TEST(Logging, ParsesEveryLevelName) {
  EXPECT_EQ(parse_level("debug"), spdlog::level::debug);
  EXPECT_EQ(parse_level("warn"), spdlog::level::warn);
  EXPECT_EQ(parse_level("error"), spdlog::level::err);
  EXPECT_EQ(parse_level("off"), spdlog::level::off);
  EXPECT_FALSE(parse_level("loud").has_value());
  EXPECT_FALSE(parse_level("").has_value());
}

TEST(Logging, ChildLoggersAreNamedByComponentAndCorner) {
  EXPECT_EQ(child("corner", "FL")->name(), "corner/FL");
  EXPECT_EQ(child("supervisor")->name(), "supervisor");
  EXPECT_EQ(child("corner", "FL").get(), child("corner", "FL").get());
}

TEST(Logging, RateLimitedWarningLogsFirstThenOncePerIntervalWithCount) {
  std::ostringstream out;
  auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(out);
  auto logger = std::make_shared<spdlog::logger>("rate_test", sink);
  logger->set_pattern("%v");
  RateLimitedWarning warning(logger, std::chrono::milliseconds(100));

  const auto t0 = RateLimitedWarning::Clock::time_point{} + std::chrono::seconds(10);
  warning.warn(t0, "NaN in sample {}", 1);
  for (int i = 2; i <= 50; ++i) warning.warn(t0 + std::chrono::milliseconds(i), "NaN in sample {}", i);
  EXPECT_EQ(warning.suppressed(), 49u);
  warning.warn(t0 + std::chrono::milliseconds(150), "NaN in sample {}", 51);
  EXPECT_EQ(warning.occurrences(), 51u);
  EXPECT_EQ(warning.suppressed(), 0u);

  const std::string text = out.str();
  EXPECT_NE(text.find("NaN in sample 1\n"), std::string::npos) << text;
  EXPECT_NE(text.find("NaN in sample 51 (49 more like this since the last report)"), std::string::npos) << text;
  EXPECT_EQ(text.find("NaN in sample 2\n"), std::string::npos) << text;
}

}  // namespace
}  // namespace suspension::log

// Under systemd the journal is stderr only if JOURNAL_STREAM names it
// (device:inode): a child that inherited the variable but whose stderr was
// redirected elsewhere logs to that stderr.
TEST(Logging, TheJournalIsUsedOnlyWhenJournalStreamNamesStderr) {
  struct stat st {};
  ASSERT_EQ(::fstat(STDERR_FILENO, &st), 0);
  const std::string own = std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino);
  EXPECT_TRUE(suspension::log::stderr_is_journal(own.c_str()));
  EXPECT_FALSE(suspension::log::stderr_is_journal(nullptr));
  EXPECT_FALSE(suspension::log::stderr_is_journal(""));
  EXPECT_FALSE(suspension::log::stderr_is_journal("not:numbers"));
  const std::string other = std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino + 1);
  EXPECT_FALSE(suspension::log::stderr_is_journal(other.c_str()));
}
