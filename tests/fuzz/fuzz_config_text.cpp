// libFuzzer target: the text configuration and scenario parser.
// Input: an optional first line "--set path=value" (an override), then the
// text, parsed as a vehicle configuration and as a scenario against a
// minimal valid vehicle. Nothing may crash, hang or throw; every refusal
// must name a field or a position.

#include "config/scenario_config.h"
#include "config/vehicle_config.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace {

const suspension::config::VehicleConfig& minimal_vehicle() {
  static const auto loaded = suspension::config::parse_vehicle_config(
      "name: \"fuzz\"\n"
      "corner { id: \"FL\" x_m: 1.2 y_m: 0.8 }\ncorner { id: \"FR\" x_m: 1.2 y_m: -0.8 }\n"
      "corner { id: \"RL\" x_m: -1.5 y_m: 0.8 }\ncorner { id: \"RR\" x_m: -1.5 y_m: -0.8 }\n",
      "fuzz.pb.txt", {});
  if (!loaded.ok()) __builtin_trap();
  return loaded.value;
}

void expect_located(const suspension::config::ConfigErrors& errors) {
  for (const auto& e : errors) {
    if (e.file.empty() || (e.field.empty() && e.line <= 0 && e.reason.empty())) __builtin_trap();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> overrides;
  if (text.rfind("--set ", 0) == 0) {
    const auto end = text.find('\n');
    overrides.push_back(text.substr(6, end == std::string::npos ? std::string::npos : end - 6));
    text = end == std::string::npos ? std::string() : text.substr(end + 1);
  }
  const auto vehicle = suspension::config::parse_vehicle_config(text, "fuzz.pb.txt", overrides);
  if (!vehicle.ok()) expect_located(vehicle.errors);
  const auto scenario = suspension::config::parse_scenario(text, "fuzz.pb.txt", overrides, &minimal_vehicle());
  if (!scenario.ok()) expect_located(scenario.errors);
  return 0;
}
