// suspension-replay: a recording (suspension-record, suspension-sim
// --record) published back on the bus at its recorded pace, N times
// faster, or as fast as the writers go; or, with --rerun-corner, one
// corner re-run offline on its recorded inputs, its commands compared
// with the recorded ones (corner_rerun.h).

#include "config/vehicle_config.h"
#include "log/logging.h"
#include "node_support/command_line.h"
#include "node_support/crash_report.h"
#include "node_support/node_options.h"
#include "recording/bus_recording.h"
#include "replay/corner_rerun.h"
#include "replay/replay_publisher.h"

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <optional>

namespace {

using namespace suspension;

int rerun(const std::string& path, const config::VehicleConfig& vehicle, const std::string& corner,
          const std::string& report_path) {
  const auto r = replay::rerun_corner(path, vehicle, corner);
  if (!r.ok) {
    spdlog::error("suspension-replay: {}", r.error);
    return node::kExitUsage;
  }
  nlohmann::json j{{"corner", r.corner_id},
                   {"samples", r.samples},
                   {"compared", r.compared},
                   {"identical", r.identical},
                   {"differing", r.differing},
                   {"without_recorded_command", r.without_recorded},
                   {"refused_inputs", r.refused_inputs},
                   {"max_damping_difference_nspm", r.max_damping_difference_nspm}};
  if (r.first_difference) {
    const auto& d = *r.first_difference;
    j["first_difference"] = {{"sequence", d.sequence},
                             {"time_s", d.time_s},
                             {"field", d.field},
                             {"recorded", d.recorded},
                             {"rerun", d.rerun}};
    spdlog::warn(
        "corner {}: {} of {} commands differ; the first at sample {} ({:.3f} s): {} recorded {} re-run {}; "
        "largest damping difference {:.1f} Ns/m",
        corner, r.differing, r.compared, d.sequence, d.time_s, d.field, d.recorded, d.rerun,
        r.max_damping_difference_nspm);
  } else {
    spdlog::info("corner {}: {} samples re-run, all {} recorded commands reproduced bit for bit ({} without one)",
                 corner, r.samples, r.compared, r.without_recorded);
  }
  if (!report_path.empty()) {
    std::ofstream out(report_path);
    out << j.dump(1) << "\n";
    if (!out) {
      spdlog::error("suspension-replay: cannot write '{}'", report_path);
      return node::kExitFailed;
    }
  }
  return r.differing == 0 && r.compared > 0 ? node::kExitOk : node::kExitDiffers;
}

}  // namespace

int main(int argc, char** argv) {
  node::install_crash_report("suspension-replay");
  node::CommonOptions common;
  std::string path, rerun_corner, report;
  replay::ReplayOptions options;
  double discovery_wait_s = 1;
  CLI::App app;
  node::describe(app, "suspension-replay",
                 "Publishes a recording (MCAP, from suspension-record or suspension-sim --record) back on its "
                 "topics, each corner's messages in its partition: at the recorded pace, --rate times faster, or "
                 "--fast. With --rerun-corner ID and --config, runs that corner offline (no DDS) on its recorded "
                 "samples, supervisor commands and vehicle motion and compares its commands with the recorded "
                 "DamperCommands: the same code and configuration reproduce them bit for bit (a lockstep or "
                 "in-process recording); a change shows where they part.",
                 {node::kExitOk, node::kExitFailed, node::kExitUsage, node::kExitDiffers});
  node::add_common_options(app, common, /*config_required=*/false, /*service=*/false);
  app.add_option("recording", path, "the MCAP file")->type_name("FILE.mcap")->required();
  app.add_option("--rate", options.rate, "replay this many times faster than recorded")
      ->type_name("N")
      ->check(CLI::PositiveNumber);
  app.add_flag("--fast", options.fast, "no pacing: as fast as the writers go (reliable streams)");
  app.add_option("--topics", options.topics, "only these DDS topics (default: every one)")
      ->type_name("TOPIC...")
      ->check(node::one_of(recording::known_topic, "TOPIC"));
  app.add_option("--discovery-wait", discovery_wait_s, "before the first message, for readers to match, s")
      ->type_name("S")
      ->check(CLI::NonNegativeNumber);
  auto* rerun_option =
      app.add_option("--rerun-corner", rerun_corner, "re-run this corner offline and compare its commands")
          ->type_name("ID");
  app.add_option("--report", report, "--rerun-corner: the comparison as JSON")->type_name("FILE")->needs(rerun_option);
  node::parse_or_exit(app, argc, argv);
  log::init("replay", "", *log::parse_level(common.log_level));
  if (!rerun_corner.empty() && common.config.empty()) {
    std::fprintf(stderr, "suspension-replay: --rerun-corner needs --config (run with --help for the options)\n");
    return node::kExitUsage;
  }
  if (common.config.empty() && !common.sets.empty()) {
    std::fprintf(stderr, "suspension-replay: --set needs --config (run with --help for the options)\n");
    return node::kExitUsage;
  }
  const auto vehicle =
      common.config.empty() ? std::optional<config::VehicleConfig>(config::VehicleConfig{}) : node::load_config(common);
  if (!vehicle) return node::kExitUsage;
  if (!rerun_corner.empty()) return rerun(path, *vehicle, rerun_corner, report);
  node::install_stop_handlers();
  try {
    options.timing = node::topic_timing(*vehicle, node::Clock::kRealtime);
    options.discovery_wait = std::chrono::milliseconds(static_cast<std::int64_t>(discovery_wait_s * 1000));
    suspension::dds::Participant participant(
        node::participant_options(common, *vehicle, "suspension-replay", "replay"));
    const auto r = replay::replay(participant, path, options, node::stop_flag());
    if (!r.ok) {
      spdlog::error("suspension-replay: {}", r.error);
      return node::kExitUsage;
    }
    for (const auto& [topic, n] : r.skipped_topics) {
      spdlog::warn("suspension-replay: {} messages of '{}' not replayed: not a topic of this version", n, topic);
    }
    spdlog::info("replayed {} messages: {:.2f} s recorded in {:.2f} s{}", r.published, r.recorded_s, r.wall_s,
                 r.interrupted ? " (interrupted)" : "");
    return r.interrupted ? node::kExitInterrupted : node::kExitOk;
  } catch (const std::exception& e) {
    spdlog::error("suspension-replay: {}", e.what());
    return node::kExitFailed;
  }
}
