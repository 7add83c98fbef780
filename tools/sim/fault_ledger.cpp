#include "sim/fault_ledger.h"

#include <algorithm>
#include <cmath>

namespace suspension::sim {

FaultLedger::FaultLedger(std::size_t corners) : seen_(corners), last_reports_(corners) {}

void FaultLedger::take(ServiceLink& link) {
  link.take_fault_reports(report_scratch_);
  for (auto& [corner, report] : report_scratch_) {
    const auto c = static_cast<std::size_t>(corner);
    for (const auto& f : report.faults) {
      if (f.confirmed_s <= 0) continue;
      auto& seen = seen_[c];
      const auto it = seen.find(static_cast<int>(f.type));
      if (it != seen.end() && it->second == f.confirmed_s) continue;
      seen[static_cast<int>(f.type)] = f.confirmed_s;
      record(corner, f.type, f.confirmed_s);
    }
    last_reports_[c] = std::move(report);
  }
  // The supervisor's list: the corners' faults again (the same
  // confirmations, already counted) and its own vehicle-level verdicts,
  // listed again in every state while they hold, at the vehicle until it
  // can say which corner. Each (corner, type, time) counts once.
  link.take_vehicle_faults(vehicle_fault_scratch_);
  for (const auto& f : vehicle_fault_scratch_) {
    if (f.fault.confirmed_s > 0) record(f.corner, f.fault.type, f.fault.confirmed_s);
  }
}

void FaultLedger::record(int corner, config::FaultType type, double at_s) {
  // Over DDS the supervisor's copy of a corner's fault may come before the
  // corner's own report: whichever comes first counts (times to the ns).
  // A vehicle-level confirmation listed again once the supervisor knows the
  // corner is the same one, now with its corner.
  for (auto& c : confirmations_) {
    if (c.type != type || std::abs(c.at_s - at_s) >= 1e-6) continue;
    if (c.corner == corner) return;
    if (c.corner < 0 && corner >= 0) {
      c.corner = corner;
      return;
    }
  }
  confirmations_.push_back({corner, type, at_s});
}

std::vector<FaultLedger::Confirmation> FaultLedger::in_time_order() const {
  auto out = confirmations_;
  std::stable_sort(out.begin(), out.end(), [](const Confirmation& a, const Confirmation& b) {
    return a.at_s != b.at_s ? a.at_s < b.at_s : a.corner != b.corner ? a.corner < b.corner : a.type < b.type;
  });
  return out;
}

diagnosis::FaultPhase FaultLedger::final_phase(const std::vector<supervisor::VehicleFault>& vehicle_faults, int corner,
                                               config::FaultType type) const {
  auto rank = [](diagnosis::FaultPhase p) {
    switch (p) {
      case diagnosis::FaultPhase::kConfirmed:
        return 3;
      case diagnosis::FaultPhase::kLatched:
        return 2;
      case diagnosis::FaultPhase::kSuspected:
        return 1;
      default:
        return 0;
    }
  };
  auto phase = diagnosis::FaultPhase::kHealed;
  for (const auto& f : vehicle_faults) {
    if (f.corner == corner && f.fault.type == type && rank(f.fault.phase) > rank(phase)) phase = f.fault.phase;
  }
  for (const auto& f : last_reports_[static_cast<std::size_t>(corner)].faults) {
    if (f.type == type && rank(f.phase) > rank(phase)) phase = f.phase;
  }
  return phase;
}

}  // namespace suspension::sim
