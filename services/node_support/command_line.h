#pragma once
// Every program's command line (CLI11): described options, `--opt value`
// and `--opt=value`, `--help` ending in the exit codes the program uses,
// `--version`; a usage error is one line naming the program and the
// option, and exit 2. The exit codes are one table for every program.

#include "node_support/node_options.h"

#include <CLI/CLI.hpp>

#include <initializer_list>
#include <string>

namespace suspension::node {

// The exit codes of every program; each --help lists those it uses.
enum ExitCode : int {
  kExitOk = 0,
  kExitFailed = 1,          // a runtime failure: DDS could not start, a run failed
  kExitUsage = 2,           // the command line or a file given on it (configuration, scenario)
  kExitNoVehicle = 3,       // monitor: no vehicle, a stale one (--once), no answer (--clear)
  kExitNothingCleared = 4,  // monitor --clear: every service answered, nothing was cleared
  kExitDiffers = 5,         // replay --rerun-corner: the re-run's commands differ from the recorded ones
  kExitInterrupted = 130,   // simulator over DDS: stopped by SIGINT or SIGTERM
};

// "suspension-corner 0.1.0 (git 1a2b3c4)": the project's version and the
// commit it was configured from.
std::string version_text(const std::string& program);

// The program's App: its description, --version, and the exit-code table
// of `codes` after the options in --help.
void describe(CLI::App& app, const std::string& program, const std::string& description,
              std::initializer_list<ExitCode> codes);

// --config, --set, --dds-profile, --domain, --log-level and, for a
// service, --clock and --rt-priority, into `options`.
void add_common_options(CLI::App& app, CommonOptions& options, bool config_required, bool service);

// Checks with messages that say what is wanted ("--duration: needs
// seconds > 0, got 'abc'"), for options of a number of seconds and of a
// count.
CLI::Validator positive_seconds();
CLI::Validator positive_count();

// A check from a function that knows the valid names and says why a name
// is not one (`known(name, why)`), e.g. recording::known_topic.
CLI::Validator one_of(bool (*known)(const std::string& name, std::string& why), const std::string& type_name);

// Parses; --help and --version print and exit 0; a usage error prints
// "PROGRAM: what (run with --help for the options)" and exits 2.
void parse_or_exit(CLI::App& app, int argc, char** argv);

}  // namespace suspension::node
