// suspension-supervisor: roll/pitch coordination and fault aggregation for
// the whole vehicle, over DDS (`suspension-supervisor --help` lists the
// options and exit codes).

#include "log/logging.h"
#include "node_support/command_line.h"
#include "node_support/crash_report.h"
#include "node_support/node_options.h"
#include "node_support/realtime.h"
#include "supervisor/node/supervisor_node.h"

#include <spdlog/spdlog.h>

#include <memory>
#include <mutex>

int main(int argc, char** argv) {
  using namespace suspension;
  node::install_crash_report("suspension-supervisor");
  std::string fault_memory_path, snapshot_path;
  double snapshot_period_s = 10;
  node::CommonOptions common;
  CLI::App app;
  node::describe(app, "suspension-supervisor",
                 "The vehicle's suspension supervisor: roll and pitch coordination over every corner, fault "
                 "aggregation, degraded operation and the vehicle-level diagnosis, over DDS. Runs until SIGINT or "
                 "SIGTERM.",
                 {node::kExitOk, node::kExitFailed, node::kExitUsage});
  node::add_common_options(app, common, /*config_required=*/true, /*service=*/true);
  app.add_option("--fault-memory", fault_memory_path,
                 "where the supervisor's fault memory persists (default: only while running)")
      ->type_name("FILE");
  app.add_option("--snapshot", snapshot_path,
                 "where what its diagnosis learned persists (default: learned again at every start)")
      ->type_name("FILE");
  app.add_option("--snapshot-period", snapshot_period_s,
                 "how often the snapshot is saved while running, wall clock, s (also at the stop)")
      ->type_name("S")
      ->check(node::positive_seconds());
  node::parse_or_exit(app, argc, argv);
  log::init("supervisor", "", *log::parse_level(common.log_level));
  const auto vehicle = node::load_config(common);
  if (!vehicle) return 2;
  node::install_stop_handlers();
  node::enter_realtime(common.rt_priority, "suspension-supervisor");
  try {
    supervisor::SupervisorNodeOptions options;
    options.clock = common.clock;
    options.fault_memory_path = fault_memory_path;
    options.snapshot_path = snapshot_path;
    options.snapshot_period_s = snapshot_period_s;
    // The node exists after the participant; discovery events before it
    // are of no interest (nothing was known to be alive yet).
    // The participant outlives the node: the lock keeps a discovery event
    // from reaching the node while, or after, it is destroyed.
    std::mutex node_mutex;
    supervisor::SupervisorNode* node_ptr = nullptr;
    auto po = node::participant_options(common, *vehicle, "suspension-supervisor", "supervisor");
    po.on_participant = [&node_mutex, &node_ptr](const std::string& name, bool alive) {
      std::lock_guard lock(node_mutex);
      if (node_ptr != nullptr) node_ptr->on_participant(name, alive);
    };
    suspension::dds::Participant participant(po);
    supervisor::SupervisorNode supervisor_node(*vehicle, participant, options);
    {
      std::lock_guard lock(node_mutex);
      node_ptr = &supervisor_node;
    }
    supervisor_node.run(node::stop_flag());
    std::lock_guard lock(node_mutex);
    node_ptr = nullptr;
  } catch (const std::exception& error) {
    spdlog::error("supervisor: {}", error.what());
    return 1;
  }
  return 0;
}
