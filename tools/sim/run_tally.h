#pragma once
// What a run adds up for its report while it runs: the ride from truth
// (after the warm-up), the commands as the plant received them, and what
// the diagnosis told the vehicle. The simulation fills it; the report
// builder (run_report.h) reads it.

#include "dynamics/ride_metrics.h"
#include "sim/command_stats.h"
#include "sim/fault_ledger.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace suspension::sim {

struct RunTally {
  explicit RunTally(std::size_t corners) : corner_metrics(corners), faults(corners) {}

  std::vector<dynamics::CornerMetrics> corner_metrics;  // configuration order
  std::vector<CommandStats> command_stats;              // configuration order
  dynamics::VehicleMetrics vehicle_metrics;
  // Samples a corner published that no command answered in time.
  std::uint64_t late_commands = 0;
  FaultLedger faults;
  double wall_time_s = 0;    // of run(); 0 when the simulation was stepped by hand
  bool interrupted = false;  // stopped (SIGINT/SIGTERM) before the scenario's end
};

}  // namespace suspension::sim
