#pragma once
// From a vehicle configuration (protobuf) to the plain parameters of the
// models in common/dynamics, and what follows from them (the static load
// each corner carries). A separate target: the models themselves know
// nothing of the configuration schema.

#include "dynamics/full_car.h"
#include "dynamics/sensor.h"

#include "suspension/vehicle_config.pb.h"

#include <vector>

namespace suspension::dynamics {

FullCarParams full_car_params(const config::VehicleConfig& vehicle);

struct CornerSensorParams {
  SensorParams body_accel, wheel_accel, deflection;
};
CornerSensorParams sensor_params(const config::Corner& corner);

// Sprung mass each corner carries at rest (static tyre load / g minus the
// unsprung mass): the "mB" of the corner's quarter-car view.
std::vector<double> corner_sprung_masses_kg(const config::VehicleConfig& vehicle);

}  // namespace suspension::dynamics
