#pragma once
// What a corner tells the rest of the vehicle about its faults: the plain
// form of the CornerFault topic (idl/dds/CornerFault.idl), filled from the
// corner's fault states, read by the supervisor's aggregation and by the
// simulator's report. No DDS here; the nodes convert.

#include "diagnosis/fault_memory.h"
#include "diagnosis/fault_state.h"

#include "suspension/faults.pb.h"

#include <cstdint>
#include <string>
#include <vector>

namespace suspension::diagnosis {

// Health of a corner or the vehicle (the Health enum of Common.idl, same order).
enum class Health : std::uint8_t { kOk, kDegraded, kFailSafe, kLost };
const char* health_name(Health health);

struct FaultEntry {
  config::FaultType type = config::FAULT_NONE;
  std::uint32_t code = 0;  // fault_code(code position, type)
  FaultPhase phase = FaultPhase::kNone;
  double severity = 0;      // 0..1: info 0.3, warning 0.6, critical 1
  double first_seen_s = 0;  // suspected
  double confirmed_s = 0;   // 0 if not (yet) confirmed
  double last_change_s = 0;
};

struct CornerFaultReport {
  Health health = Health::kOk;
  std::vector<FaultEntry> faults;  // every fault suspected, confirmed or latched
  // The fault memory: its operation cycle and every stored record.
  std::uint32_t operation_cycle = 0;
  std::vector<DtcRecord> memory;
};

// The stored records of a memory, for the fault topics.
inline std::vector<DtcRecord> stored_records(const FaultMemory& memory) {
  std::vector<DtcRecord> out;
  for (const auto& r : memory.records()) {
    if (r.stored()) out.push_back(r);
  }
  return out;
}

double severity_value(Severity severity);

// The entry of one fault state (not at rest) at a corner (-1: the
// vehicle), for the fault topics.
inline FaultEntry fault_entry(const FaultState& f, int position, double severity) {
  FaultEntry e;
  e.type = f.type();
  e.code = fault_code(position, f.type());
  e.phase = f.phase();
  e.severity = severity;
  e.first_seen_s = f.suspected_at_s();
  e.confirmed_s = f.active() ? f.confirmed_at_s() : 0.0;
  e.last_change_s = f.active() ? f.confirmed_at_s() : f.suspected_at_s();
  return e;
}

// The report of a set of fault states at one corner: every fault not at
// rest (none or healed), the corner's own health verdict (fail-safe if a
// fault asks for it or the corner commands fail-safe, degraded with any
// confirmed fault).
template <typename States>
CornerFaultReport fault_report(const States& states, int position, bool commanding_fail_safe) {
  CornerFaultReport report;
  bool fail_safe = commanding_fail_safe, degraded = false;
  for (const FaultState& f : states) {
    if (f.phase() == FaultPhase::kNone || f.phase() == FaultPhase::kHealed) continue;
    report.faults.push_back(fault_entry(f, position, severity_value(severity_of(f.type()))));
    if (f.active()) {
      degraded = true;
      if (reaction_of(f.type()) == Reaction::kFailSafe) fail_safe = true;
    }
  }
  report.health = fail_safe ? Health::kFailSafe : degraded ? Health::kDegraded : Health::kOk;
  return report;
}

}  // namespace suspension::diagnosis
