#pragma once
// What the diagnosis told the vehicle during a run: every confirmation of a
// fault once, by the corners' diagnosis or by the supervisor's
// vehicle-level checks, and the newest phase of each. Read from the link
// (in-process or DDS alike); scored against the injected faults elsewhere
// (diagnosis_score.h).

#include "diagnosis/fault_report.h"
#include "sim/service_link.h"

#include "suspension/vehicle_config.pb.h"

#include <cstddef>
#include <map>
#include <utility>
#include <vector>

namespace suspension::sim {

class FaultLedger {
 public:
  // One confirmation: the corner (-1 while the vehicle-level check cannot
  // say which), the type, when (vehicle time, s).
  struct Confirmation {
    int corner;
    config::FaultType type;
    double at_s;
  };

  explicit FaultLedger(std::size_t corners);

  // Takes what arrived since the last call: the corners' reports and the
  // supervisor's list.
  void take(ServiceLink& link);
  // One confirmation heard (take() calls it for each); the same fault at
  // the same time counts once, a vehicle-level one given its corner when a
  // later copy names it.
  void record(int corner, config::FaultType type, double at_s);

  // Every confirmation in time order (then corner, then type): over DDS the
  // two sources interleave as they arrive.
  std::vector<Confirmation> in_time_order() const;

  // The strongest phase of a fault at a corner in the corner's newest
  // report and the supervisor's list (`vehicle_faults`, its newest: its own
  // verdicts and the corners' again); kHealed when neither lists it.
  diagnosis::FaultPhase final_phase(const std::vector<supervisor::VehicleFault>& vehicle_faults, int corner,
                                    config::FaultType type) const;

 private:
  std::vector<Confirmation> confirmations_;
  // Per corner: the confirmation time already counted, by fault type.
  std::vector<std::map<int, double>> seen_;
  std::vector<diagnosis::CornerFaultReport> last_reports_;
  std::vector<std::pair<int, diagnosis::CornerFaultReport>> report_scratch_;
  std::vector<supervisor::VehicleFault> vehicle_fault_scratch_;
};

}  // namespace suspension::sim
