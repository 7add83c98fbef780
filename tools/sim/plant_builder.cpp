#include "sim/plant_builder.h"

#include "config/vehicle_config.h"

#include <algorithm>

namespace suspension::sim {

dynamics::DriveProfile drive_profile(const config::Scenario& scenario, const config::VehicleConfig& vehicle) {
  std::vector<dynamics::SpeedPoint> profile;
  for (const auto& p : scenario.speed_profile()) profile.push_back({p.time_s(), p.speed_mps()});
  std::vector<dynamics::ManoeuvreParams> manoeuvres;
  for (const auto& m : scenario.manoeuvre()) {
    dynamics::ManoeuvreParams mp;
    switch (m.kind()) {
      case config::Manoeuvre::LANE_CHANGE:
        mp.kind = dynamics::ManoeuvreParams::Kind::kLaneChange;
        break;
      case config::Manoeuvre::STEADY_CORNERING:
        mp.kind = dynamics::ManoeuvreParams::Kind::kSteadyCornering;
        break;
      case config::Manoeuvre::BRAKING:
        mp.kind = dynamics::ManoeuvreParams::Kind::kBraking;
        break;
      case config::Manoeuvre::ACCELERATION:
        mp.kind = dynamics::ManoeuvreParams::Kind::kAcceleration;
        break;
    }
    mp.start_s = m.start_s();
    mp.duration_s = m.duration_s();
    mp.peak_accel_mps2 = m.peak_accel_mps2();
    mp.ramp_s = m.ramp_s();
    manoeuvres.push_back(mp);
  }
  const auto& handling = vehicle.handling();
  dynamics::DriveResponse response;
  response.lateral_time_constant_s = handling.lateral_response_time_constant_s();
  response.longitudinal_time_constant_s = handling.longitudinal_response_time_constant_s();
  response.deceleration_per_brake_pressure_mps2ppa = config::brake_deceleration_mps2ppa(vehicle);
  return dynamics::DriveProfile(scenario.speed_mps(), std::move(profile), std::move(manoeuvres),
                                config::wheelbase_m(vehicle), response);
}

namespace {

std::vector<dynamics::ObstacleParams> obstacles_of(const config::Scenario& scenario) {
  std::vector<dynamics::ObstacleParams> out;
  for (const auto& o : scenario.road().obstacle()) {
    dynamics::ObstacleParams p;
    switch (o.kind()) {
      case config::Obstacle::BOARD:
        p.kind = dynamics::ObstacleParams::Kind::kBoard;
        break;
      case config::Obstacle::BUMP:
        p.kind = dynamics::ObstacleParams::Kind::kBump;
        break;
      case config::Obstacle::POTHOLE:
        p.kind = dynamics::ObstacleParams::Kind::kPothole;
        break;
      case config::Obstacle::STEP:
        p.kind = dynamics::ObstacleParams::Kind::kStep;
        break;
    }
    switch (o.track()) {
      case config::Obstacle::BOTH:
        p.track = dynamics::ObstacleParams::Where::kBoth;
        break;
      case config::Obstacle::LEFT:
        p.track = dynamics::ObstacleParams::Where::kLeft;
        break;
      case config::Obstacle::RIGHT:
        p.track = dynamics::ObstacleParams::Where::kRight;
        break;
    }
    p.position_m = o.position_m();
    p.height_m = o.height_m();
    p.length_m = o.length_m();
    p.spacing_m = o.spacing_m();
    p.count = static_cast<int>(std::max<std::uint32_t>(1, o.count()));
    out.push_back(p);
  }
  return out;
}

// Distance the scenario drives, for sizing the random road.
double travel_m(const config::Scenario& scenario, const config::VehicleConfig& vehicle) {
  auto drive = drive_profile(scenario, vehicle);
  const double dt = 0.01;
  for (double t = 0; t < scenario.duration_s(); t += dt) drive.step(dt);
  return drive.state().distance_m + 2.0 * config::wheelbase_m(vehicle) + 10.0;
}

}  // namespace

ScenarioRoad::ScenarioRoad(const config::Scenario& scenario, const config::VehicleConfig& vehicle)
    : obstacles_(obstacles_of(scenario)) {
  const auto& road = scenario.road();
  if (road.has_rig()) {
    const auto& r = road.rig();
    dynamics::RigParams p;
    p.kind = r.kind() == config::RigExcitation::PRBS ? dynamics::RigParams::Kind::kPrbs
                                                     : dynamics::RigParams::Kind::kSineSweep;
    p.amplitude_m = r.amplitude_m();
    p.bit_time_s = r.bit_time_s();
    p.register_bits = static_cast<int>(r.prbs_register_bits());
    p.bandwidth_hz = r.rig_bandwidth_hz();
    p.start_hz = r.start_hz();
    p.end_hz = r.end_hz();
    p.sweep_time_s = scenario.duration_s();
    rig_.emplace(p, dynamics::mix_seed(scenario.seed(), 1000));
    return;
  }
  if (road.has_random()) {
    const auto& r = road.random();
    dynamics::Iso8608Params p;
    p.road_class = static_cast<int>(r.road_class());
    p.waviness = r.waviness();
    p.left_right_coherence = r.left_right_coherence();
    p.coherence_cycles_per_m = r.coherence_cycles_per_m();
    p.min_cycles_per_m = r.min_cycles_per_m();
    p.max_cycles_per_m = r.max_cycles_per_m();
    random_ = std::make_unique<dynamics::RandomRoad>(p, travel_m(scenario, vehicle),
                                                     dynamics::mix_seed(scenario.seed(), 2000));
  }
}

dynamics::RoadInput ScenarioRoad::at(dynamics::Track track, double distance_m, double speed_mps, double t_s) {
  if (rig_) return {rig_->height_m(t_s), rig_->rate_mps(t_s)};
  double height = obstacles_.height_m(track, distance_m);
  double slope = obstacles_.slope(track, distance_m);
  if (random_) {
    height += random_->height_m(track, distance_m);
    slope += random_->slope(track, distance_m);
  }
  return {height, slope * speed_mps};
}

}  // namespace suspension::sim
