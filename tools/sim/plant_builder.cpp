#include "sim/plant_builder.h"

#include "config/vehicle_config.h"

#include <algorithm>

namespace suspension::sim {

dynamics::FullCarParams full_car_params(const config::VehicleConfig& vehicle) {
  dynamics::FullCarParams p;
  p.body_mass_kg = vehicle.body().mass_kg();
  p.roll_inertia_kgm2 = vehicle.body().roll_inertia_kgm2();
  p.pitch_inertia_kgm2 = vehicle.body().pitch_inertia_kgm2();
  p.cog_height_m = vehicle.body().cog_height_m();
  for (const auto& c : vehicle.corner()) {
    dynamics::FullCarCornerParams cp;
    cp.x_m = c.x_m();
    cp.y_m = c.y_m();
    cp.wheel_mass_kg = c.unsprung_mass_kg();
    cp.spring_stiffness_npm = c.spring_stiffness_npm();
    cp.tyre.stiffness_npm = c.tyre().stiffness_npm();
    cp.tyre.damping_nspm = c.tyre().damping_nspm();
    const auto& d = c.damper();
    const auto& a = c.damper_actuator();
    cp.damper.semi_active = a.kind() == config::DamperActuator::SEMI_ACTIVE;
    cp.damper.passive = dynamics::NonlinearDamper{d.linear_compression_nspm(), d.linear_rebound_nspm(),
                                                  d.sqrt_compression_n_per_sqrt_mps(), d.sqrt_rebound_n_per_sqrt_mps(),
                                                  d.friction_compression_n(), d.friction_rebound_n()};
    cp.damper.damping_min_nspm = a.damping_min_nspm();
    cp.damper.damping_max_nspm = a.damping_max_nspm();
    cp.damper.time_constant_s = a.time_constant_s();
    cp.damper.dead_time_s = a.dead_time_s();
    cp.damper.friction_compression_n = d.friction_compression_n();
    cp.damper.friction_rebound_n = d.friction_rebound_n();
    cp.damper.initial_damping_nspm = std::clamp(vehicle.controller().passive_damping_nspm(), a.damping_min_nspm(),
                                                a.damping_max_nspm());
    for (const auto& point : a.current_map()) cp.damper.current_map.push_back({point.current_a(), point.damping_nspm()});
    cp.active_fitted = c.active_actuator().fitted();
    cp.active_force_limit_n = c.active_actuator().force_limit_n();
    cp.active_bandwidth_hz = c.active_actuator().bandwidth_hz();
    cp.variable_spring_fitted = c.variable_spring().fitted();
    cp.variable_spring_min_npm = c.variable_spring().stiffness_min_npm();
    cp.variable_spring_max_npm = c.variable_spring().stiffness_max_npm();
    cp.variable_spring_time_constant_s = c.variable_spring().time_constant_s();
    p.corners.push_back(cp);
  }
  for (const auto& bar : vehicle.anti_roll_bar()) {
    p.anti_roll_bars.push_back({*config::corner_index(vehicle, bar.left_corner()),
                                *config::corner_index(vehicle, bar.right_corner()), bar.stiffness_npm()});
  }
  return p;
}

CornerSensorParams sensor_params(const config::Corner& corner) {
  const auto& s = corner.sensors();
  CornerSensorParams p;
  p.body_accel = {s.body_accel().fitted(), s.body_accel().full_scale_mps2(), s.body_accel().noise_std_mps2(),
                  s.body_accel().resolution_mps2(), s.body_accel().bandwidth_hz()};
  p.wheel_accel = {s.wheel_accel().fitted(), s.wheel_accel().full_scale_mps2(), s.wheel_accel().noise_std_mps2(),
                   s.wheel_accel().resolution_mps2(), s.wheel_accel().bandwidth_hz()};
  p.deflection = {s.deflection().fitted(), s.deflection().full_scale_m(), s.deflection().noise_std_m(),
                  s.deflection().resolution_m(), s.deflection().bandwidth_hz()};
  return p;
}

double wheelbase_m(const config::VehicleConfig& vehicle) {
  double front = -1e9, rear = 1e9;
  for (const auto& c : vehicle.corner()) {
    front = std::max(front, c.x_m());
    rear = std::min(rear, c.x_m());
  }
  return front - rear;
}

dynamics::DriveProfile drive_profile(const config::Scenario& scenario, const config::VehicleConfig& vehicle) {
  std::vector<dynamics::SpeedPoint> profile;
  for (const auto& p : scenario.speed_profile()) profile.push_back({p.time_s(), p.speed_mps()});
  std::vector<dynamics::ManoeuvreParams> manoeuvres;
  for (const auto& m : scenario.manoeuvre()) {
    dynamics::ManoeuvreParams mp;
    switch (m.kind()) {
      case config::Manoeuvre::LANE_CHANGE: mp.kind = dynamics::ManoeuvreParams::Kind::kLaneChange; break;
      case config::Manoeuvre::STEADY_CORNERING: mp.kind = dynamics::ManoeuvreParams::Kind::kSteadyCornering; break;
      case config::Manoeuvre::BRAKING: mp.kind = dynamics::ManoeuvreParams::Kind::kBraking; break;
      case config::Manoeuvre::ACCELERATION: mp.kind = dynamics::ManoeuvreParams::Kind::kAcceleration; break;
    }
    mp.start_s = m.start_s();
    mp.duration_s = m.duration_s();
    mp.peak_accel_mps2 = m.peak_accel_mps2();
    mp.ramp_s = m.ramp_s();
    manoeuvres.push_back(mp);
  }
  return dynamics::DriveProfile(scenario.speed_mps(), std::move(profile), std::move(manoeuvres), wheelbase_m(vehicle));
}

namespace {

std::vector<dynamics::ObstacleParams> obstacles_of(const config::Scenario& scenario) {
  std::vector<dynamics::ObstacleParams> out;
  for (const auto& o : scenario.road().obstacle()) {
    dynamics::ObstacleParams p;
    switch (o.kind()) {
      case config::Obstacle::BOARD: p.kind = dynamics::ObstacleParams::Kind::kBoard; break;
      case config::Obstacle::BUMP: p.kind = dynamics::ObstacleParams::Kind::kBump; break;
      case config::Obstacle::POTHOLE: p.kind = dynamics::ObstacleParams::Kind::kPothole; break;
      case config::Obstacle::STEP: p.kind = dynamics::ObstacleParams::Kind::kStep; break;
    }
    switch (o.track()) {
      case config::Obstacle::BOTH: p.track = dynamics::ObstacleParams::Where::kBoth; break;
      case config::Obstacle::LEFT: p.track = dynamics::ObstacleParams::Where::kLeft; break;
      case config::Obstacle::RIGHT: p.track = dynamics::ObstacleParams::Where::kRight; break;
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
  return drive.state().distance_m + 2.0 * wheelbase_m(vehicle) + 10.0;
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
