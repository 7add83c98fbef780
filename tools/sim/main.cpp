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
#include "node_support/command_line.h"
#include "node_support/crash_report.h"
#include "node_support/realtime.h"
#include "sim/conflict.h"
#include "sim/dds_link.h"
#include "sim/recording_tap.h"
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
constexpr int kExitInterrupted = node::kExitInterrupted;

[[noreturn]] void usage_error(const std::string& message) {
  std::fprintf(stderr, "suspension-sim: %s (run with --help for the options)\n", message.c_str());
  std::exit(node::kExitUsage);
}

struct Args {
  std::string command = "run";
  // --config, --set, --log-level, --clock, --dds-profile, --domain,
  // --rt-priority: as every program takes them (command_line.h).
  node::CommonOptions common;
  std::string scenario, report, trace, passive_curve, record;
  std::vector<std::string> scenario_sets;
  int trace_every = 1;
  int points = 14;
  bool quiet = false;
  // --dds: the services are processes (suspension-corner, -supervisor).
  bool dds = false;
  bool with_supervisor = true;
  int discovery_timeout_s = 30;
  // Lockstep: one sample's wait for every answer (three such in a row give
  // the run up, naming who did not answer).
  int lockstep_timeout_ms = 5000;
  // --duration: the run is cut to this many seconds; what the scenario
  // has after it is left out (and said so), not an error.
  std::optional<double> duration_s;
  // In-process only: the services' snapshots from an earlier run, and where
  // this run's go (one file per corner and the supervisor's).
  std::string restore_from, save_to;
};

// The scenario cut to `duration_s`: faults and manoeuvres that start at or
// after the end are left out, each said in the log; one that runs past the
// end is cut with the run. The result is checked like a file (the range
// of duration_s among it).
config::Loaded<config::Scenario> cut_to(const config::Scenario& scenario, double duration_s,
                                        const config::VehicleConfig& vehicle, spdlog::logger& logger) {
  if (scenario.warmup_s() >= duration_s) {
    // Said here, not by the check of the cut text: its positions would
    // point into text nobody wrote.
    config::Loaded<config::Scenario> refused;
    refused.errors.push_back({fmt::format("--duration {:g}", duration_s), 0, 0, "warmup_s",
                              fmt::format("the run would end inside the scenario's {:g} s warm-up, so its ride "
                                          "metrics would be empty (a longer --duration, or --scenario-set warmup_s=S)",
                                          scenario.warmup_s())});
    return refused;
  }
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
  return config::parse_scenario(text, fmt::format("--duration {:g}", duration_s), {}, &vehicle);
}

Args parse(int argc, char** argv) {
  Args args;
  auto& common = args.common;
  common.clock = node::Clock::kLockstep;
  CLI::App app;
  node::describe(app, "suspension-sim",
                 "The vehicle simulator: the full car on its road with its manoeuvres, sensors and faults, closed "
                 "in-process over the services' cores, or over DDS with the services as processes (--dds). "
                 "'conflict' measures the passive comfort/safety curve and places the configured controller on it.",
                 {node::kExitOk, node::kExitFailed, node::kExitUsage, node::kExitInterrupted});
  app.add_option("command", args.command, "run (default) or conflict")->check(CLI::IsMember({"run", "conflict"}));
  node::add_common_options(app, common, /*config_required=*/true, /*service=*/true);
  app.add_option("--scenario", args.scenario, "the scenario (protobuf text)")->type_name("FILE")->required();
  app.add_option("--report", args.report, "where the JSON report goes")->type_name("FILE");
  app.add_option("--trace", args.trace, "a CSV time series of truth and sensors")->type_name("FILE");
  app.add_option("--record", args.record,
                 "in-process: what the services would have put on the bus, as an MCAP file (suspension-record's "
                 "format; over --dds run suspension-record beside the vehicle)")
      ->type_name("FILE.mcap");
  app.add_option("--trace-every", args.trace_every, "write every n-th sample to the trace")
      ->type_name("N")
      ->check(node::positive_count());
  app.add_option("--points", args.points, "conflict: passive damping settings on the curve")
      ->type_name("N")
      ->check(node::positive_count());
  app.add_option_function<std::string>(
      "--controller", [&common](const std::string& kind) { common.sets.push_back("controller.kind=" + kind); },
      "the controller (as --set controller.kind=KIND)");
  app.add_option("--passive-curve", args.passive_curve, "conflict: the passive curve of an earlier report")
      ->type_name("REPORT");
  app.add_option("--scenario-set", args.scenario_sets, "override one scenario field, path=value (repeatable)")
      ->type_name("PATH=VALUE")
      ->default_str("")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->allow_extra_args(false);
  app.add_option_function<double>(
         "--duration", [&args](const double& s) { args.duration_s = s; },
         "cut the run to this many seconds (what starts later is left out, and said so)")
      ->type_name("S")
      ->check(node::positive_seconds());
  app.add_option_function<std::string>(
      "--seed", [&args](const std::string& seed) { args.scenario_sets.push_back("seed=" + seed); },
      "the scenario's seed (as --scenario-set seed=N)");
  app.add_flag("--quiet", args.quiet, "no progress and no summary on stderr");
  app.add_option("--restore-from", args.restore_from,
                 "in-process: restore what the services learned from this folder's snapshots")
      ->type_name("DIR");
  app.add_option("--save-to", args.save_to, "in-process: save what the services learned to this folder")
      ->type_name("DIR");
  app.add_flag("--dds", args.dds, "the services are processes on DDS (suspension-corner, suspension-supervisor)");
  app.add_flag("!--no-supervisor", args.with_supervisor, "--dds: run the corners without the supervisor");
  app.add_option("--discovery-timeout", args.discovery_timeout_s, "--dds: how long to wait for the services, s")
      ->type_name("S")
      ->check(node::positive_count());
  app.add_option("--lockstep-timeout-ms", args.lockstep_timeout_ms,
                 "--dds lockstep: one sample's wait for every answer, ms (three in a row give the run up)")
      ->type_name("MS")
      ->check(node::positive_count());
  node::parse_or_exit(app, argc, argv);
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

// Both readings against the passive curve, what each flag says, and the
// smaller reading the controllers are ranked by.
void print_controlled(const report::RunReport& r) {
  std::fprintf(stderr, "  %s: comfort %.4f, safety %.4f\n", r.controlled().controller().c_str(),
               r.controlled().comfort(), r.controlled().safety());
  std::fprintf(stderr, "    comfort %+.1f %% at equal safety%s\n", 100 * r.comfort_improvement_at_equal_safety(),
               r.less_safe_than_every_passive_setting() ? " (less safe than every passive setting: no equal safety)"
               : r.safety_beyond_passive_curve()        ? " (safer than any passive setting)"
                                                        : "");
  std::fprintf(stderr, "    safety  %+.1f %% at equal comfort%s\n", 100 * r.safety_improvement_at_equal_comfort(),
               r.comfort_beyond_passive_curve() ? " (more comfortable than any passive setting)" : "");
  std::fprintf(stderr, "    gain over the passive curve %+.1f %% (the smaller of the two)%s\n",
               100 * r.gain_over_passive_curve(), r.safety_below_passive_curve() ? ": BELOW the curve in safety" : "");
}

int run(const Args& args) {
  const auto logger = log::init("sim", "", *log::parse_level(args.common.log_level));
  const auto vehicle = config::load_vehicle_config(args.common.config, args.common.sets);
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
  if (args.dds && !args.record.empty()) {
    usage_error("--record is for in-process runs; over --dds, run suspension-record beside the vehicle");
  }
  if (args.command != "run" && !args.record.empty()) usage_error("--record records one run ('run')");
  for (const auto* output : {&args.report, &args.trace, &args.record}) {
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
    result.set_config(args.common.config);
    if (!args.quiet) {
      for (const auto& p : result.passive_curve()) {
        std::fprintf(stderr, "  damping %7.0f Ns/m: comfort %.4f, safety %.4f\n", p.damping_nspm(), p.comfort(),
                     p.safety());
      }
      if (result.has_controlled()) print_controlled(result);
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
    options.config_name = args.common.config;
    std::optional<recording::BusRecording> recording;
    std::optional<RecordingTap> tap;
    if (!args.record.empty()) {
      recording.emplace(recording::RecordingOptions{.path = args.record,
                                                    .metadata = {{"recorder", node::version_text("suspension-sim")}}});
      std::vector<std::string> ids;
      for (const auto& c : vehicle.value.corner()) ids.push_back(c.id());
      tap.emplace(*recording, ids);
      options.bus_tap = &*tap;
    }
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
      dds_options.clock = args.common.clock;
      dds_options.expect_supervisor = args.with_supervisor;
      dds_options.discovery_timeout = std::chrono::seconds(args.discovery_timeout_s);
      dds_options.lockstep_timeout = std::chrono::milliseconds(args.lockstep_timeout_ms);
      dds_options.participant = node::participant_options(args.common, vehicle.value, "suspension-sim", "vehicle");
      dds_options.stop = &node::stop_flag();
      node::enter_realtime(args.common.rt_priority, "suspension-sim");
      link = std::make_unique<DdsLink>(vehicle.value, dds_options);
      link->wait_for_services();
      dds_link = link.get();
    }
    Simulation simulation(vehicle.value, scenario.value, options, std::move(link));
    for (const auto& line : simulation.restored()) spdlog::info("sim: {}", line);
    result = simulation.run();
    if (recording) {
      recording->finish();
      logger->info("recording written to {}: {} messages, {:.2f} MB", args.record, recording->messages(),
                   static_cast<double>(recording->bytes()) * 1e-6);
    }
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
