// suspension-sim: the vehicle simulator.
//   suspension-sim [run] --config FILE --scenario FILE [--report FILE] [--trace FILE]
//   suspension-sim conflict --config FILE --scenario FILE [--report FILE] [--points N]
//     (the passive curve, and the configured controller's point on it;
//     --passive-curve REPORT takes the curve from an earlier conflict report)
// Common options: --controller KIND (PASSIVE, SKYHOOK, SKYHOOK_ON_OFF,
// GROUNDHOOK, HYBRID, LQ, ADAPTIVE_LQ), --set path=value (vehicle config), --scenario-set path=value,
// --duration S, --seed N, --trace-every N, --quiet. Exit 2 on bad input, 1 on failure.

#include "config/scenario_config.h"
#include "config/vehicle_config.h"
#include "files/regular_file.h"
#include "log/logging.h"
#include "node_support/crash_report.h"
#include "node_support/realtime.h"
#include "sim/conflict.h"
#include "sim/dds_link.h"
#include "sim/report_json.h"
#include "sim/simulation.h"

#include <google/protobuf/text_format.h>

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

namespace suspension::sim {
namespace {

// --dds: SIGINT/SIGTERM ended the run before the scenario's end (the
// shells' code for Ctrl-C); the report covers what ran.
constexpr int kExitInterrupted = 130;

struct Args {
  std::string command = "run";
  std::string config, scenario, report, trace, passive_curve;
  std::vector<std::string> sets, scenario_sets;
  int trace_every = 1;
  int points = 14;
  bool quiet = false;
  std::string log_level = "info";
  // --dds: the services are processes (suspension-corner, -supervisor).
  bool dds = false;
  bool with_supervisor = true;
  suspension::node::Clock clock = suspension::node::Clock::kLockstep;
  std::string dds_profile;
  std::optional<std::uint32_t> domain;
  int discovery_timeout_s = 30;
  // Lockstep: one sample's wait for every answer (three such in a row give
  // the run up, naming who did not answer).
  int lockstep_timeout_ms = 5000;
  // --duration: the run is cut to this many seconds; what the scenario
  // has after it is left out (and said so), not an error.
  std::optional<double> duration_s;
  int rt_priority = 0;  // --dds only: SCHED_FIFO for the vehicle's clock (node_support/realtime.h)
  // In-process only: the services' snapshots from an earlier run, and where
  // this run's go (one file per corner and the supervisor's).
  std::string restore_from, save_to;
};

constexpr const char* kUsage =
    "usage: suspension-sim [run|conflict] --config FILE --scenario FILE [--report FILE]\n"
    "         [--trace FILE] [--trace-every N] [--points N] [--controller KIND]\n"
    "         [--passive-curve REPORT] [--set path=value]...\n"
    "         [--scenario-set path=value]... [--duration S] [--seed N] [--quiet]\n"
    "         [--restore-from DIR] [--save-to DIR]\n"
    "         [--log-level trace|debug|info|warn|error|off]\n"
    "         [--dds [--clock lockstep|realtime] [--dds-profile FILE] [--domain N]\n"
    "          [--no-supervisor] [--discovery-timeout S] [--lockstep-timeout-ms N]\n"
    "          [--rt-priority N]]\n"
    "exit: 0 done, 1 failed, 2 bad usage, 130 --dds run stopped by SIGINT/SIGTERM\n"
    "      (the report covers what ran and says interrupted)\n";

[[noreturn]] void usage_error(const std::string& message) {
  std::cerr << "suspension-sim: " << message << "\n" << kUsage;
  std::exit(2);
}

int to_int(const std::string& flag, const std::string& value) {
  try {
    std::size_t used = 0;
    const int v = std::stoi(value, &used);
    if (used == value.size() && v > 0) return v;
  } catch (const std::exception&) {
  }
  usage_error(flag + " needs a positive whole number, got '" + value + "'");
}

double to_seconds(const std::string& flag, const std::string& value) {
  try {
    std::size_t used = 0;
    const double v = std::stod(value, &used);
    if (used == value.size() && v > 0 && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  usage_error(flag + " needs seconds > 0, got '" + value + "'");
}

// The scenario cut to `duration_s`: faults and manoeuvres that start at or
// after the end are left out, each said in the log; one that runs past the
// end is cut with the run. The result is checked like a file (the range
// of duration_s among it).
config::Loaded<config::Scenario> cut_to(const config::Scenario& scenario, double duration_s,
                                        const config::VehicleConfig& vehicle, spdlog::logger& logger) {
  config::Scenario cut = scenario;
  cut.set_duration_s(duration_s);
  cut.clear_fault();
  for (const auto& f : scenario.fault()) {
    if (f.start_s() >= duration_s) {
      logger.info("--duration {:g}: left out {} at {} from {:g} s (after the end)", duration_s,
                  config::FaultType_Name(f.type()), f.corner(), f.start_s());
      continue;
    }
    *cut.add_fault() = f;
  }
  cut.clear_manoeuvre();
  for (const auto& m : scenario.manoeuvre()) {
    if (m.start_s() >= duration_s) {
      logger.info("--duration {:g}: left out {} from {:g} s (after the end)", duration_s,
                  config::Manoeuvre::Kind_Name(m.kind()), m.start_s());
      continue;
    }
    *cut.add_manoeuvre() = m;
  }
  std::string text;
  google::protobuf::TextFormat::PrintToString(cut, &text);
  return config::parse_scenario(text, "--duration " + std::to_string(duration_s), {}, &vehicle);
}

Args parse(int argc, char** argv) {
  Args args;
  int i = 1;
  if (i < argc && argv[i][0] != '-') args.command = argv[i++];
  if (args.command != "run" && args.command != "conflict") usage_error("unknown command '" + args.command + "'");
  for (; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") {
      std::cout << kUsage;
      std::exit(0);
    }
    if (flag == "--quiet") {
      args.quiet = true;
      continue;
    }
    if (flag == "--dds") {
      args.dds = true;
      continue;
    }
    if (flag == "--no-supervisor") {
      args.with_supervisor = false;
      continue;
    }
    if (i + 1 >= argc) usage_error(flag + " needs a value");
    const std::string value = argv[++i];
    if (flag == "--config")
      args.config = value;
    else if (flag == "--scenario")
      args.scenario = value;
    else if (flag == "--report")
      args.report = value;
    else if (flag == "--trace")
      args.trace = value;
    else if (flag == "--trace-every")
      args.trace_every = to_int(flag, value);
    else if (flag == "--points")
      args.points = to_int(flag, value);
    else if (flag == "--set")
      args.sets.push_back(value);
    else if (flag == "--scenario-set")
      args.scenario_sets.push_back(value);
    else if (flag == "--duration")
      args.duration_s = to_seconds(flag, value);
    else if (flag == "--seed")
      args.scenario_sets.push_back("seed=" + value);
    else if (flag == "--restore-from")
      args.restore_from = value;
    else if (flag == "--save-to")
      args.save_to = value;
    else if (flag == "--log-level")
      args.log_level = value;
    else if (flag == "--controller")
      args.sets.push_back("controller.kind=" + value);
    else if (flag == "--passive-curve")
      args.passive_curve = value;
    else if (flag == "--clock") {
      if (value == "lockstep")
        args.clock = node::Clock::kLockstep;
      else if (value == "realtime")
        args.clock = node::Clock::kRealtime;
      else
        usage_error("--clock is lockstep or realtime, got '" + value + "'");
    } else if (flag == "--dds-profile")
      args.dds_profile = value;
    else if (flag == "--domain") {
      if (value.empty() || value.find_first_not_of("0123456789") != std::string::npos || value.size() > 3 ||
          std::stoi(value) > 232) {
        usage_error("--domain needs a DDS domain id 0..232, got '" + value + "'");
      }
      args.domain = static_cast<std::uint32_t>(std::stoi(value));
    } else if (flag == "--discovery-timeout")
      args.discovery_timeout_s = to_int(flag, value);
    else if (flag == "--lockstep-timeout-ms") {
      args.lockstep_timeout_ms = to_int(flag, value);
      if (args.lockstep_timeout_ms < 1) usage_error("--lockstep-timeout-ms needs a positive number of ms");
    } else if (flag == "--rt-priority") {
      if (!node::parse_rt_priority(value, args.rt_priority)) {
        usage_error("--rt-priority needs 0 (off) or a SCHED_FIFO priority 1..99, got '" + value + "'");
      }
    } else
      usage_error("unknown option '" + flag + "'");
  }
  if (!log::parse_level(args.log_level)) usage_error("unknown log level '" + args.log_level + "'");
  if (args.config.empty()) usage_error("--config is required");
  if (args.scenario.empty()) usage_error("--scenario is required");
  if (args.dds && args.command != "run") usage_error("--dds runs one scenario ('run'), not '" + args.command + "'");
  return args;
}

void print_summary(const report::RunReport& r) {
  std::fprintf(stderr, "%s on %s, %s, %.1f s (%.0fx real time)\n", r.scenario().c_str(), r.vehicle_name().c_str(),
               r.controller().c_str(), r.duration_s(), r.real_time_factor());
  std::fprintf(stderr, "  %-8s %9s %9s %12s %12s %10s\n", "corner", "comfort", "safety", "travel rms", "travel max",
               "lift-off");
  for (const auto& c : r.corners()) {
    std::fprintf(stderr, "  %-8s %9.4f %9.4f %10.1f mm %10.1f mm %8.3f s\n", c.id().c_str(), c.comfort(), c.safety(),
                 1000 * c.travel_rms_m(), 1000 * c.travel_max_m(), c.lift_off_s());
  }
  const auto& v = r.vehicle();
  std::fprintf(stderr, "  %-8s %9.4f %9.4f   roll rms %.2f deg (max %.2f), pitch rms %.2f deg (max %.2f)\n", "vehicle",
               v.comfort(), v.safety(), v.roll_rms_rad() * 57.2958, v.roll_max_rad() * 57.2958,
               v.pitch_rms_rad() * 57.2958, v.pitch_max_rad() * 57.2958);
  for (const auto& f : r.faults()) {
    std::fprintf(stderr, "  fault %s at %s injected at %.3f s\n", f.type().c_str(), f.corner().c_str(),
                 f.injected_at_s());
  }
}

int run(const Args& args) {
  const auto logger = log::init("sim", "", *log::parse_level(args.log_level));
  const auto vehicle = config::load_vehicle_config(args.config, args.sets);
  if (!vehicle.ok()) {
    for (const auto& error : vehicle.errors) logger->error("{}", error.to_string());
    return 2;
  }
  auto scenario = config::load_scenario(args.scenario, args.scenario_sets, &vehicle.value);
  if (scenario.ok() && args.duration_s) scenario = cut_to(scenario.value, *args.duration_s, vehicle.value, *logger);
  if (!scenario.ok()) {
    for (const auto& error : scenario.errors) logger->error("{}", error.to_string());
    return 2;
  }
  for (const auto* output : {&args.report, &args.trace}) {
    std::string why;
    if (!output->empty() && !files::writable_output(*output, why)) {
      logger->error("{}", why);
      return 2;
    }
  }
  logger->info("{} {} on {} ({} corners), {:.1f} s, seed {}", args.command, scenario.value.name(), vehicle.value.name(),
               vehicle.value.corner_size(), scenario.value.duration_s(), scenario.value.seed());
  const bool show_progress = !args.quiet && isatty(STDERR_FILENO) != 0;
  report::RunReport result;
  if (args.command == "conflict") {
    ConflictOptions options;
    options.points = args.points;
    const bool passive = vehicle.value.controller().kind() == config::ControllerConfig::PASSIVE;
    if (!args.passive_curve.empty()) {
      if (passive) usage_error("--passive-curve places a controller on a curve; this run's controller is PASSIVE");
      report::RunReport before;
      read_json(args.passive_curve, before);
      if (before.passive_curve_size() < 2) {
        logger->error("{}: has no passive_curve (at least 2 points needed)", args.passive_curve);
        return 2;
      }
      result = controlled_against(vehicle.value, scenario.value,
                                  {before.passive_curve().begin(), before.passive_curve().end()});
    } else {
      result = passive ? passive_conflict_curve(vehicle.value, scenario.value, options)
                       : controlled_conflict(vehicle.value, scenario.value, options);
    }
    result.set_config(args.config);
    if (!args.quiet) {
      for (const auto& p : result.passive_curve()) {
        std::fprintf(stderr, "  damping %7.0f Ns/m: comfort %.4f, safety %.4f\n", p.damping_nspm(), p.comfort(),
                     p.safety());
      }
      if (result.has_controlled()) {
        std::fprintf(
            stderr,
            "  %s: comfort %.4f, safety %.4f: comfort %+.1f %% at equal safety%s, safety %+.1f %% at equal comfort\n",
            result.controlled().controller().c_str(), result.controlled().comfort(), result.controlled().safety(),
            100 * result.comfort_improvement_at_equal_safety(),
            result.safety_beyond_passive_curve() ? " (safer than any passive setting)" : "",
            100 * result.safety_improvement_at_equal_comfort());
      }
    }
  } else {
    SimOptions options;
    if (args.dds && (!args.restore_from.empty() || !args.save_to.empty())) {
      usage_error(
          "--restore-from and --save-to are for in-process runs (over DDS the services keep their own "
          "snapshots: suspension-corner and suspension-supervisor --snapshot)");
    }
    options.restore_from_dir = args.restore_from;
    options.save_to_dir = args.save_to;
    options.trace_path = args.trace;
    options.trace_every = args.trace_every;
    options.config_name = args.config;
    std::unique_ptr<DdsLink> link;
    DdsLink* dds_link = nullptr;
    if (show_progress) {
      // One live line: vehicle time, each corner's mode as its CornerState
      // says, and over DDS the share of commands in time.
      options.progress = [&dds_link, &vehicle](const Simulation& s) {
        std::string line;
        for (int i = 0; i < vehicle.value.corner_size(); ++i) {
          const auto& state = s.services().state(i);
          const char* mode = !state                                           ? "-"
                             : state->mode == corner::ActuatorMode::kFailSafe ? "FAIL-SAFE"
                             : state->mode == corner::ActuatorMode::kPassive  ? "passive"
                             : state->supervisor_lost                         ? "local"
                                                                              : "ok";
          line += "  " + vehicle.value.corner(i).id() + " " + mode;
        }
        if (dds_link != nullptr)
          line += "  in time " + std::to_string(std::lround(100 * dds_link->within_period_share())) + " %";
        std::fprintf(stderr, "\r  %6.1f / %.1f s%s   ", s.time_s(), s.duration_s(), line.c_str());
        if (s.time_s() >= s.duration_s()) std::fprintf(stderr, "\n");
      };
    }
    if (args.dds) {
      // Ctrl-C or a service manager's stop ends the run at the current
      // sample with a report of what ran, and the participant leaves
      // cleanly (killed by the default action, it would leave its shared-
      // memory segment and its references on the services' ports behind).
      node::install_stop_handlers();
      options.stop = &node::stop_flag();
      DdsLinkOptions dds_options;
      dds_options.clock = args.clock;
      dds_options.expect_supervisor = args.with_supervisor;
      dds_options.discovery_timeout = std::chrono::seconds(args.discovery_timeout_s);
      dds_options.lockstep_timeout = std::chrono::milliseconds(args.lockstep_timeout_ms);
      node::CommonOptions common;
      common.config = args.config;
      common.dds_profile = args.dds_profile;
      common.domain = args.domain;
      dds_options.participant = node::participant_options(common, vehicle.value, "suspension-sim");
      dds_options.stop = &node::stop_flag();
      node::enter_realtime(args.rt_priority, "suspension-sim");
      link = std::make_unique<DdsLink>(vehicle.value, dds_options);
      link->wait_for_services();
      dds_link = link.get();
    }
    Simulation simulation(vehicle.value, scenario.value, options, std::move(link));
    for (const auto& line : simulation.restored()) spdlog::info("sim: {}", line);
    result = simulation.run();
    if (dds_link != nullptr)
      *result.mutable_loop() = dds_link->loop_report();
    else
      result.mutable_loop()->set_transport("in-process");
    if (!args.quiet) print_summary(result);
  }
  if (args.report.empty()) {
    std::cout << to_json(result) << "\n";
  } else {
    write_json(args.report, result);
    logger->info("report written to {}", args.report);
  }
  if (result.interrupted()) {
    logger->warn("interrupted at {:.3f} s of {:.1f} s", result.duration_s(), scenario.value.duration_s());
    return kExitInterrupted;
  }
  return 0;
}

}  // namespace
}  // namespace suspension::sim

int main(int argc, char** argv) {
  suspension::node::install_crash_report("suspension-sim");
  const auto args = suspension::sim::parse(argc, argv);
  try {
    return suspension::sim::run(args);
  } catch (const std::exception& error) {
    spdlog::error("suspension-sim: {}", error.what());
    return suspension::node::stop_requested() ? suspension::sim::kExitInterrupted : 1;
  }
}
