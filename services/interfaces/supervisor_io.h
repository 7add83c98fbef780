#pragma once
// Inputs and outputs of the supervisor core: plain values, no DDS types
// (the node converts VehicleMotion, CornerState, CornerFault,
// SupervisorCommand, BodyMotion, VehicleFaultState). SI units.

#include "diagnosis/fault_report.h"
#include "interfaces/vehicle_motion.h"

#include <cstdint>
#include <limits>
#include <vector>

namespace suspension::supervisor {

using diagnosis::Health;

using interfaces::VehicleMotionIn;

// One corner's report (its CornerState, with the CornerFault it refers to).
struct CornerReportIn {
  std::uint64_t sequence = 0;  // SensorSample sequence number it reflects
  double t_s = 0;              // vehicle time of that sample
  bool fail_safe = false;      // the corner commands fail-safe damping
  diagnosis::CornerFaultReport faults;
};

// The demand for one corner (SupervisorCommand).
struct CornerDemandOut {
  double force_demand_n = 0;  // extra force on the body at the corner, up positive
  double damping_demand_nspm = std::numeric_limits<double>::quiet_NaN();  // a floor, NaN: none
  bool fail_safe = false;
};

// The modal body estimate (BodyMotion). Angles relative to the wheels'
// plane (from the deflections), rates and heave velocity absolute.
struct BodyMotionOut {
  double heave_m = 0;
  double heave_velocity_mps = 0;
  double heave_accel_mps2 = 0;
  double pitch_rad = 0;  // nose down positive
  double pitch_rate_radps = 0;
  double roll_rad = 0;  // left side up positive
  double roll_rate_radps = 0;
  double accel_consistency_residual_mps2 = 0;  // filtered redundant combination of the body accelerometers
};

struct CornerStatusOut {
  Health health = Health::kOk;
  bool alive = false;
  std::uint32_t active_faults = 0;  // confirmed or latched
};

struct VehicleFault {
  int corner = -1;  // configured corner index, -1: vehicle level
  diagnosis::FaultEntry fault;
};

// Aggregated health (VehicleFaultState).
struct VehicleHealthOut {
  Health health = Health::kOk;
  std::vector<CornerStatusOut> corners;  // configuration order
  std::vector<VehicleFault> faults;      // every fault not at rest, of every corner and the vehicle
  // The supervisor's fault memory: its operation cycle, every stored record.
  std::uint32_t operation_cycle = 0;
  std::vector<diagnosis::DtcRecord> memory;
};

}  // namespace suspension::supervisor
