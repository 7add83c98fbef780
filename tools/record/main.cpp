// suspension-record: joins a running vehicle and writes what its bus
// carries, every suspension topic of every partition, to an MCAP file
// (common/recording) that Foxglove and any MCAP reader open. SIGINT and
// SIGTERM (or --duration) finish the file; a recorder killed outright
// leaves a file readable up to its last chunk (written at least every
// second).

#include "log/logging.h"
#include "node_support/command_line.h"
#include "node_support/crash_report.h"
#include "node_support/node_options.h"
#include "node_support/realtime.h"
#include "record/bus_recorder.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <optional>
#include <thread>

int main(int argc, char** argv) {
  using namespace suspension;
  node::install_crash_report("suspension-record");
  node::CommonOptions common;
  recording::RecordingOptions rec;
  double duration_s = 0, split_s = 0, split_mb = 0;
  bool lossless = false;
  CLI::App app;
  node::describe(app, "suspension-record",
                 "Records every suspension topic (all partitions) of a running vehicle to an MCAP file: one channel "
                 "per DDS topic, the messages as the writers sent them (CDR), each topic's IDL as its schema, "
                 "chunked and zstd-compressed, with the summary and indexes a viewer seeks with. Log time: when the "
                 "message arrived (system clock); publish time: the vehicle time it carries.",
                 {node::kExitOk, node::kExitFailed, node::kExitUsage});
  node::add_common_options(app, common, /*config_required=*/false, /*service=*/false);
  app.add_option("--out", rec.path, "the MCAP file to write (FILE_0.mcap, FILE_1.mcap, ... with a split)")
      ->type_name("FILE.mcap")
      ->required();
  app.add_option("--topics", rec.topics, "only these DDS topics (default: every one)")
      ->type_name("TOPIC...")
      ->check(node::one_of(recording::known_topic, "TOPIC"));
  app.add_option("--duration", duration_s, "stop after this long (default: at SIGINT or SIGTERM)")
      ->type_name("S")
      ->check(node::positive_seconds());
  app.add_option("--split-duration", split_s, "start a new file after this much log time")
      ->type_name("S")
      ->check(node::positive_seconds());
  app.add_option("--split-size", split_mb, "start a new file past this size")
      ->type_name("MB")
      ->check(CLI::PositiveNumber);
  app.add_option("--rt-priority", common.rt_priority,
                 "SCHED_FIFO priority 1..99 for the recorder's threads (0: off); below the loop's, so that the "
                 "recorder never delays it but is not starved by it")
      ->check(CLI::Range(0, 99));
  app.add_flag("--lossless", lossless,
               "reliable readers on the per-sample streams, for a lockstep vehicle (whose streams are reliable): "
               "nothing is lost on the way to the recorder; a real-time vehicle's best-effort writers do not match "
               "them");
  node::parse_or_exit(app, argc, argv);
  log::init("record", "", *log::parse_level(common.log_level));
  if (common.config.empty() && !common.sets.empty()) {
    std::fprintf(stderr, "suspension-record: --set needs --config (run with --help for the options)\n");
    return node::kExitUsage;
  }
  // The configuration gives the participant (profile, domain) and the
  // topics' timing; without one, the schema's defaults.
  const auto vehicle =
      common.config.empty() ? std::optional<config::VehicleConfig>(config::VehicleConfig{}) : node::load_config(common);
  if (!vehicle) return node::kExitUsage;
  rec.split_ns = static_cast<std::int64_t>(split_s * 1e9);
  rec.split_bytes = static_cast<std::uint64_t>(split_mb * 1e6);
  rec.metadata = {{"recorder", node::version_text("suspension-record")}};
  node::install_stop_handlers();
  // Before the participant: Fast DDS's receive threads inherit it.
  node::enter_realtime(common.rt_priority, "suspension-record");
  try {
    recording::BusRecording recording(rec);
    suspension::dds::Participant participant(
        node::participant_options(common, *vehicle, "suspension-record", "recorder"));
    record::RecorderOptions options;
    options.timing = node::topic_timing(*vehicle, lossless ? node::Clock::kLockstep : node::Clock::kRealtime);
    record::BusRecorder recorder(participant, recording, options);
    spdlog::info("recording to '{}'{}", rec.path,
                 duration_s > 0 ? fmt::format(" for {} s", duration_s) : std::string(" until SIGINT or SIGTERM"));
    std::atomic<bool> stop{false};
    std::thread stopper([&] {
      const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(duration_s);
      while (!node::stop_requested() && (duration_s <= 0 || std::chrono::steady_clock::now() < until)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      stop.store(true);
    });
    recorder.run(stop);
    stopper.join();
    recording.finish();
    std::string counts;
    recording::for_each_topic_type([&]<typename T>(const char*) {
      const char* topic = suspension::dds::Topic<T>::name;
      if (recording.records(topic)) counts += fmt::format(" {}={}", topic, recording.count(topic));
    });
    spdlog::info("recorded {} messages, {:.2f} MB in {} file(s) ({}):{}", recording.messages(),
                 static_cast<double>(recording.bytes()) * 1e-6, recording.files().size(),
                 fmt::join(recording.files(), ", "), counts);
    return node::kExitOk;
  } catch (const std::exception& e) {
    spdlog::error("suspension-record: {}", e.what());
    return node::kExitFailed;
  }
}
