#include "config/vehicle_config.h"

#include "config/checked_parse.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

namespace suspension::config {
namespace {

bool valid_corner_id(const std::string& id) {
  if (id.empty() || id.size() > kMaxCornerIdLength) return false;
  for (const char c : id) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
    if (!ok) return false;
  }
  return true;
}

void check_actuator(Checker& checker, const Checker::Node& node, const DamperActuator& actuator) {
  if (actuator.damping_min_nspm() >= actuator.damping_max_nspm()) {
    checker.fail(node, "damping_min_nspm",
                 "must be below damping_max_nspm (" + std::to_string(actuator.damping_max_nspm()) + ")");
  }
  const double fail_safe = actuator.fail_safe_damping_nspm();
  if (fail_safe < actuator.damping_min_nspm() || fail_safe > actuator.damping_max_nspm()) {
    checker.fail(node, "fail_safe_damping_nspm", "must lie within [damping_min_nspm, damping_max_nspm]");
  }
  const auto& map = actuator.current_map();
  if (map.size() == 1) checker.fail(node, "current_map", "needs at least two points", 0);
  for (int i = 1; i < map.size(); ++i) {
    if (map[i].current_a() <= map[i - 1].current_a()) {
      checker.fail(node, "current_map", "currents must rise strictly from point to point", i);
    } else if (map[i].damping_nspm() > map[i - 1].damping_nspm()) {
      checker.fail(node, "current_map", "damping must not rise with current (Fig. 9)", i);
    }
  }
}

void check_corners(Checker& checker, const Checker::Node& root, const VehicleConfig& config) {
  if (config.corner_size() == 0) {
    checker.fail(root, "corner", "a vehicle needs corners");
    return;
  }
  if (config.corner_size() > kMaxCorners) {
    checker.fail(root, "corner", "at most " + std::to_string(kMaxCorners) + " corners are supported", kMaxCorners);
  }
  std::map<std::string, int> seen;
  bool left = false;
  bool right = false;
  double x_min = std::numeric_limits<double>::infinity();
  double x_max = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < config.corner_size(); ++i) {
    const Corner& corner = config.corner(i);
    const auto node = checker.child(root, "corner", i);
    if (corner.has_id()) {
      if (!valid_corner_id(corner.id())) {
        checker.fail(node, "id", "'" + corner.id() + "' is not a corner id (1-15 of A-Z a-z 0-9 _)");
      } else if (auto [it, inserted] = seen.emplace(corner.id(), i); !inserted) {
        checker.fail(node, "id",
                     "duplicate corner id '" + corner.id() + "' (also corner[" + std::to_string(it->second) + "])");
      }
    }
    left = left || corner.y_m() > 0.0;
    right = right || corner.y_m() < 0.0;
    x_min = std::min(x_min, corner.x_m());
    x_max = std::max(x_max, corner.x_m());
    for (int j = 0; j < i; ++j) {
      const Corner& other = config.corner(j);
      if (std::hypot(corner.x_m() - other.x_m(), corner.y_m() - other.y_m()) < 0.1) {
        checker.fail(node, "x_m", "corner stands within 0.1 m of corner[" + std::to_string(j) + "]");
      }
    }
    check_actuator(checker, checker.child(node, "damper_actuator"), corner.damper_actuator());
    const auto& spring = corner.variable_spring();
    if (spring.fitted() && spring.stiffness_min_npm() >= spring.stiffness_max_npm()) {
      checker.fail(checker.child(node, "variable_spring"), "stiffness_min_npm", "must be below stiffness_max_npm");
    }
  }
  // Roll and pitch need corners on both sides and on more than one axle.
  if (!left) checker.fail(root, "corner", "no corner on the left side (y_m > 0)");
  if (!right) checker.fail(root, "corner", "no corner on the right side (y_m < 0)");
  if (x_max - x_min < 0.5) checker.fail(root, "corner", "corners must stand on at least two axles (x_m apart)");

  std::map<std::string, int> in_bar;
  for (int b = 0; b < config.anti_roll_bar_size(); ++b) {
    const AntiRollBar& bar = config.anti_roll_bar(b);
    const auto node = checker.child(root, "anti_roll_bar", b);
    const auto l = corner_index(config, bar.left_corner());
    const auto r = corner_index(config, bar.right_corner());
    if (bar.has_left_corner() && !l) checker.fail(node, "left_corner", "unknown corner '" + bar.left_corner() + "'");
    if (bar.has_right_corner() && !r) checker.fail(node, "right_corner", "unknown corner '" + bar.right_corner() + "'");
    if (l && r) {
      if (*l == *r) {
        checker.fail(node, "right_corner", "a bar joins two different corners");
      } else if (config.corner(*l).y_m() <= config.corner(*r).y_m()) {
        checker.fail(node, "left_corner", "left_corner must stand left (larger y_m) of right_corner");
      }
      for (const auto& id : {bar.left_corner(), bar.right_corner()}) {
        if (auto [it, inserted] = in_bar.emplace(id, b); !inserted) {
          checker.fail(node, "left_corner",
                       "corner '" + id + "' already has anti_roll_bar[" + std::to_string(it->second) + "]");
        }
      }
    }
  }
}

void check_estimator(Checker& checker, const Checker::Node& root, const VehicleConfig& config) {
  const auto node = checker.child(root, "estimator");
  const auto& e = config.estimator();
  if (e.breakpoint_v13_mps() >= e.breakpoint_v35_mps()) {
    checker.fail(node, "breakpoint_v35_mps", "must be above breakpoint_v13_mps (4.12)");
  }
  if (e.breakpoint_v46_mps() >= e.breakpoint_v24_mps()) {
    checker.fail(node, "breakpoint_v46_mps", "must be below breakpoint_v24_mps (4.13)");
  }
  if (e.filter_cutoff_hz() >= 0.5 * config.sample_rate_hz()) {
    checker.fail(node, "filter_cutoff_hz", "must be below half the sample rate");
  }
  if (e.derivative_cutoff_hz() >= 0.5 * config.sample_rate_hz()) {
    checker.fail(node, "derivative_cutoff_hz", "must be below half the sample rate");
  }
  if (e.side_velocity_half_window_s() > e.excitation_lookahead_s()) {
    checker.fail(node, "side_velocity_half_window_s",
                 "must be at most excitation_lookahead_s (the centred fit needs samples after the one it decides)");
  }
  if (e.derivative_cutoff_hz() <= e.filter_cutoff_hz()) {
    checker.fail(node, "derivative_cutoff_hz", "must be above filter_cutoff_hz");
  }
}

void check_controller(Checker& checker, const Checker::Node& root, const VehicleConfig& config) {
  const auto node = checker.child(root, "controller");
  const double horizon_s = config.controller().realisation_horizon_s();
  if (horizon_s <= 0) return;
  // The realisation over the horizon needs samples the command still
  // reaches: past every valve's dead time (predictive_realisation.h).
  for (int i = 0; i < config.corner_size(); ++i) {
    const auto& valve = config.corner(i).damper_actuator();
    if (valve.kind() == DamperActuator::SEMI_ACTIVE && horizon_s <= valve.dead_time_s()) {
      checker.fail(node, "realisation_horizon_s",
                   "must be 0 or longer than corner[" + std::to_string(i) + "]'s valve dead time (" +
                       std::to_string(valve.dead_time_s()) + " s): within it no command takes effect");
      return;
    }
  }
}

void check_supervisor(Checker& checker, const Checker::Node& root, const VehicleConfig& config) {
  const auto& s = config.supervisor();
  if (s.accel_consistency_max_threshold_mps2() < s.accel_consistency_threshold_mps2()) {
    checker.fail(checker.child(root, "supervisor"), "accel_consistency_max_threshold_mps2",
                 "must be at least accel_consistency_threshold_mps2 (" +
                     std::to_string(s.accel_consistency_threshold_mps2()) + "), the floor it raises");
  }
}

void check_dds(Checker& checker, const Checker::Node& root, VehicleConfig& config, const std::string& base_dir) {
  if (!config.dds().has_profile_file() || config.dds().profile_file().empty()) return;
  std::filesystem::path profile(config.dds().profile_file());
  if (profile.is_relative()) profile = std::filesystem::path(base_dir.empty() ? "." : base_dir) / profile;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(profile, ec)) {
    checker.fail(checker.child(root, "dds"), "profile_file", "no such file '" + profile.string() + "'");
    return;
  }
  config.mutable_dds()->set_profile_file(std::filesystem::weakly_canonical(profile, ec).string());
}

}  // namespace

double wheelbase_m(const VehicleConfig& config) {
  double front = -1e9, rear = 1e9;
  for (const auto& c : config.corner()) {
    front = std::max(front, c.x_m());
    rear = std::min(rear, c.x_m());
  }
  return config.corner_size() > 0 ? front - rear : 0.0;
}

double brake_deceleration_mps2ppa(const VehicleConfig& config) {
  return config.handling().deceleration_per_brake_pressure_mps2pmpa() * 1e-6;
}

std::optional<int> corner_index(const VehicleConfig& config, std::string_view id) {
  for (int i = 0; i < config.corner_size(); ++i) {
    if (config.corner(i).id() == id) return i;
  }
  return std::nullopt;
}

Loaded<VehicleConfig> parse_vehicle_config(const std::string& text, const std::string& name,
                                           const std::vector<std::string>& overrides, const std::string& base_dir) {
  return parse_checked<VehicleConfig>(text, name, overrides,
                                      [&](Checker& checker, const Checker::Node& root, VehicleConfig& config) {
                                        check_corners(checker, root, config);
                                        check_estimator(checker, root, config);
                                        check_controller(checker, root, config);
                                        check_supervisor(checker, root, config);
                                        check_dds(checker, root, config, base_dir);
                                      });
}

Loaded<VehicleConfig> load_vehicle_config(const std::string& path, const std::vector<std::string>& overrides) {
  Loaded<VehicleConfig> result;
  std::string text;
  if (!read_text_file(path, text, result.errors)) return result;
  return parse_vehicle_config(text, path, overrides, std::filesystem::path(path).parent_path().string());
}

std::uint64_t samples_per_period(double sample_rate_hz, double rate_hz) {
  return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(sample_rate_hz / rate_hz)));
}

}  // namespace suspension::config
