#pragma once
// What every suspension process takes from its command line (the options
// themselves: command_line.h) and how it stops: SIGINT and SIGTERM ask for
// a clean shutdown (stop_requested()).

#include "bus/followed_stream.h"
#include "dds/participant.h"
#include "dds/topics.h"
#include "log/log_throttle.h"

#include "suspension/vehicle_config.pb.h"

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace suspension::node {

enum class Clock { kRealtime, kLockstep };

struct CommonOptions {
  std::string config;
  std::vector<std::string> sets;        // --set path=value on the vehicle config
  std::string dds_profile;              // empty: the config's, else deploy/dds/local.xml
  std::optional<std::uint32_t> domain;  // empty: the config's
  std::string log_level = "info";
  Clock clock = Clock::kRealtime;
  int rt_priority = 0;  // SCHED_FIFO priority, 0: normal policy (realtime.h)
};

// Loads and validates the vehicle configuration; logs every error (file,
// field, reason) and returns nothing on failure.
std::optional<config::VehicleConfig> load_config(const CommonOptions& options);

// The DDS profile file: --dds-profile, else the config's (relative to the
// config file's folder), else empty (the installation's default).
std::string profile_file(const CommonOptions& options, const config::VehicleConfig& vehicle);

// The topics' timing (deadlines, lease) from the configuration; with the
// lockstep clock the per-sample streams are lossless.
dds::TopicTiming topic_timing(const config::VehicleConfig& vehicle, Clock clock);

// How a receiver takes a periodic stream of `period_ns` (common/bus): the
// writer it follows and how far the stream may jump, from dds.* of the
// config. Sequence steps are samples for SensorSample, ticks of the
// supervisor for SupervisorCommand.
bus::StreamGateParams stream_gate(const config::VehicleConfig& vehicle, std::int64_t period_ns);
std::int64_t writer_takeover_ns(const config::VehicleConfig& vehicle);
bus::FollowedStream followed_stream(const config::VehicleConfig& vehicle, std::int64_t period_ns);

// Monotonic now, in ns: the receivers' clock for writer silence.
std::int64_t monotonic_ns();

// The participant of a process: profile file and name from the options and
// the config, domain from --domain or the config, `name` as others see it,
// `identity` its role on a secured bus (deploy/dds/secure.xml: corner-FL,
// supervisor, vehicle, monitor, recorder; docs/security.md).
dds::ParticipantOptions participant_options(const CommonOptions& options, const config::VehicleConfig& vehicle,
                                            const std::string& name, const std::string& identity);

// A reader's refusals (dds::ReaderEvents::with_refusals) as warnings
// "PROGRAM: why".
std::function<void(const std::string&)> refusal_log(const std::string& program);

// For input a sender can flood us with (log/log_throttle.h).
using log::worth_logging;

void install_stop_handlers();
bool stop_requested();
// Set by SIGINT/SIGTERM: what a node's run() loop watches.
const std::atomic<bool>& stop_flag();
// For tests and tools that stop a node from inside.
void request_stop();

}  // namespace suspension::node
