#pragma once
// Logging shared by every executable: one line per event, naming the
// component and (where there is one) the corner, level from the command line.

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace suspension::log {

// "trace", "debug", "info", "warn", "error", "critical", "off".
std::optional<spdlog::level::level_enum> parse_level(std::string_view name);

// Under systemd with stderr connected to the journal: JOURNAL_STREAM
// ("device:inode") names stderr. Then the lines go to the journal with
// their priority (warning, err, ...) and the logger's name as
// SYSLOG_IDENTIFIER, without a timestamp of their own; else to stderr.
bool stderr_is_journal(const char* journal_stream);

// Sets up the process-wide stderr sink and pattern, and returns the logger of
// this executable, named "component" or "component/corner".
std::shared_ptr<spdlog::logger> init(std::string_view component, std::string_view corner,
                                     spdlog::level::level_enum level);

// A further logger on the same sink (for a sub-part of an executable).
std::shared_ptr<spdlog::logger> child(std::string_view component, std::string_view corner = {});

// For problems that can happen every sample (a NaN on the wire at 1 kHz):
// logs the first occurrence, then at most once per interval with the count
// of what it held back, so the log stays readable and the cost bounded.
class RateLimitedWarning {
 public:
  using Clock = std::chrono::steady_clock;

  RateLimitedWarning(std::shared_ptr<spdlog::logger> logger, std::chrono::milliseconds interval)
      : logger_(std::move(logger)), interval_(interval) {}

  template <typename... Args>
  void warn(Clock::time_point now, spdlog::format_string_t<Args...> fmt, Args&&... args) {
    ++occurrences_;
    if (last_logged_ && now - *last_logged_ < interval_) {
      ++suppressed_;
      return;
    }
    const std::string text = fmt::format(fmt, std::forward<Args>(args)...);
    if (suppressed_ > 0) {
      logger_->warn("{} ({} more like this since the last report)", text, suppressed_);
    } else {
      logger_->warn("{}", text);
    }
    suppressed_ = 0;
    last_logged_ = now;
  }

  template <typename... Args>
  void warn(spdlog::format_string_t<Args...> fmt, Args&&... args) {
    warn(Clock::now(), fmt, std::forward<Args>(args)...);
  }

  std::uint64_t occurrences() const { return occurrences_; }
  std::uint64_t suppressed() const { return suppressed_; }

 private:
  std::shared_ptr<spdlog::logger> logger_;
  std::chrono::milliseconds interval_;
  std::optional<Clock::time_point> last_logged_;
  std::uint64_t occurrences_ = 0;
  std::uint64_t suppressed_ = 0;
};

}  // namespace suspension::log
