// suspension-corner: the corner service of one corner, over DDS
// (`suspension-corner --help` lists the options and exit codes). The fault
// memory's file defaults to the snapshot's path + ".faults".

#include "corner/node/corner_node.h"
#include "log/logging.h"
#include "node_support/command_line.h"
#include "node_support/crash_report.h"
#include "node_support/node_options.h"
#include "node_support/realtime.h"

#include <spdlog/spdlog.h>

int main(int argc, char** argv) {
  using namespace suspension;
  node::install_crash_report("suspension-corner");
  std::string corner_id;
  corner::CornerNodeOptions options;
  node::CommonOptions common;
  CLI::App app;
  node::describe(app, "suspension-corner",
                 "The corner service of one corner: signal filtering, parameter estimation, control and fault "
                 "diagnosis, over DDS. Runs until SIGINT or SIGTERM.",
                 {node::kExitOk, node::kExitFailed, node::kExitUsage});
  app.add_option("--corner", corner_id, "the corner's id in the configuration (FL, FR, ...)")
      ->type_name("ID")
      ->required();
  node::add_common_options(app, common, /*config_required=*/true, /*service=*/true);
  app.add_option("--snapshot", options.snapshot_path,
                 "where what the estimator and the diagnosis learned persists (default: not persisted)")
      ->type_name("FILE");
  app.add_option("--snapshot-period", options.snapshot_period_s,
                 "how often the snapshot is saved while running, wall clock, s (also at the stop)")
      ->type_name("S")
      ->check(node::positive_seconds());
  app.add_option("--fault-memory", options.fault_memory_path,
                 "where the fault memory persists (default: the snapshot's path + \".faults\")")
      ->type_name("FILE");
  node::parse_or_exit(app, argc, argv);
  log::init("corner", corner_id, *log::parse_level(common.log_level));
  const auto vehicle = node::load_config(common);
  if (!vehicle) return 2;
  int index = -1;
  for (int i = 0; i < vehicle->corner_size(); ++i) {
    if (vehicle->corner(i).id() == corner_id) index = i;
  }
  if (index < 0) {
    std::string known;
    for (const auto& c : vehicle->corner()) known += (known.empty() ? "" : ", ") + c.id();
    spdlog::error("{}: no corner '{}' (it has {})", common.config, corner_id, known);
    return 2;
  }
  options.clock = common.clock;
  if (options.fault_memory_path.empty() && !options.snapshot_path.empty()) {
    options.fault_memory_path = options.snapshot_path + ".faults";
  }
  node::install_stop_handlers();
  node::enter_realtime(common.rt_priority, "suspension-corner");
  try {
    suspension::dds::Participant participant(
        node::participant_options(common, *vehicle, "suspension-corner-" + corner_id, "corner-" + corner_id));
    corner::CornerNode corner_node(*vehicle, index, participant, options);
    corner_node.run(node::stop_flag());
  } catch (const std::exception& error) {
    spdlog::error("corner {}: {}", corner_id, error.what());
    return 1;
  }
  return 0;
}
