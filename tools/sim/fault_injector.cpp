#include "sim/fault_injector.h"

#include "config/vehicle_config.h"

#include <algorithm>

namespace suspension::sim {
namespace {

dynamics::Sensor& channel_sensor(CornerSensors& s, config::SensorChannel channel) {
  switch (channel) {
    case config::CHANNEL_WHEEL_ACCEL:
      return s.wheel_accel;
    case config::CHANNEL_DEFLECTION:
      return s.deflection;
    default:
      return s.body_accel;
  }
}

}  // namespace

FaultInjector::FaultInjector(const config::Scenario& scenario, const config::VehicleConfig& vehicle) {
  for (const auto& fault : scenario.fault()) {
    Injection injection;
    injection.fault = fault;
    injection.corner = config::corner_index(vehicle, fault.corner()).value_or(0);
    injections_.push_back(injection);
  }
}

void FaultInjector::update(double t_s, dynamics::FullCar& car, std::vector<CornerSensors>& sensors) {
  for (auto& injection : injections_) {
    if (injection.done) continue;
    if (!injection.active && t_s >= injection.fault.start_s()) {
      injection.active = true;
      injection.started_s = t_s;
      apply(injection, true, car, sensors);
    }
    if (injection.active && injection.fault.type() == config::BODY_MASS_CHANGE && injection.fault.ramp_s() > 0) {
      const double share = std::min(1.0, (t_s - injection.started_s) / injection.fault.ramp_s());
      const double target = share * injection.fault.magnitude();
      if (target != injection.applied_mass_kg) {
        car.add_mass(injection.corner, target - injection.applied_mass_kg);
        injection.applied_mass_kg = target;
      }
    }
    if (injection.active && injection.fault.has_end_s() && t_s >= injection.fault.end_s()) {
      injection.active = false;
      injection.done = true;
      injection.ended_s = t_s;
      apply(injection, false, car, sensors);
    }
  }
}

void FaultInjector::apply(Injection& injection, bool on, dynamics::FullCar& car, std::vector<CornerSensors>& sensors) {
  const auto& f = injection.fault;
  const int i = injection.corner;
  CornerSensors& s = sensors[static_cast<std::size_t>(i)];
  const double m = f.magnitude();
  switch (f.type()) {
    case config::BODY_ACCEL_OFFSET:
      s.body_accel.set_offset(on ? m : 0.0);
      break;
    case config::BODY_ACCEL_GAIN:
      s.body_accel.set_gain(on ? m : 1.0);
      break;
    case config::DEFLECTION_OFFSET:
      s.deflection.set_offset(on ? m : 0.0);
      break;
    case config::DEFLECTION_GAIN:
      s.deflection.set_gain(on ? m : 1.0);
      break;
    case config::WHEEL_ACCEL_OFFSET:
      s.wheel_accel.set_offset(on ? m : 0.0);
      break;
    case config::WHEEL_ACCEL_GAIN:
      s.wheel_accel.set_gain(on ? m : 1.0);
      break;
    case config::SENSOR_STUCK:
      channel_sensor(s, f.channel()).set_stuck(on);
      break;
    case config::SENSOR_NOISE:
      channel_sensor(s, f.channel()).set_noise_factor(on ? m : 1.0);
      break;
    case config::SENSOR_DROPOUT:
      if (m == 1.0) {
        s.drop_samples = on;
      } else {
        channel_sensor(s, f.channel()).set_dropout(on);
      }
      break;
    case config::DAMPING_CHANGE:
      car.damper(i).scale_damping(on ? m : 1.0);
      break;
    case config::FRICTION_INCREASE:
      car.damper(i).add_friction(on ? m : 0.0);
      break;
    case config::SPRING_STIFFNESS_CHANGE:
      car.scale_spring(i, on ? m : 1.0);
      break;
    case config::BODY_MASS_CHANGE:
      if (on && f.ramp_s() > 0) break;  // placed gradually by update()
      car.add_mass(i, on ? m - injection.applied_mass_kg : -injection.applied_mass_kg);
      injection.applied_mass_kg = on ? m : 0.0;
      break;
    case config::ACTUATOR_STUCK:
      car.damper(i).set_stuck(on);
      break;
    case config::ACTUATOR_SLOW:
      car.damper(i).scale_time_constant(on ? m : 1.0);
      break;
    default:
      break;  // not injectable; rejected by config validation
  }
}

std::vector<FaultTruth> FaultInjector::injected() const {
  std::vector<FaultTruth> out;
  for (const auto& injection : injections_) {
    if (injection.started_s < 0) continue;
    FaultTruth f;
    f.type = injection.fault.type();
    f.corner = injection.corner;
    f.corner_id = injection.fault.corner();
    f.injected_at_s = injection.started_s;
    f.magnitude = injection.fault.magnitude();
    if (injection.ended_s >= 0) f.removed_at_s = injection.ended_s;
    out.push_back(f);
  }
  return out;
}

}  // namespace suspension::sim
