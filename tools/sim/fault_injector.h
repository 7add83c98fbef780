#pragma once
// Applies a scenario's injected faults to the plant and its sensors at
// their start times (and removes them at their end times).

#include "dynamics/full_car.h"
#include "dynamics/sensor.h"

#include "suspension/scenario.pb.h"
#include "suspension/vehicle_config.pb.h"

#include <optional>
#include <string>
#include <vector>

namespace suspension::sim {

struct CornerSensors {
  dynamics::Sensor body_accel, wheel_accel, deflection;
  bool drop_samples = false;  // SENSOR_DROPOUT with magnitude 1: nothing published
};

// One fault as it was injected: the truth the diagnosis is scored against.
struct FaultTruth {
  config::FaultType type = config::FAULT_NONE;
  int corner = 0;  // configured corner index
  std::string corner_id;
  double injected_at_s = 0;
  double magnitude = 0;
  std::optional<double> removed_at_s;
};

class FaultInjector {
 public:
  FaultInjector(const config::Scenario& scenario, const config::VehicleConfig& vehicle);

  // Starts and ends faults due by time t.
  void update(double t_s, dynamics::FullCar& car, std::vector<CornerSensors>& sensors);
  // What has been injected so far, in the scenario's order.
  std::vector<FaultTruth> injected() const;

 private:
  struct Injection {
    config::InjectedFault fault;
    int corner = 0;
    bool active = false;
    bool done = false;
    double started_s = -1, ended_s = -1;
    double applied_mass_kg = 0;  // BODY_MASS_CHANGE placed so far
  };
  void apply(Injection& injection, bool on, dynamics::FullCar& car, std::vector<CornerSensors>& sensors);

  std::vector<Injection> injections_;
};

}  // namespace suspension::sim
