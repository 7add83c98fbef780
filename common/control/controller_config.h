#pragma once
// The controller's parameters from the configuration schema: the one place
// where `ControllerConfig` and a corner of `VehicleConfig` become the plain
// structs the control library takes (controller_settings.h,
// corner_controller.h).

#include "control/controller_settings.h"
#include "control/corner_controller.h"

#include "suspension/vehicle_config.pb.h"

namespace suspension::control {

ControllerSettings controller_settings(const config::ControllerConfig& config);

// The parameters of corner `corner_index` of a validated vehicle;
// `body_mass_kg` is its static share of the sprung mass.
CornerControllerParams corner_controller_params(const config::VehicleConfig& vehicle, int corner_index,
                                                double body_mass_kg);

}  // namespace suspension::control
