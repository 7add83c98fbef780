#pragma once
// Inputs and outputs of the corner core: plain values, no DDS types (the
// node converts SensorSample / SupervisorCommand / DamperCommand). SI units.

#include <cstdint>
#include <limits>
#include <string>

namespace suspension::corner {

// The same bits as SensorSample.validity (idl/dds/SensorSample.idl).
enum SensorValidity : std::uint16_t {
  kBodyAccelValid = 1,
  kWheelAccelValid = 2,
  kDeflectionValid = 4,
  kWheelAccelFitted = 8,
};

struct SensorReading {
  std::uint64_t sequence_number = 0;
  std::int64_t sample_time_ns = 0;
  double body_accel_mps2 = 0;                                          // zB''
  double wheel_accel_mps2 = std::numeric_limits<double>::quiet_NaN();  // zW'' if fitted
  double deflection_m = 0;                                             // D = zW - zB
  std::uint16_t validity = 0;                                          // SensorValidity bits
};

// The supervisor's latest demand for this corner (roll/pitch coordination).
struct SupervisorDemand {
  bool valid = false;         // false: none received, or too old
  double force_demand_n = 0;  // extra body force at this corner, up positive
  double damping_demand_nspm = std::numeric_limits<double>::quiet_NaN();
  bool fail_safe = false;
};

// Whether a supervisor demand computed at `demand_time_ns` acts on the
// sample taken at `sample_time_ns`: computed before it, and at most five
// supervisor periods older (a live supervisor on a loaded machine missed
// three now and then); older, the supervisor is gone and the corner runs on
// its local control. The corner node and the offline re-run of a recording
// (tools/replay) hold inputs to samples by this one rule.
inline constexpr std::int64_t kDemandLifetimeSupervisorPeriods = 5;
inline bool demand_acts_on(std::int64_t demand_time_ns, std::int64_t sample_time_ns,
                           std::int64_t supervisor_period_ns) {
  return demand_time_ns < sample_time_ns &&
         sample_time_ns - demand_time_ns <= kDemandLifetimeSupervisorPeriods * supervisor_period_ns;
}

// What the rest of the vehicle says about its motion (VehicleMotion):
// speed gates the estimator, accelerations mark manoeuvres, whose load
// transfer (FB in (3.1)) the corner's equations do not contain. NaN:
// unknown.
struct VehicleContext {
  double speed_mps = std::numeric_limits<double>::quiet_NaN();
  double longitudinal_accel_mps2 = 0;
  double lateral_accel_mps2 = 0;
};

enum class ActuatorMode { kNormal, kFailSafe, kPassive };

struct ActuatorCommand {
  std::uint64_t answers_sequence = 0;
  std::int64_t answers_sample_time_ns = 0;
  ActuatorMode mode = ActuatorMode::kPassive;
  double damping_demand_nspm = 0;
  double valve_current_a = 0;
  double active_force_n = 0;  // NaN when no active actuator is fitted
  double spring_stiffness_demand_npm = std::numeric_limits<double>::quiet_NaN();
};

// The corner's state at its lower rate (the CornerState topic). NaN where
// an estimate does not exist yet.
struct CornerStateOut {
  std::uint64_t sequence = 0;  // sample it reflects
  std::int64_t sample_time_ns = 0;
  double deflection_m = 0, deflection_velocity_mps = 0, body_velocity_mps = 0, body_accel_mps2 = 0;
  double body_mass_kg = 0, body_mass_std_kg = 0;
  bool body_mass_settled = false;
  double spring_stiffness_npm = 0;
  double damping_compression_nspm = 0, damping_rebound_nspm = 0;
  bool damping_settled = false;
  double friction_compression_n = 0, friction_rebound_n = 0;
  double information_condition = 0;
  int excitation = 0;                          // estimation::Excitation
  double parity_residual_mps2 = 0;             // (6.3) divided by b1
  double parity_residual_normalised = 0;       // largest of the mean and variance scores / threshold
  ActuatorMode mode = ActuatorMode::kPassive;  // as commanded (fail-safe also when ordered)
  bool supervisor_lost = false;                // running on local feedback alone
  double damping_command_nspm = 0;
  std::uint64_t rejected_samples = 0, invalid_samples = 0;
  std::uint64_t rejected_commands = 0;  // counted by the node (supervisor commands refused)
  std::uint64_t fault_counter = 0;      // the CornerFault report this state refers to
};

}  // namespace suspension::corner
