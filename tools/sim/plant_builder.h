#pragma once
// From configuration (protobuf) to the plain parameter structs of
// common/dynamics: the vehicle, its sensors, the road and the drive.

#include "dynamics/drive_profile.h"
#include "dynamics/full_car.h"
#include "dynamics/road.h"
#include "dynamics/sensor.h"
#include "dynamics/vehicle_params.h"

#include "suspension/scenario.pb.h"
#include "suspension/vehicle_config.pb.h"

#include <memory>
#include <optional>

namespace suspension::sim {

using dynamics::full_car_params;
using dynamics::sensor_params;

dynamics::DriveProfile drive_profile(const config::Scenario& scenario, const config::VehicleConfig& vehicle);

// The road of a scenario: random part, obstacles, or a test rig.
class ScenarioRoad {
 public:
  ScenarioRoad(const config::Scenario& scenario, const config::VehicleConfig& vehicle);

  // Height and rate under a corner at (distance along the road, time).
  dynamics::RoadInput at(dynamics::Track track, double distance_m, double speed_mps, double t_s);
  bool is_rig() const { return rig_.has_value(); }

 private:
  std::unique_ptr<dynamics::RandomRoad> random_;
  dynamics::Obstacles obstacles_;
  std::optional<dynamics::RigExcitation> rig_;
};

}  // namespace suspension::sim
