#pragma once
// Loading and validating a vehicle configuration (idl/proto/suspension/
// vehicle_config.proto): parse, apply --set overrides, check every (limits)
// range, then the rules that span fields (docs/architecture.md rule 5).

#include "config/config_error.h"

#include "suspension/vehicle_config.pb.h"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace suspension::config {

// Most corners one vehicle may have (bounded sequences of the DDS types).
inline constexpr int kMaxCorners = 16;
// Longest corner id (the DDS CornerId is a string<15>).
inline constexpr std::size_t kMaxCornerIdLength = 15;

Loaded<VehicleConfig> load_vehicle_config(const std::string& path, const std::vector<std::string>& overrides = {});

// The same from text in memory; `name` stands for the file in messages, and
// relative paths inside are taken from `base_dir`.
Loaded<VehicleConfig> parse_vehicle_config(const std::string& text, const std::string& name,
                                           const std::vector<std::string>& overrides = {},
                                           const std::string& base_dir = ".");

// Index of the corner with this id, if there is one.
std::optional<int> corner_index(const VehicleConfig& config, std::string_view id);

// Distance from the rearmost to the foremost corner (x_m), m.
double wheelbase_m(const VehicleConfig& config);

// handling.deceleration_per_brake_pressure in SI units: m/s^2 per Pa (the
// config says per MPa; VehicleMotion carries Pa).
double brake_deceleration_mps2ppa(const VehicleConfig& config);

// Samples between two events of a slower stream of the vehicle (the
// supervisor's ticks, corner states, VehicleMotion): at least one.
std::uint64_t samples_per_period(double sample_rate_hz, double rate_hz);

}  // namespace suspension::config
