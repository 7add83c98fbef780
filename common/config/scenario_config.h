#pragma once
// Loading and validating a drive scenario (idl/proto/suspension/scenario.proto).

#include "config/config_error.h"

#include "suspension/scenario.pb.h"
#include "suspension/vehicle_config.pb.h"

#include <string>
#include <vector>

namespace suspension::config {

// With `vehicle`, also the rules between the scenario and the vehicle it
// runs on (every injected fault names a corner of that vehicle).
Loaded<Scenario> load_scenario(const std::string& path, const std::vector<std::string>& overrides = {},
                               const VehicleConfig* vehicle = nullptr);
Loaded<Scenario> parse_scenario(const std::string& text, const std::string& name,
                                const std::vector<std::string>& overrides = {}, const VehicleConfig* vehicle = nullptr);

// Whether a fault type can be injected by a scenario (the others are
// conclusions of the diagnosis only).
bool is_injectable(FaultType type);

}  // namespace suspension::config
