#include "dynamics/vehicle_params.h"

#include "config/vehicle_config.h"

#include <algorithm>

namespace suspension::dynamics {

FullCarParams full_car_params(const config::VehicleConfig& vehicle) {
  FullCarParams p;
  p.body_mass_kg = vehicle.body().mass_kg();
  p.roll_inertia_kgm2 = vehicle.body().roll_inertia_kgm2();
  p.pitch_inertia_kgm2 = vehicle.body().pitch_inertia_kgm2();
  p.cog_height_m = vehicle.body().cog_height_m();
  for (const auto& c : vehicle.corner()) {
    FullCarCornerParams cp;
    cp.x_m = c.x_m();
    cp.y_m = c.y_m();
    cp.wheel_mass_kg = c.unsprung_mass_kg();
    cp.spring_stiffness_npm = c.spring_stiffness_npm();
    cp.tyre.stiffness_npm = c.tyre().stiffness_npm();
    cp.tyre.damping_nspm = c.tyre().damping_nspm();
    const auto& d = c.damper();
    const auto& a = c.damper_actuator();
    cp.damper.semi_active = a.kind() == config::DamperActuator::SEMI_ACTIVE;
    cp.damper.passive = NonlinearDamper{d.linear_compression_nspm(),         d.linear_rebound_nspm(),
                                        d.sqrt_compression_n_per_sqrt_mps(), d.sqrt_rebound_n_per_sqrt_mps(),
                                        d.friction_compression_n(),          d.friction_rebound_n()};
    cp.damper.damping_min_nspm = a.damping_min_nspm();
    cp.damper.damping_max_nspm = a.damping_max_nspm();
    cp.damper.time_constant_s = a.time_constant_s();
    cp.damper.dead_time_s = a.dead_time_s();
    cp.damper.friction_compression_n = d.friction_compression_n();
    cp.damper.friction_rebound_n = d.friction_rebound_n();
    cp.damper.initial_damping_nspm =
        std::clamp(vehicle.controller().passive_damping_nspm(), a.damping_min_nspm(), a.damping_max_nspm());
    for (const auto& point : a.current_map())
      cp.damper.current_map.push_back({point.current_a(), point.damping_nspm()});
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

std::vector<double> corner_sprung_masses_kg(const config::VehicleConfig& vehicle) {
  const FullCar car(full_car_params(vehicle), 1.0 / vehicle.sample_rate_hz());
  std::vector<double> masses;
  masses.reserve(static_cast<std::size_t>(vehicle.corner_size()));
  for (int i = 0; i < vehicle.corner_size(); ++i) {
    masses.push_back(car.static_load_n(i) / car.params().gravity_mps2 - vehicle.corner(i).unsprung_mass_kg());
  }
  return masses;
}

}  // namespace suspension::dynamics
