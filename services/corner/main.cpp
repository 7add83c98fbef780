// suspension-corner: the corner service of one corner, over DDS.
//   suspension-corner --corner ID --config FILE [--dds-profile FILE] [--domain N]
//       [--log-level LEVEL] [--clock realtime|lockstep] [--rt-priority N] [--snapshot FILE]
//       [--snapshot-period S] [--fault-memory FILE] [--set path=value]...
// The fault memory's file defaults to the snapshot's path + ".faults".
// Exit 0 after SIGINT/SIGTERM, 2 on bad input, 1 when DDS cannot start.

#include "corner/node/corner_node.h"
#include "log/logging.h"
#include "node_support/crash_report.h"
#include "node_support/node_options.h"
#include "node_support/realtime.h"

#include <spdlog/spdlog.h>

namespace {

constexpr const char* kUsage =
    "usage: suspension-corner --corner ID --config FILE [--dds-profile FILE] [--domain N]\n"
    "         [--log-level trace|debug|info|warn|error|off] [--clock realtime|lockstep] [--rt-priority N]\n"
    "         [--snapshot FILE] [--snapshot-period S] [--fault-memory FILE] [--set path=value]...\n"
    "  --fault-memory FILE  where the fault memory persists (default: the snapshot's path + \".faults\")\n";

}  // namespace

int main(int argc, char** argv) {
  using namespace suspension;
  node::install_crash_report("suspension-corner");
  std::string corner_id;
  corner::CornerNodeOptions options;
  const auto common = node::parse_common(
      argc, argv, "suspension-corner", kUsage, [&](const std::string& flag, const std::string& value) {
        if (flag == "--corner")
          corner_id = value;
        else if (flag == "--snapshot")
          options.snapshot_path = value;
        else if (flag == "--fault-memory")
          options.fault_memory_path = value;
        else if (flag == "--snapshot-period") {
          try {
            options.snapshot_period_s = std::stod(value);
          } catch (const std::exception&) {
            options.snapshot_period_s = -1;
          }
          if (!(options.snapshot_period_s > 0)) {
            std::fprintf(stderr, "suspension-corner: --snapshot-period needs a positive number of seconds, got '%s'\n",
                         value.c_str());
            std::exit(2);
          }
        } else {
          return false;
        }
        return true;
      });
  if (corner_id.empty()) {
    std::fprintf(stderr, "suspension-corner: --corner is required\n%s", kUsage);
    return 2;
  }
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
        node::participant_options(common, *vehicle, "suspension-corner-" + corner_id));
    corner::CornerNode corner_node(*vehicle, index, participant, options);
    corner_node.run(node::stop_flag());
  } catch (const std::exception& error) {
    spdlog::error("corner {}: {}", corner_id, error.what());
    return 1;
  }
  return 0;
}
