// suspension-supervisor: roll/pitch coordination and fault aggregation for
// the whole vehicle, over DDS.
//   suspension-supervisor --config FILE [--dds-profile FILE] [--domain N]
//       [--log-level LEVEL] [--clock realtime|lockstep] [--rt-priority N] [--fault-memory FILE]
//       [--set path=value]...
// Exit 0 after SIGINT/SIGTERM, 2 on bad input, 1 when DDS cannot start.

#include "log/logging.h"
#include "node_support/crash_report.h"
#include "node_support/node_options.h"
#include "node_support/realtime.h"
#include "supervisor/node/supervisor_node.h"

#include <spdlog/spdlog.h>

#include <memory>
#include <mutex>

namespace {

constexpr const char* kUsage =
    "usage: suspension-supervisor --config FILE [--dds-profile FILE] [--domain N]\n"
    "         [--log-level trace|debug|info|warn|error|off] [--clock realtime|lockstep] [--rt-priority N]\n"
    "         [--fault-memory FILE] [--set path=value]...\n"
    "  --fault-memory FILE  where the supervisor's fault memory persists (default: only while running)\n";

}  // namespace

int main(int argc, char** argv) {
  using namespace suspension;
  node::install_crash_report("suspension-supervisor");
  std::string fault_memory_path;
  const auto common = node::parse_common(argc, argv, "suspension-supervisor", kUsage,
                                         [&](const std::string& flag, const std::string& value) {
                                           if (flag != "--fault-memory") return false;
                                           fault_memory_path = value;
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
