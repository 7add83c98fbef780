#include "node_support/command_line.h"

#include "log/logging.h"
#include "node_support/realtime.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#ifndef SUSPENSION_VERSION
#define SUSPENSION_VERSION "unknown"
#endif
#include "suspension_revision.h"  // SUSPENSION_REVISION, written at build time

namespace suspension::node {
namespace {

const char* meaning(ExitCode code) {
  switch (code) {
    case kExitOk:
      return "ok";
    case kExitFailed:
      return "failed at run time (DDS could not start, the run failed)";
    case kExitUsage:
      return "bad command line, configuration or scenario (the message names what and where)";
    case kExitNoVehicle:
      return "no vehicle found, the vehicle is stale (--once), or nobody answered (--clear)";
    case kExitNothingCleared:
      return "every service answered and nothing was cleared (--clear)";
    case kExitDiffers:
      return "the re-run's commands differ from the recorded ones (--rerun-corner)";
    case kExitInterrupted:
      return "stopped by SIGINT or SIGTERM (the report covers what ran)";
  }
  return "?";
}

}  // namespace

std::string version_text(const std::string& program) {
  return program + " " + SUSPENSION_VERSION + " (git " + SUSPENSION_REVISION + ")";
}

void describe(CLI::App& app, const std::string& program, const std::string& description,
              std::initializer_list<ExitCode> codes) {
  app.name(program);
  app.description(description);
  app.set_version_flag("--version", version_text(program), "print the version and exit");
  std::string footer = "Exit codes:";
  for (const auto code : codes) {
    char line[160];
    std::snprintf(line, sizeof line, "\n  %3d  %s", static_cast<int>(code), meaning(code));
    footer += line;
  }
  app.footer(footer);
  app.option_defaults()->always_capture_default();
  // An option given twice takes the last (as a shell's alias and an
  // explicit option would); lists (--set) take every one.
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
}

void add_common_options(CLI::App& app, CommonOptions& o, bool config_required, bool service) {
  auto* config = app.add_option("--config", o.config, "the vehicle's configuration (protobuf text)")->type_name("FILE");
  if (config_required) {
    config->required();
  } else {
    config->description(
        "the vehicle's configuration (protobuf text), for its DDS profile, domain and topic timing "
        "(default: the schema's defaults)");
  }
  app.add_option("--set", o.sets, "override one configuration field, path=value (repeatable)")
      ->type_name("PATH=VALUE")
      ->default_str("")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->allow_extra_args(false);
  app.add_option("--dds-profile", o.dds_profile,
                 "Fast DDS XML profile file (default: the configuration's, else deploy/dds/local.xml)")
      ->type_name("FILE");
  app.add_option_function<std::uint32_t>(
         "--domain", [&o](const std::uint32_t& domain) { o.domain = domain; },
         "DDS domain id 0..232 (default: the configuration's)")
      ->type_name("N")
      ->check(CLI::Range(0, 232));
  app.add_option("--log-level", o.log_level, "trace, debug, info, warn, error or off")
      ->check(CLI::Validator(
          [](std::string& level) {
            return log::parse_level(level) ? std::string() : "unknown log level '" + level + "'";
          },
          "LEVEL"));
  if (!service) return;
  app.add_option_function<std::string>(
         "--clock",
         [&o](const std::string& clock) { o.clock = clock == "lockstep" ? Clock::kLockstep : Clock::kRealtime; },
         "realtime (the vehicle's own period) or lockstep (every sample waited for)")
      ->check(CLI::IsMember({"realtime", "lockstep"}))
      ->type_name("realtime|lockstep")
      ->default_str(o.clock == Clock::kLockstep ? "lockstep" : "realtime");
  app.add_option("--rt-priority", o.rt_priority, "SCHED_FIFO priority 1..99 for the loop's threads (0: off)")
      ->check(CLI::Range(0, 99));
}

CLI::Validator positive_seconds() {
  return CLI::Validator(
      [](std::string& text) {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        const bool ok = !text.empty() && end == text.c_str() + text.size() && std::isfinite(value) && value > 0;
        return ok ? std::string() : "needs seconds > 0, got '" + text + "'";
      },
      "S>0");
}

CLI::Validator positive_count() {
  return CLI::Validator(
      [](std::string& text) {
        const bool digits =
            !text.empty() && text.size() <= 9 && text.find_first_not_of("0123456789") == std::string::npos;
        return digits && std::stol(text) > 0 ? std::string() : "needs a positive whole number, got '" + text + "'";
      },
      "N>0");
}

CLI::Validator one_of(bool (*known)(const std::string& name, std::string& why), const std::string& type_name) {
  return CLI::Validator(
      [known](std::string& text) {
        std::string why;
        return known(text, why) ? std::string() : why;
      },
      type_name);
}

void parse_or_exit(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& done) {  // --help, --version
    std::exit(app.exit(done));
  } catch (const CLI::ParseError& error) {
    std::fprintf(stderr, "%s: %s (run with --help for the options)\n", app.get_name().c_str(), error.what());
    std::exit(kExitUsage);
  }
}

}  // namespace suspension::node
