#pragma once
// Inputs and outputs of the corner core: plain values, no DDS types (the
// node converts SensorSample / SupervisorCommand / DamperCommand). SI units.

#include <cstdint>
#include <limits>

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
  double body_accel_mps2 = 0;   // zB''
  double wheel_accel_mps2 = std::numeric_limits<double>::quiet_NaN();  // zW'' if fitted
  double deflection_m = 0;      // D = zW - zB
  std::uint16_t validity = 0;   // SensorValidity bits
};

// The supervisor's latest demand for this corner (roll/pitch coordination).
struct SupervisorDemand {
  bool valid = false;            // false: none received, or too old
  double force_demand_n = 0;     // extra body force at this corner, up positive
  double damping_demand_nspm = std::numeric_limits<double>::quiet_NaN();
  bool fail_safe = false;
};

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

}  // namespace suspension::corner
