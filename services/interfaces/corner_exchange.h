#pragma once
// What passes between a corner and the supervisor, in the cores' terms:
// the supervisor's demand as a corner takes it, and a corner's state and
// fault report as the supervisor takes them. The simulator's in-process
// link and the DDS nodes use the same two functions.

#include "diagnosis/fault_report.h"
#include "interfaces/corner_io.h"
#include "interfaces/supervisor_io.h"

namespace suspension::supervisor {

inline corner::SupervisorDemand to_demand(const CornerDemandOut& out) {
  corner::SupervisorDemand d;
  d.valid = true;
  d.force_demand_n = out.force_demand_n;
  d.damping_demand_nspm = out.damping_demand_nspm;
  d.fail_safe = out.fail_safe;
  return d;
}

inline CornerReportIn to_report(const corner::CornerStateOut& state, const diagnosis::CornerFaultReport& faults) {
  CornerReportIn r;
  r.sequence = state.sequence;
  r.t_s = static_cast<double>(state.sample_time_ns) * 1e-9;
  // The corner's own verdict; a fail-safe the supervisor ordered is not one.
  r.fail_safe = faults.health == diagnosis::Health::kFailSafe;
  r.faults = faults;
  return r;
}

}  // namespace suspension::supervisor
