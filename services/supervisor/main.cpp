// suspension-supervisor: roll/pitch coordination and fault aggregation for
// the whole vehicle, over DDS.
//   suspension-supervisor --config FILE [--dds-profile FILE] [--domain N]
//       [--log-level LEVEL] [--clock realtime|lockstep] [--rt-priority N] [--fault-memory FILE]
//       [--snapshot FILE] [--snapshot-period S] [--set path=value]...
// Exit 0 after SIGINT/SIGTERM, 2 on bad input, 1 when DDS cannot start.

#include "log/logging.h"
#include "node_support/crash_report.h"
#include "node_support/node_options.h"
#include "node_support/realtime.h"
#include "supervisor/node/supervisor_node.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <mutex>

namespace {

constexpr const char* kUsage =
    "usage: suspension-supervisor --config FILE [--dds-profile FILE] [--domain N]\n"
    "         [--log-level trace|debug|info|warn|error|off] [--clock realtime|lockstep] [--rt-priority N]\n"
    "         [--fault-memory FILE] [--snapshot FILE] [--snapshot-period S] [--set path=value]...\n"
    "  --fault-memory FILE    where the supervisor's fault memory persists (default: only while running)\n"
    "  --snapshot FILE        where what its diagnosis learned persists (default: learned at every start)\n"
    "  --snapshot-period S    how often it is saved while running, wall clock (default 10 s; also at the stop)\n";

}  // namespace

int main(int argc, char** argv) {
  using namespace suspension;
  node::install_crash_report("suspension-supervisor");
  std::string fault_memory_path, snapshot_path;
  double snapshot_period_s = 10;
  const auto common = node::parse_common(
      argc, argv, "suspension-supervisor", kUsage, [&](const std::string& flag, const std::string& value) {
        if (flag == "--fault-memory") {
          fault_memory_path = value;
        } else if (flag == "--snapshot") {
          snapshot_path = value;
        } else if (flag == "--snapshot-period") {
          char* end = nullptr;
          snapshot_period_s = std::strtod(value.c_str(), &end);
          if (end == value.c_str() || *end != '\0' || !(snapshot_period_s > 0) || !std::isfinite(snapshot_period_s)) {
            std::fprintf(stderr,
                         "suspension-supervisor: --snapshot-period needs a positive number of seconds, got '%s'\n",
                         value.c_str());
            std::exit(2);
          }
        } else {
          return false;
        }
        return true;
      });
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
    auto po = node::participant_options(common, *vehicle, "suspension-supervisor");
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
