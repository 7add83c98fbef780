#include "node_support/node_options.h"

#include "config/vehicle_config.h"
#include "log/logging.h"
#include "node_support/realtime.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>

namespace suspension::node {
namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_stop_signal(int) {
  g_stop.store(true);
}

}  // namespace

std::optional<config::VehicleConfig> load_config(const CommonOptions& options) {
  const auto loaded = config::load_vehicle_config(options.config, options.sets);
  if (!loaded.ok()) {
    for (const auto& error : loaded.errors) spdlog::error("{}", error.to_string());
    return std::nullopt;
  }
  return loaded.value;
}

std::string profile_file(const CommonOptions& options, const config::VehicleConfig& vehicle) {
  if (!options.dds_profile.empty()) return options.dds_profile;
  if (vehicle.dds().profile_file().empty()) return {};
  const std::filesystem::path file(vehicle.dds().profile_file());
  if (file.is_absolute()) return file.string();
  return (std::filesystem::path(options.config).parent_path() / file).string();
}

dds::TopicTiming topic_timing(const config::VehicleConfig& vehicle, Clock clock) {
  using std::chrono::nanoseconds;
  dds::TopicTiming t;
  t.sample_period = nanoseconds(std::llround(1e9 / vehicle.sample_rate_hz()));
  t.sample_deadline_periods = vehicle.dds().sample_deadline_periods();
  t.corner_state_period = nanoseconds(std::llround(1e9 / vehicle.dds().corner_state_rate_hz()));
  t.supervisor_period = nanoseconds(std::llround(1e9 / vehicle.dds().supervisor_rate_hz()));
  t.lossless_streams = clock == Clock::kLockstep;
  return t;
}

bus::StreamGateParams stream_gate(const config::VehicleConfig& vehicle, std::int64_t period_ns) {
  bus::StreamGateParams p;
  p.period_ns = period_ns;
  p.max_gap = vehicle.dds().max_sample_gap();
  // The writers stamp vehicle time as sequence * period exactly; a quarter
  // period leaves room for a rate that does not divide a second.
  p.time_tolerance_ns = std::max<std::int64_t>(1, period_ns / 4);
  p.resync_count = static_cast<int>(vehicle.dds().resync_samples());
  return p;
}

std::int64_t writer_takeover_ns(const config::VehicleConfig& vehicle) {
  return std::llround(vehicle.dds().writer_takeover_ms() * 1e6);
}

bus::FollowedStream followed_stream(const config::VehicleConfig& vehicle, std::int64_t period_ns) {
  return bus::FollowedStream(writer_takeover_ns(vehicle), stream_gate(vehicle, period_ns));
}

std::function<void(const std::string&)> refusal_log(const std::string& program) {
  return [program](const std::string& why) { spdlog::warn("{}: {}", program, why); };
}

std::int64_t monotonic_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

dds::ParticipantOptions participant_options(const CommonOptions& options, const config::VehicleConfig& vehicle,
                                            const std::string& name, const std::string& identity) {
  dds::ParticipantOptions p;
  p.identity = identity;
  p.profile_file = profile_file(options, vehicle);
  p.profile_name = vehicle.dds().participant_profile();
  p.domain_id = options.domain.value_or(vehicle.dds().domain_id());
  p.name = name;
  return p;
}

const std::atomic<bool>& stop_flag() {
  return g_stop;
}

void install_stop_handlers() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

bool stop_requested() {
  return g_stop.load();
}
void request_stop() {
  g_stop.store(true);
}

}  // namespace suspension::node
