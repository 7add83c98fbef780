// suspension-monitor: joins a running vehicle and shows its suspension's
// health: vehicle health, per-corner status, active faults (code, state,
// age), key estimates.
//   suspension-monitor --config FILE [--dds-profile FILE] [--domain N]
//       [--once] [--json] [--timeout S] [--log-level L]
// Live, refreshing view by default; --json writes one JSON object per
// event (a VehicleFaultState, CornerFault or, at 1 Hz, the corners' states);
// --once prints the current state (transient-local topics give it to a late
// joiner at once) and exits. Exit 3 when nothing is found within --timeout.

#include "dds/participant.h"
#include "dds/topics.h"
#include "log/logging.h"
#include "node_support/node_options.h"

#include "suspension/faults.pb.h"

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

namespace {

using namespace suspension;
using Clock = std::chrono::steady_clock;
// Keys in the order written: readers (and tests) see the fields as listed.
using Json = nlohmann::ordered_json;

constexpr const char* kUsage =
    "usage: suspension-monitor --config FILE [--dds-profile FILE] [--domain N] [--once] [--json]\n"
    "         [--timeout S] [--log-level L]\n";

const char* health_name(Health h) {
  switch (h) {
    case HEALTH_OK:
      return "OK";
    case HEALTH_DEGRADED:
      return "DEGRADED";
    case HEALTH_FAIL_SAFE:
      return "FAIL_SAFE";
    case HEALTH_LOST:
      return "LOST";
  }
  return "?";
}

const char* status_name(FaultStatus s) {
  switch (s) {
    case FAULT_SUSPECTED:
      return "SUSPECTED";
    case FAULT_CONFIRMED:
      return "CONFIRMED";
    case FAULT_LATCHED:
      return "LATCHED";
    case FAULT_HEALED:
      return "HEALED";
  }
  return "?";
}

const char* mode_name(ControllerMode m) {
  switch (m) {
    case CONTROLLER_PASSIVE:
      return "passive";
    case CONTROLLER_NORMAL:
      return "normal";
    case CONTROLLER_LOCAL:
      return "local";
    case CONTROLLER_FAIL_SAFE:
      return "fail-safe";
  }
  return "?";
}

// A fault's name from its code, never from the wire's text: a peer sent
// `FORGED","status":"HEALED` as a name and the JSON carried it (issue 22).
std::string fault_name(const ActiveFault& f) {
  if (config::FaultType_IsValid(f.fault_type())) {
    return config::FaultType_Name(static_cast<config::FaultType>(f.fault_type()));
  }
  return "UNKNOWN_TYPE_" + std::to_string(f.fault_type());
}

// What the text view prints of a string from the wire: printable ASCII only.
std::string printable(const std::string& text) {
  std::string out;
  for (const char c : text) out += (c >= 0x20 && c < 0x7f) ? c : '?';
  return out;
}

Json json_number(double v) {
  if (!std::isfinite(v)) return nullptr;
  return v;
}

Json fault_json(const ActiveFault& f) {
  return {{"corner", f.corner_id().to_string()},
          {"code", f.code()},
          {"type", fault_name(f)},
          {"status", status_name(f.status())},
          {"severity", json_number(f.severity())},
          {"first_seen_s", json_number(static_cast<double>(f.first_seen_ns()) * 1e-9)}};
}

// One JSON object a line; the library escapes every string, and bytes that
// are not UTF-8 are replaced rather than passed on.
void print_json(const Json& j) {
  std::printf("%s\n", j.dump(-1, ' ', false, Json::error_handler_t::replace).c_str());
  std::fflush(stdout);
}

struct View {
  std::mutex mutex;
  std::optional<VehicleFaultState> health;
  std::map<std::string, CornerState> states;
  std::map<std::string, CornerFault> faults;
  bool json = false;

  void print_json_health(const VehicleFaultState& s) {
    Json corners = Json::array();
    for (const auto& c : s.corners()) {
      corners.push_back({{"id", c.corner_id().to_string()},
                         {"health", health_name(c.health())},
                         {"alive", c.alive()},
                         {"active_faults", c.active_faults()}});
    }
    Json faults_out = Json::array();
    for (const auto& f : s.faults()) faults_out.push_back(fault_json(f));
    print_json({{"event", "vehicle_fault_state"},
                {"t_s", json_number(static_cast<double>(s.sample_time_ns()) * 1e-9)},
                {"health", health_name(s.health())},
                {"corners", corners},
                {"faults", faults_out}});
  }
  void print_json_fault(const CornerFault& f) {
    Json faults_out = Json::array();
    for (const auto& a : f.faults()) faults_out.push_back(fault_json(a));
    print_json({{"event", "corner_fault"},
                {"corner", f.corner_id().to_string()},
                {"t_s", json_number(static_cast<double>(f.sample_time_ns()) * 1e-9)},
                {"health", health_name(f.health())},
                {"faults", faults_out}});
  }
  void print_json_states() {
    for (const auto& [id, s] : states) {
      print_json({{"event", "corner_state"},
                  {"corner", id},
                  {"t_s", json_number(static_cast<double>(s.sample_time_ns()) * 1e-9)},
                  {"mode", mode_name(s.controller_mode())},
                  {"body_mass_kg", json_number(s.body_mass_kg().value())},
                  {"damping_compression_nspm", json_number(s.damping_compression_nspm().value())},
                  {"damping_command_nspm", json_number(s.damping_command_nspm())},
                  {"parity_normalised", json_number(s.parity_residual_normalised())},
                  {"rejected_samples", s.rejected_samples()}});
    }
  }

  // The text view: what the supervisor says, then each corner's state.
  std::string text() {
    std::string out;
    char line[256];
    if (health) {
      std::snprintf(line, sizeof line, "vehicle %-10s at %.2f s\n\n", health_name(health->health()),
                    static_cast<double>(health->sample_time_ns()) * 1e-9);
      out += line;
    } else {
      out += "vehicle: no VehicleFaultState yet (is suspension-supervisor running?)\n\n";
    }
    out += "corner  health      alive  faults  mode       body mass   damping   command   parity  refused\n";
    for (const auto& [id, s] : states) {
      std::string h = "?", alive = "?", count = "?";
      if (health) {
        for (const auto& c : health->corners()) {
          if (c.corner_id() == id) {
            h = health_name(c.health());
            alive = c.alive() ? "yes" : "no";
            count = std::to_string(c.active_faults());
          }
        }
      }
      const double damping = s.damping_compression_nspm().value();
      char damping_text[24] = "     - Ns/m";  // not estimated (yet)
      if (std::isfinite(damping)) std::snprintf(damping_text, sizeof damping_text, "%6.0f Ns/m", damping);
      std::snprintf(line, sizeof line, "%-7s %-11s %-6s %-7s %-10s %7.1f kg %s %6.0f Ns/m %6.2f %8u\n",
                    printable(id).c_str(), h.c_str(), alive.c_str(), count.c_str(), mode_name(s.controller_mode()),
                    s.body_mass_kg().value(), damping_text, s.damping_command_nspm(), s.parity_residual_normalised(),
                    s.rejected_samples());
      out += line;
    }
    out += "\nactive faults\n";
    bool any = false;
    if (health) {
      const double now = static_cast<double>(health->sample_time_ns()) * 1e-9;
      for (const auto& f : health->faults()) {
        any = true;
        std::snprintf(line, sizeof line, "  %-5s %5u %-24s %-10s age %6.2f s  severity %.1f\n",
                      f.corner_id().size() == 0 ? "(veh)" : printable(f.corner_id().to_string()).c_str(), f.code(),
                      fault_name(f).c_str(), status_name(f.status()),
                      now - static_cast<double>(f.first_seen_ns()) * 1e-9, f.severity());
        out += line;
      }
    }
    if (!any) out += "  none\n";
    return out;
  }
};

}  // namespace

int main(int argc, char** argv) {
  using namespace suspension;
  bool once = false, json = false;
  double timeout_s = 3;
  const auto common = node::parse_common(
      argc, argv, "suspension-monitor", kUsage,
      [&](const std::string& flag, const std::string& value) {
        if (flag == "--once")
          once = true;
        else if (flag == "--json")
          json = true;
        else if (flag == "--timeout") {
          try {
            timeout_s = std::stod(value);
          } catch (const std::exception&) {
            timeout_s = -1;
          }
          if (!(timeout_s > 0)) {
            std::fprintf(stderr, "suspension-monitor: --timeout needs seconds > 0, got '%s'\n", value.c_str());
            std::exit(2);
          }
        } else {
          return false;
        }
        return true;
      },
      {"--once", "--json"});
  log::init("monitor", "", *log::parse_level(common.log_level));
  const auto vehicle = node::load_config(common);
  if (!vehicle) return 2;
  node::install_stop_handlers();
  try {
    const auto options = node::participant_options(common, *vehicle, "suspension-monitor");
    suspension::dds::Participant participant(options);
    // Best-effort readers match lockstep (lossless) and real-time writers alike.
    const auto timing = node::topic_timing(*vehicle, node::Clock::kRealtime);
    View view;
    view.json = json && !once;
    // Whose word the view takes (common/bus): the first supervisor heard,
    // until quiet for three of its 1 s publications; per corner the
    // CornerState writer followed, and CornerFault only from that writer's
    // participant (the corner's own service).
    bus::WriterFollower health_writer(3 * std::int64_t{1'000'000'000});
    std::map<std::string, bus::WriterFollower> state_writers;
    std::uint64_t refused = 0;
    auto refuse = [&](const char* what, const std::string& corner, const bus::WriterId& writer) {
      if (node::worth_logging(++refused)) {
        spdlog::warn("monitor: {} of '{}' from writer {} refused: not the writer followed ({} so far)", what,
                     printable(corner), suspension::dds::writer_name(writer), refused);
      }
    };
    suspension::dds::ReaderEvents<VehicleFaultState> he;
    he.on_data = [&](const VehicleFaultState& s, const suspension::dds::SampleMeta& meta) {
      std::lock_guard lock(view.mutex);
      const auto writer = suspension::dds::writer_id(meta.writer);
      if (health_writer.admit(writer, node::monotonic_ns()) == bus::Follow::kRefused) {
        refuse("VehicleFaultState", "", writer);
        return;
      }
      view.health = s;
      if (view.json) view.print_json_health(s);
    };
    suspension::dds::ReaderEvents<CornerFault> fe;
    fe.on_data = [&](const CornerFault& f, const suspension::dds::SampleMeta& meta) {
      std::lock_guard lock(view.mutex);
      const std::string id = f.corner_id().to_string();
      const auto writer = suspension::dds::writer_id(meta.writer);
      const auto owner = state_writers.find(id);
      if (owner != state_writers.end() && !bus::of_followed_participant(owner->second, writer)) {
        refuse("CornerFault", id, writer);
        return;
      }
      view.faults[id] = f;
      if (view.json) view.print_json_fault(f);
    };
    suspension::dds::ReaderEvents<CornerState> se;
    se.on_data = [&](const CornerState& s, const suspension::dds::SampleMeta& meta) {
      std::lock_guard lock(view.mutex);
      const std::string id = s.corner_id().to_string();
      const auto writer = suspension::dds::writer_id(meta.writer);
      auto follower = state_writers.try_emplace(id, node::writer_takeover_ns(*vehicle)).first;
      if (follower->second.admit(writer, node::monotonic_ns()) == bus::Follow::kRefused) {
        refuse("CornerState", id, writer);
        return;
      }
      view.states[id] = s;
    };
    suspension::dds::TopicReader<VehicleFaultState> health(participant, suspension::dds::Topic<VehicleFaultState>::name,
                                                           suspension::dds::Topic<VehicleFaultState>::qos(timing), he);
    suspension::dds::TopicReader<CornerFault> faults(participant, suspension::dds::Topic<CornerFault>::name,
                                                     suspension::dds::Topic<CornerFault>::qos(timing), fe);
    suspension::dds::TopicReader<CornerState> states(participant, suspension::dds::Topic<CornerState>::name,
                                                     suspension::dds::Topic<CornerState>::qos(timing), se);
    const auto give_up = Clock::now() + std::chrono::duration<double>(timeout_s);
    auto found = [&] {
      std::lock_guard lock(view.mutex);
      return view.health.has_value() || !view.faults.empty();
    };
    while (!found() && Clock::now() < give_up && !node::stop_requested()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (!found()) {
      std::fprintf(stderr,
                   "suspension-monitor: no suspension found on domain %u within %.1f s (profile %s '%s'): "
                   "is suspension-supervisor running with the same domain and profile?\n",
                   options.domain_id, timeout_s,
                   options.profile_file.empty() ? "(default)" : options.profile_file.c_str(),
                   options.profile_name.c_str());
      return 3;
    }
    if (once) {
      // A state of every corner the supervisor lists (they are discovered
      // one by one), within the timeout.
      auto every_state = [&] {
        std::lock_guard lock(view.mutex);
        if (!view.health) return false;
        for (const auto& c : view.health->corners()) {
          if (!view.states.count(c.corner_id().to_string())) return false;
        }
        return true;
      };
      const auto states_by = Clock::now() + std::chrono::duration<double>(timeout_s);
      while (!every_state() && Clock::now() < states_by) std::this_thread::sleep_for(std::chrono::milliseconds(20));
      std::lock_guard lock(view.mutex);
      if (json) {
        if (view.health) view.print_json_health(*view.health);
        view.print_json_states();
      } else {
        std::printf("%s", view.text().c_str());
      }
      return 0;
    }
    auto last_states = Clock::now();
    while (!node::stop_requested()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
      std::lock_guard lock(view.mutex);
      if (json) {
        if (Clock::now() - last_states > std::chrono::seconds(1)) {
          view.print_json_states();
          last_states = Clock::now();
        }
      } else {
        std::printf("\033[H\033[2J%s", view.text().c_str());
        std::fflush(stdout);
      }
    }
  } catch (const std::exception& error) {
    spdlog::error("monitor: {}", error.what());
    return 1;
  }
  return 0;
}
