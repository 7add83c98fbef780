#include "config/scenario_config.h"

#include "config/checked_parse.h"
#include "config/vehicle_config.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

namespace suspension::config {
namespace {

bool needs_channel(FaultType type) {
  return type == SENSOR_STUCK || type == SENSOR_NOISE || type == SENSOR_DROPOUT;
}

bool needs_magnitude(FaultType type) {
  return type != SENSOR_STUCK && type != SENSOR_DROPOUT && type != ACTUATOR_STUCK;
}

// What a fault's magnitude can physically be, by type: beyond it the plant
// is no longer a car (a gain of 1e308, a negative damper) and the run fills
// with non-finite numbers instead of failing here.
struct MagnitudeRange {
  double min;
  double max;
  const char* unit;
};

MagnitudeRange magnitude_range(FaultType type) {
  switch (type) {
    case BODY_ACCEL_OFFSET:
      return {-50, 50, "m/s^2"};
    case WHEEL_ACCEL_OFFSET:
      return {-500, 500, "m/s^2"};
    case DEFLECTION_OFFSET:
      return {-0.5, 0.5, "m"};
    case BODY_ACCEL_GAIN:
    case WHEEL_ACCEL_GAIN:
    case DEFLECTION_GAIN:
      return {0, 10, "(gain factor)"};
    case SENSOR_NOISE:
      return {0, 1000, "(noise factor)"};
    case SENSOR_DROPOUT:
      return {0, 1, "(1 drops the samples)"};
    case DAMPING_CHANGE:
      return {0, 10, "(damping factor)"};
    case SPRING_STIFFNESS_CHANGE:
      return {0, 10, "(stiffness factor)"};
    case FRICTION_INCREASE:
      return {0, 10000, "N"};
    case BODY_MASS_CHANGE:
      return {-1000, 10000, "kg"};
    case ACTUATOR_SLOW:
      return {0.01, 100, "(time constant factor)"};
    default:
      return {-1e6, 1e6, ""};
  }
}

std::string plain(double v) {
  std::string s = std::to_string(v);
  while (s.size() > 1 && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

void check_vehicle(Checker& checker, const Checker::Node& root, const Scenario& scenario,
                   const VehicleConfig& vehicle) {
  // A corner's even share of the body: the geometry's split is the
  // dynamics library's, and this bound needs no more.
  const double share_kg = vehicle.body().mass_kg() / std::max(1, vehicle.corner_size());
  for (int i = 0; i < scenario.fault_size(); ++i) {
    const auto& fault = scenario.fault(i);
    const auto node = checker.child(root, "fault", i);
    const auto corner = fault.has_corner() ? corner_index(vehicle, fault.corner()) : std::nullopt;
    if (fault.has_corner() && !corner) {
      checker.fail(node, "corner", "unknown corner '" + fault.corner() + "' for vehicle '" + vehicle.name() + "'");
    }
    // A load taken off a corner leaves it at least half its share.
    if (corner && fault.type() == BODY_MASS_CHANGE && fault.has_magnitude() && fault.magnitude() < -0.5 * share_kg) {
      checker.fail(node, "magnitude",
                   "value " + plain(fault.magnitude()) + " kg takes more than half of corner " + fault.corner() +
                       "'s share of the body (" + plain(share_kg) + " kg) off");
    }
  }
}

void check_rules(Checker& checker, const Checker::Node& root, const Scenario& scenario) {
  // The ride metrics are taken from warmup_s on: a run that ends before it
  // would report comfort and safety of nothing (0, or NaN against a curve).
  if (scenario.has_duration_s() && scenario.warmup_s() >= scenario.duration_s()) {
    checker.fail(root, "warmup_s",
                 "value " + plain(scenario.warmup_s()) + " s is not below duration_s (" + plain(scenario.duration_s()) +
                     " s): the ride metrics, taken after the warm-up, would be empty");
  }
  for (int i = 1; i < scenario.speed_profile_size(); ++i) {
    if (scenario.speed_profile(i).time_s() <= scenario.speed_profile(i - 1).time_s()) {
      checker.fail(checker.child(root, "speed_profile", i), "time_s", "times must rise strictly");
    }
  }
  const auto road = checker.child(root, "road");
  if (scenario.road().has_random()) {
    const auto& random = scenario.road().random();
    if (random.min_cycles_per_m() >= random.max_cycles_per_m()) {
      checker.fail(checker.child(road, "random"), "max_cycles_per_m", "must be above min_cycles_per_m");
    }
  }
  if (scenario.road().has_rig()) {
    const auto& rig = scenario.road().rig();
    if (rig.kind() == RigExcitation::SINE_SWEEP && rig.start_hz() >= rig.end_hz()) {
      checker.fail(checker.child(road, "rig"), "end_hz", "must be above start_hz");
    }
  }
  for (int i = 0; i < scenario.road().obstacle_size(); ++i) {
    const auto& obstacle = scenario.road().obstacle(i);
    if (obstacle.count() > 1 && obstacle.spacing_m() < obstacle.length_m()) {
      checker.fail(checker.child(road, "obstacle", i), "spacing_m", "repeated obstacles must not overlap");
    }
  }
  for (int i = 0; i < scenario.manoeuvre_size(); ++i) {
    const auto node = checker.child(root, "manoeuvre", i);
    if (!scenario.manoeuvre(i).has_kind()) checker.fail(node, "kind", "required field is missing");
  }
  for (int i = 0; i < scenario.fault_size(); ++i) {
    const auto& fault = scenario.fault(i);
    const auto node = checker.child(root, "fault", i);
    if (!fault.has_type()) {
      checker.fail(node, "type", "required field is missing");
      continue;
    }
    if (!is_injectable(fault.type())) {
      checker.fail(node, "type", FaultType_Name(fault.type()) + " cannot be injected (a diagnosis result)");
    }
    if (needs_channel(fault.type()) && (!fault.has_channel() || fault.channel() == CHANNEL_UNSPECIFIED)) {
      checker.fail(node, "channel", FaultType_Name(fault.type()) + " needs the sensor channel");
    }
    if (needs_magnitude(fault.type()) && !fault.has_magnitude()) {
      checker.fail(node, "magnitude", FaultType_Name(fault.type()) + " needs a magnitude");
    }
    if (fault.has_magnitude() && std::isfinite(fault.magnitude())) {
      const MagnitudeRange range = magnitude_range(fault.type());
      if (fault.magnitude() < range.min || fault.magnitude() > range.max) {
        checker.fail(node, "magnitude",
                     "value " + plain(fault.magnitude()) + " out of range for " + FaultType_Name(fault.type()) +
                         ": must be in [" + plain(range.min) + ", " + plain(range.max) + "] " + range.unit);
      }
    }
    if (fault.has_end_s() && fault.end_s() <= fault.start_s()) {
      checker.fail(node, "end_s", "must be after start_s");
    }
    if (fault.start_s() >= scenario.duration_s()) {
      checker.fail(node, "start_s", "fault starts after the scenario ends");
    }
  }
}

}  // namespace

bool is_injectable(FaultType type) {
  return type != FAULT_NONE && static_cast<int>(type) < 40;
}

Loaded<Scenario> parse_scenario(const std::string& text, const std::string& name,
                                const std::vector<std::string>& overrides, const VehicleConfig* vehicle) {
  return parse_checked<Scenario>(text, name, overrides,
                                 [&](Checker& checker, const Checker::Node& root, const Scenario& scenario) {
                                   check_rules(checker, root, scenario);
                                   if (vehicle != nullptr) check_vehicle(checker, root, scenario, *vehicle);
                                 });
}

Loaded<Scenario> load_scenario(const std::string& path, const std::vector<std::string>& overrides,
                               const VehicleConfig* vehicle) {
  Loaded<Scenario> result;
  std::string text;
  if (!read_text_file(path, text, result.errors)) return result;
  return parse_scenario(text, path, overrides, vehicle);
}

}  // namespace suspension::config
