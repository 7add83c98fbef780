#include "log/logging.h"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/sinks/systemd_sink.h>

#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <utility>

namespace suspension::log {
namespace {

std::string logger_name(std::string_view component, std::string_view corner) {
  std::string name(component);
  if (!corner.empty()) {
    name += '/';
    name += corner;
  }
  return name;
}

bool to_journal() {
  static const bool journal = stderr_is_journal(std::getenv("JOURNAL_STREAM"));
  return journal;
}

spdlog::sink_ptr shared_sink() {
  static const spdlog::sink_ptr sink = to_journal()
                                           ? spdlog::sink_ptr(std::make_shared<spdlog::sinks::systemd_sink_mt>())
                                           : spdlog::sink_ptr(std::make_shared<spdlog::sinks::stderr_color_sink_mt>());
  return sink;
}

// The journal keeps its own time and priority: the message alone.
const char* pattern() {
  return to_journal() ? "%v" : "%Y-%m-%dT%H:%M:%S.%e %^%-5l%$ [%n] %v";
}

}  // namespace

bool stderr_is_journal(const char* journal_stream) {
  if (journal_stream == nullptr) return false;
  unsigned long long device = 0, inode = 0;
  if (std::sscanf(journal_stream, "%llu:%llu", &device, &inode) != 2) return false;
  struct stat st {};
  if (::fstat(STDERR_FILENO, &st) != 0) return false;
  return static_cast<unsigned long long>(st.st_dev) == device && static_cast<unsigned long long>(st.st_ino) == inode;
}

std::optional<spdlog::level::level_enum> parse_level(std::string_view name) {
  static constexpr std::array<std::pair<std::string_view, spdlog::level::level_enum>, 7> levels{{
      {"trace", spdlog::level::trace},
      {"debug", spdlog::level::debug},
      {"info", spdlog::level::info},
      {"warn", spdlog::level::warn},
      {"error", spdlog::level::err},
      {"critical", spdlog::level::critical},
      {"off", spdlog::level::off},
  }};
  for (const auto& [text, level] : levels) {
    if (text == name) return level;
  }
  return std::nullopt;
}

std::shared_ptr<spdlog::logger> init(std::string_view component, std::string_view corner,
                                     spdlog::level::level_enum level) {
  auto logger = child(component, corner);
  spdlog::set_default_logger(logger);
  spdlog::set_level(level);
  spdlog::set_pattern(pattern());
  spdlog::flush_on(spdlog::level::warn);
  return logger;
}

std::shared_ptr<spdlog::logger> child(std::string_view component, std::string_view corner) {
  const std::string name = logger_name(component, corner);
  if (auto existing = spdlog::get(name)) return existing;
  auto logger = std::make_shared<spdlog::logger>(name, shared_sink());
  logger->set_level(spdlog::get_level());
  logger->set_pattern(pattern());
  spdlog::register_logger(logger);
  return logger;
}

}  // namespace suspension::log
