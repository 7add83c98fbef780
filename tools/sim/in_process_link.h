#pragma once
// The services in-process: one corner core per corner and the supervisor
// core, called in the order the DDS nodes run them (supervisor_core.h,
// "Timing"), so that a lockstep DDS run gives the same numbers.

#include "corner/core/corner_core.h"
#include "interfaces/corner_exchange.h"
#include "sim/bus_tap.h"
#include "sim/service_link.h"
#include "supervisor/core/supervisor_core.h"

#include "suspension/vehicle_config.pb.h"

#include <memory>
#include <string>
#include <vector>

namespace suspension::sim {

class InProcessLink final : public ServiceLink {
 public:
  explicit InProcessLink(const config::VehicleConfig& vehicle);

  void exchange(const SampleExchange& sample, std::vector<CommandSlot>& commands) override;
  const std::optional<corner::CornerStateOut>& state(int corner) const override {
    return states_[static_cast<std::size_t>(corner)];
  }
  void take_fault_reports(std::vector<std::pair<int, diagnosis::CornerFaultReport>>& out) override;
  void take_vehicle_faults(std::vector<supervisor::VehicleFault>& out) override;
  const std::vector<supervisor::VehicleFault>& vehicle_faults() const override { return latest_vehicle_faults_; }

  // What the services would have put on the bus goes to `tap` too (none:
  // nullptr); it must outlive the link.
  void set_tap(BusTap* tap) { tap_ = tap; }

  const corner::CornerCore& corner_core(int corner) const { return corners_[static_cast<std::size_t>(corner)]; }
  const supervisor::SupervisorCore& supervisor() const { return supervisor_; }

  // What the services learned, in the files the services themselves keep
  // (`dir`/<corner id>.snapshot as suspension-corner --snapshot,
  // `dir`/supervisor.snapshot as suspension-supervisor --snapshot), so that
  // a run can start where an earlier one, in-process or over DDS, stopped.
  // restore(): before the first sample; one line per part, saying what was
  // restored or why not (a missing or mismatched file is not an error: that
  // part learns as at a first start). save(): throws std::runtime_error
  // naming the file that could not be written.
  std::vector<std::string> restore(const std::string& dir);
  void save(const std::string& dir, double t_s) const;

 private:
  std::vector<std::string> corner_ids_;
  std::vector<corner::CornerCore> corners_;
  supervisor::SupervisorCore supervisor_;
  std::vector<supervisor::VehicleFault> vehicle_faults_, latest_vehicle_faults_;
  std::uint64_t supervisor_every_;
  corner::VehicleContext context_;
  std::vector<corner::SupervisorDemand> demands_;
  std::vector<std::optional<corner::CornerStateOut>> states_;
  std::vector<std::pair<int, diagnosis::CornerFaultReport>> fault_reports_;
  std::vector<double> accel_, deflection_, damping_demand_;
  std::unique_ptr<bool[]> lost_;  // per corner: its sample was not sent
  BusTap* tap_ = nullptr;
};

}  // namespace suspension::sim
