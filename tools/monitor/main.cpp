// suspension-monitor: joins a running vehicle and shows its suspension's
// health: vehicle health, per-corner status, active faults (code, state,
// age), the fault memories (ISO 14229-1 status bits, freeze frames), key
// estimates; and clears fault memories.
//   suspension-monitor [--config FILE] [--dds-profile FILE] [--domain N]
//       [--once] [--json] [--timeout S] [--log-level L]
//       [--clear [CODE]] [--target ID]
// Live, refreshing view by default; --json writes one JSON object per
// event (a VehicleFaultState, CornerFault or, at 1 Hz, the corners' states);
// --once prints the current state (transient-local topics give it to a late
// joiner at once) and exits: 0 when the vehicle is there, 3 when nothing is
// found or the vehicle is stale (no corner heard within its deadline).
// Levels as ROS diagnostic_msgs: OK, WARN (degraded), ERROR (fail-safe,
// lost), STALE (nothing heard for the deadline: a CornerState's 10
// periods, 3 s of the supervisor's 1 Hz VehicleFaultState). --clear asks every service (or --target's) to
// clear CODE, or every code, waits for each one's answer and prints it;
// exit 0 if something was cleared (or, for every code, all answered), 4 if
// every answer was "not stored" / "not one of mine". Exit 3 when nothing is
// found (or nobody answers) within --timeout.

#include "dds/participant.h"
#include "dds/topics.h"
#include "diagnosis/fault_memory.h"
#include "log/logging.h"
#include "node_support/command_line.h"
#include "node_support/crash_report.h"
#include "node_support/node_options.h"

#include "suspension/faults.pb.h"

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace suspension;
using Clock = std::chrono::steady_clock;
// Keys in the order written: readers (and tests) see the fields as listed.
using Json = nlohmann::ordered_json;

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

// The level of a health as ROS diagnostic_msgs/DiagnosticStatus has it.
const char* level_name(Health h) {
  switch (h) {
    case HEALTH_OK:
      return "OK";
    case HEALTH_DEGRADED:
      return "WARN";
    case HEALTH_FAIL_SAFE:
    case HEALTH_LOST:
      return "ERROR";
  }
  return "ERROR";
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
// For an ActiveFault and a StoredFault alike.
template <typename Fault>
std::string fault_name(const Fault& f) {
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

Json freeze_frame_json(const FreezeFrame& f) {
  return {{"time_s", json_number(f.time_s())},
          {"deflection_m", json_number(f.deflection_m())},
          {"deflection_velocity_mps", json_number(f.deflection_velocity_mps())},
          {"body_accel_mps2", json_number(f.body_accel_mps2())},
          {"damping_command_nspm", json_number(f.damping_command_nspm())},
          {"vehicle_speed_mps", json_number(f.vehicle_speed_mps())},
          {"parity_residual_mps2", json_number(f.parity_residual_mps2())},
          {"body_mass_estimate_kg", json_number(f.body_mass_estimate_kg())},
          {"damping_estimate_nspm", json_number(f.damping_estimate_nspm())},
          {"spring_estimate_npm", json_number(f.spring_estimate_npm())}};
}

Json stored_json(const StoredFault& f) {
  char status[8];
  std::snprintf(status, sizeof status, "0x%02X", f.status());
  Json bits = Json::array();
  const std::string names = diagnosis::dtc_status_names(f.status());
  for (std::size_t from = 0; from < names.size();) {
    const std::size_t bar = names.find('|', from);
    bits.push_back(names.substr(from, bar == std::string::npos ? std::string::npos : bar - from));
    if (bar == std::string::npos) break;
    from = bar + 1;
  }
  return {{"code", f.code()},
          {"type", fault_name(f)},
          {"status", status},
          {"status_bits", bits},
          {"occurrences", f.occurrences()},
          {"first", {{"cycle", f.first_cycle()}, {"t_s", static_cast<double>(f.first_ns()) * 1e-9}}},
          {"last", {{"cycle", f.last_cycle()}, {"t_s", static_cast<double>(f.last_ns()) * 1e-9}}},
          {"passed_cycles", f.passed_cycles()},
          {"freeze_frame", freeze_frame_json(f.freeze_frame())}};
}

template <typename Memory>
Json memory_json(const Memory& memory) {
  Json out = Json::array();
  for (const auto& m : memory) out.push_back(stored_json(m));
  return out;
}

// The status byte as the eight bits' initials, set ones upper case:
// "TF TFC PD CD TNC TFS TNCC WIR" reads e.g. "F-FPC--S-W".
std::string status_letters(std::uint8_t status) {
  static constexpr const char* kLetters[8] = {"TF", "TC", "PD", "CD", "NC", "FS", "NT", "WI"};
  std::string out;
  for (int bit = 0; bit < 8; ++bit) {
    if (!out.empty()) out += ' ';
    out += (status & (1u << bit)) != 0 ? kLetters[bit] : "--";
  }
  return out;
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
  // When each was last heard (this host's clock), and how long is stale.
  std::optional<Clock::time_point> health_heard;
  std::map<std::string, Clock::time_point> state_heard;
  Clock::duration corner_deadline = std::chrono::milliseconds(200);
  Clock::duration health_deadline = std::chrono::seconds(3);

  bool corner_stale(const std::string& id, Clock::time_point now) const {
    const auto it = state_heard.find(id);
    return it == state_heard.end() || now - it->second > corner_deadline;
  }
  bool health_stale(Clock::time_point now) const { return !health_heard || now - *health_heard > health_deadline; }
  // Every corner the supervisor lists and every one heard from.
  std::vector<std::string> corner_ids() const {
    std::vector<std::string> ids;
    if (health) {
      for (const auto& c : health->corners()) ids.push_back(c.corner_id().to_string());
    }
    for (const auto& [id, s] : states) {
      if (std::find(ids.begin(), ids.end(), id) == ids.end()) ids.push_back(id);
    }
    return ids;
  }
  // The vehicle is there while its supervisor and one corner are heard.
  bool vehicle_stale(Clock::time_point now) const {
    if (health_stale(now)) return true;
    for (const auto& id : corner_ids()) {
      if (!corner_stale(id, now)) return false;
    }
    return true;
  }
  std::string why_stale(Clock::time_point now) const {
    auto ago = [&](Clock::time_point t) { return std::chrono::duration<double>(now - t).count(); };
    if (!health_heard) return "no VehicleFaultState";
    if (health_stale(now)) return fmt::format("no VehicleFaultState for {:.1f} s", ago(*health_heard));
    if (state_heard.empty()) return "no CornerState from any corner";
    Clock::time_point last = state_heard.begin()->second;
    for (const auto& [id, t] : state_heard) last = std::max(last, t);
    return fmt::format("no CornerState for {:.1f} s", ago(last));
  }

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
                {"level", level_name(s.health())},
                {"corners", corners},
                {"faults", faults_out},
                {"memory", memory_json(s.memory())}});
  }
  void print_json_fault(const CornerFault& f) {
    Json faults_out = Json::array();
    for (const auto& a : f.faults()) faults_out.push_back(fault_json(a));
    print_json({{"event", "corner_fault"},
                {"corner", f.corner_id().to_string()},
                {"t_s", json_number(static_cast<double>(f.sample_time_ns()) * 1e-9)},
                {"health", health_name(f.health())},
                {"faults", faults_out},
                {"operation_cycle", f.operation_cycle()},
                {"memory", memory_json(f.memory())}});
  }
  void print_json_states() {
    const auto now = Clock::now();
    for (const auto& [id, s] : states) {
      print_json({{"event", "corner_state"},
                  {"corner", id},
                  {"t_s", json_number(static_cast<double>(s.sample_time_ns()) * 1e-9)},
                  {"stale", corner_stale(id, now)},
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
    char line[512];
    const auto now = Clock::now();
    if (health && vehicle_stale(now)) {
      std::snprintf(line, sizeof line, "vehicle STALE      %s (last said %s at %.2f s)\n\n", why_stale(now).c_str(),
                    health_name(health->health()), static_cast<double>(health->sample_time_ns()) * 1e-9);
      out += line;
    } else if (health) {
      std::snprintf(line, sizeof line, "vehicle %-10s %-5s at %.2f s\n\n", health_name(health->health()),
                    level_name(health->health()), static_cast<double>(health->sample_time_ns()) * 1e-9);
      out += line;
    } else {
      out += "vehicle: no VehicleFaultState yet (is suspension-supervisor running?)\n\n";
    }
    out += "corner  health      level  alive  faults  mode       body mass   damping   command   parity  refused\n";
    for (const auto& id : corner_ids()) {
      std::string h = "?", level = "?", alive = "?", count = "?";
      if (health) {
        for (const auto& c : health->corners()) {
          if (c.corner_id() == id) {
            h = health_name(c.health());
            level = level_name(c.health());
            alive = c.alive() ? "yes" : "no";
            count = std::to_string(c.active_faults());
          }
        }
      }
      if (corner_stale(id, now)) level = "STALE";
      const auto state = states.find(id);
      if (state == states.end()) {
        std::snprintf(line, sizeof line, "%-7s %-11s %-6s %-6s %-7s (no CornerState heard)\n", printable(id).c_str(),
                      h.c_str(), level.c_str(), alive.c_str(), count.c_str());
        out += line;
        continue;
      }
      const auto& s = state->second;
      const double damping = s.damping_compression_nspm().value();
      char damping_text[24] = "     - Ns/m";  // not estimated (yet)
      if (std::isfinite(damping)) std::snprintf(damping_text, sizeof damping_text, "%6.0f Ns/m", damping);
      std::snprintf(line, sizeof line, "%-7s %-11s %-6s %-6s %-7s %-10s %7.1f kg %s %6.0f Ns/m %6.2f %8u\n",
                    printable(id).c_str(), h.c_str(), level.c_str(), alive.c_str(), count.c_str(),
                    mode_name(s.controller_mode()), s.body_mass_kg().value(), damping_text, s.damping_command_nspm(),
                    s.parity_residual_normalised(), s.rejected_samples());
      out += line;
    }
    out += "\nactive faults\n";
    bool any = false;
    if (health) {
      const double vehicle_now_s = static_cast<double>(health->sample_time_ns()) * 1e-9;
      for (const auto& f : health->faults()) {
        any = true;
        std::snprintf(line, sizeof line, "  %-5s %5u %-24s %-10s age %6.2f s  severity %.1f\n",
                      f.corner_id().size() == 0 ? "(veh)" : printable(f.corner_id().to_string()).c_str(), f.code(),
                      fault_name(f).c_str(), status_name(f.status()),
                      vehicle_now_s - static_cast<double>(f.first_seen_ns()) * 1e-9, f.severity());
        out += line;
      }
    }
    if (!any) out += "  none\n";
    out +=
        "\nfault memory (ISO 14229-1 status: TF testFailed, TC ..ThisOperationCycle, PD pending, CD confirmed,\n"
        "  NC testNotCompletedSinceLastClear, FS testFailedSinceLastClear, NT ..NotCompletedThisCycle, WI warning)\n";
    bool stored = false;
    const auto print_record = [&](const std::string& id, const StoredFault& m) {
      stored = true;
      const auto& ff = m.freeze_frame();
      std::snprintf(line, sizeof line,
                    "  %-5s %5u %-24s 0x%02X %s  x%-3u first %u:%.2f s last %u:%.2f s aged %u\n"
                    "        freeze frame: D %.4f m, Ddot %.3f m/s, zB'' %.2f m/s^2, command %.0f Ns/m, %.1f m/s\n",
                    id.c_str(), m.code(), fault_name(m).c_str(), m.status(), status_letters(m.status()).c_str(),
                    m.occurrences(), m.first_cycle(), static_cast<double>(m.first_ns()) * 1e-9, m.last_cycle(),
                    static_cast<double>(m.last_ns()) * 1e-9, m.passed_cycles(), ff.deflection_m(),
                    ff.deflection_velocity_mps(), ff.body_accel_mps2(), ff.damping_command_nspm(),
                    ff.vehicle_speed_mps());
      out += line;
    };
    for (const auto& [id, f] : faults) {
      for (const auto& m : f.memory()) print_record(printable(id), m);
    }
    // The supervisor's own memory (what its vehicle-level checks confirmed:
    // a worn damper, an accelerometer), its codes by the corner's place
    // (1xx the front left, ...; docs/diagnosis.md).
    if (health) {
      for (const auto& m : health->memory()) print_record("(sup)", m);
    }
    if (!stored) out += "  empty\n";
    return out;
  }
};

// Sends one clear request and prints every answer; the exit code.
int clear_memories(suspension::dds::Participant& participant, const suspension::dds::TopicTiming& timing,
                   std::uint32_t code, const std::string& target, double timeout_s, bool json) {
  namespace sd = suspension::dds;
  // Who should answer: the corners whose fault topic is there, and the
  // supervisor if its state is (both transient local, so known at once).
  std::mutex mutex;
  std::set<std::string> expected;
  sd::ReaderEvents<CornerFault> fe;
  fe.on_refused = suspension::node::refusal_log("suspension-monitor");
  fe.on_data = [&](const CornerFault& f, const sd::SampleMeta&) {
    std::lock_guard lock(mutex);
    const std::string id = f.corner_id().to_string();
    if (target.empty() || target == id) expected.insert(id);
  };
  sd::ReaderEvents<VehicleFaultState> he;
  he.on_data = [&](const VehicleFaultState&, const sd::SampleMeta&) {
    std::lock_guard lock(mutex);
    if (target.empty() || target == "supervisor") expected.insert("supervisor");
  };
  std::map<std::string, FaultClearReply> replies;
  std::uint64_t request_id = 0;
  sd::ReaderEvents<FaultClearReply> re;
  re.on_data = [&](const FaultClearReply& r, const sd::SampleMeta&) {
    std::lock_guard lock(mutex);
    if (r.request_id() == request_id && request_id != 0) replies[r.responder().to_string()] = r;
  };
  sd::TopicReader<CornerFault> faults(participant, sd::Topic<CornerFault>::name, sd::Topic<CornerFault>::qos(timing),
                                      fe, "*");
  sd::TopicReader<VehicleFaultState> health(participant, sd::Topic<VehicleFaultState>::name,
                                            sd::Topic<VehicleFaultState>::qos(timing), he);
  sd::TopicReader<FaultClearReply> reply_reader(participant, sd::Topic<FaultClearReply>::name,
                                                sd::Topic<FaultClearReply>::qos(timing), re);
  sd::TopicWriter<FaultClearRequest> requests(participant, sd::Topic<FaultClearRequest>::name,
                                              sd::Topic<FaultClearRequest>::qos(timing));
  const auto give_up = Clock::now() + std::chrono::duration<double>(timeout_s);
  // Discovery: every expected service's request reader and reply writer
  // matched, and no new service for a while: they are found one by one,
  // and the test's restarted corner was missed with a 0.2 s wait past the
  // first match.
  constexpr auto kQuiet = std::chrono::milliseconds(700);
  std::size_t known = 0;
  auto last_new = Clock::now();
  auto ready = [&] {
    std::lock_guard lock(mutex);
    const auto n = static_cast<int>(expected.size());
    if (expected.size() != known) {
      known = expected.size();
      last_new = Clock::now();
    }
    return n > 0 && requests.matched_readers() >= n && reply_reader.matched_writers() >= n &&
           Clock::now() - last_new >= kQuiet;
  };
  while (!ready() && Clock::now() < give_up && !node::stop_requested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::set<std::string> asked;
  {
    std::lock_guard lock(mutex);
    asked = expected;
    request_id = static_cast<std::uint64_t>(std::chrono::system_clock::now().time_since_epoch().count()) ^
                 (static_cast<std::uint64_t>(::getpid()) << 48);
    if (request_id == 0) request_id = 1;
  }
  if (asked.empty()) {
    std::fprintf(stderr, "suspension-monitor: no service%s%s found within %.1f s to clear\n",
                 target.empty() ? "" : " named ", target.c_str(), timeout_s);
    return 3;
  }
  FaultClearRequest request;
  request.request_id(request_id);
  char host[64] = "?";
  ::gethostname(host, sizeof host - 1);
  request.requester("suspension-monitor@" + std::string(host).substr(0, 30) + ":" + std::to_string(::getpid()));
  request.target(target);
  request.code(code);
  if (!requests.write(request)) {
    std::fprintf(stderr, "suspension-monitor: the clear request could not be written\n");
    return 1;
  }
  const auto answers_by = Clock::now() + std::chrono::duration<double>(timeout_s);
  auto all_answered = [&] {
    std::lock_guard lock(mutex);
    for (const auto& id : asked) {
      if (!replies.count(id)) return false;
    }
    return true;
  };
  while (!all_answered() && Clock::now() < answers_by && !node::stop_requested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::lock_guard lock(mutex);
  bool cleared = false;
  for (const auto& id : asked) {
    const auto it = replies.find(id);
    if (it == replies.end()) {
      if (json) {
        print_json({{"event", "fault_clear_reply"}, {"responder", id}, {"answered", false}});
      } else {
        std::printf("%-10s no answer within %.1f s\n", printable(id).c_str(), timeout_s);
      }
      continue;
    }
    const auto& r = it->second;
    cleared |= r.cleared();
    Json codes = Json::array();
    std::string text;
    for (const auto c : r.cleared_codes()) {
      codes.push_back(c);
      text += (text.empty() ? "" : ", ") + std::to_string(c);
    }
    if (json) {
      print_json({{"event", "fault_clear_reply"},
                  {"responder", id},
                  {"answered", true},
                  {"cleared", r.cleared()},
                  {"cleared_codes", codes},
                  {"reason", r.reason().to_string()}});
    } else if (r.cleared()) {
      std::printf("%-10s cleared %s\n", printable(id).c_str(), text.c_str());
    } else {
      std::printf("%-10s nothing cleared: %s\n", printable(id).c_str(), printable(r.reason().to_string()).c_str());
    }
  }
  if (replies.size() < asked.size()) return replies.empty() ? 3 : (cleared ? 0 : 3);
  if (cleared || code == 0) return 0;
  return 4;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace suspension;
  node::install_crash_report("suspension-monitor");
  bool once = false, json = false;
  double timeout_s = 3;
  std::optional<std::uint32_t> clear;
  std::string target;
  node::CommonOptions common;
  CLI::App app;
  node::describe(app, "suspension-monitor",
                 "Joins a running vehicle and shows its suspension's health, each corner's status and estimates, "
                 "the active faults and the fault memories (ISO 14229-1 status bits, freeze frames), refreshing; "
                 "or clears fault memories. The corners come from the topics.",
                 {node::kExitOk, node::kExitFailed, node::kExitUsage, node::kExitNoVehicle, node::kExitNothingCleared});
  node::add_common_options(app, common, /*config_required=*/false, /*service=*/false);
  app.add_flag("--once", once, "print the current state and exit (3 if there is no vehicle or it is stale)");
  app.add_flag("--json", json, "one JSON object per line and event instead of the refreshing view");
  app.add_option("--timeout", timeout_s, "how long to look for the vehicle, or wait for answers, s")
      ->type_name("S")
      ->check(node::positive_seconds());
  // --clear with a code or without (every code): a text checked here, so
  // that "no value" is not a value.
  std::string clear_text;
  auto* clear_option =
      app.add_option("--clear", clear_text, "clear CODE, or without it every code, in the fault memories")
          ->expected(0, 1)
          ->default_str("")
          ->type_name("[CODE]")
          ->check(CLI::Validator(
              [](std::string& code) {
                const bool number = !code.empty() && code.size() <= 10 &&
                                    code.find_first_not_of("0123456789") == std::string::npos &&
                                    std::stoull(code) >= 1 && std::stoull(code) <= 0xFFFFFFFFull;
                return code.empty() || number ? std::string() : "a DTC code is a positive number, got '" + code + "'";
              },
              "CODE"));
  app.add_option("--target", target, "only this service: a corner id or 'supervisor' (default: every service)")
      ->type_name("ID")
      ->needs(clear_option);
  node::parse_or_exit(app, argc, argv);
  if (clear_option->count() > 0) {
    clear = clear_text.empty() ? 0u : static_cast<std::uint32_t>(std::stoull(clear_text));
  }
  log::init("monitor", "", *log::parse_level(common.log_level));
  // The corners come from the topics; the configuration gives only the
  // participant (profile, domain) and the topics' timing. Without one,
  // the schema's defaults (those of the shipped vehicles).
  if (common.config.empty() && !common.sets.empty()) {
    std::fprintf(stderr, "suspension-monitor: --set needs --config (run with --help for the options)\n");
    return node::kExitUsage;
  }
  const auto vehicle =
      common.config.empty() ? std::optional<config::VehicleConfig>(config::VehicleConfig{}) : node::load_config(common);
  if (!vehicle) return 2;
  node::install_stop_handlers();
  try {
    const auto options = node::participant_options(common, *vehicle, "suspension-monitor", "monitor");
    suspension::dds::Participant participant(options);
    // Best-effort readers match lockstep (lossless) and real-time writers alike.
    const auto timing = node::topic_timing(*vehicle, node::Clock::kRealtime);
    if (clear) return clear_memories(participant, timing, *clear, target, timeout_s, json);
    View view;
    view.json = json && !once;
    view.corner_deadline = std::chrono::duration_cast<Clock::duration>(
        suspension::dds::Topic<CornerState>::qos(node::topic_timing(*vehicle, node::Clock::kRealtime))
            .deadline.value());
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
      view.health_heard = Clock::now();
      if (view.json) view.print_json_health(s);
    };
    suspension::dds::ReaderEvents<CornerFault> fe;
    fe.on_refused = node::refusal_log("suspension-monitor");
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
    se.on_refused = node::refusal_log("suspension-monitor");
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
      view.state_heard[id] = Clock::now();
    };
    suspension::dds::TopicReader<VehicleFaultState> health(participant, suspension::dds::Topic<VehicleFaultState>::name,
                                                           suspension::dds::Topic<VehicleFaultState>::qos(timing), he);
    suspension::dds::TopicReader<CornerFault> faults(participant, suspension::dds::Topic<CornerFault>::name,
                                                     suspension::dds::Topic<CornerFault>::qos(timing), fe, "*");
    suspension::dds::TopicReader<CornerState> states(participant, suspension::dds::Topic<CornerState>::name,
                                                     suspension::dds::Topic<CornerState>::qos(timing), se, "*");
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
      // A state of every corner the supervisor lists as alive, and the
      // fault topic (its fault memory) of every corner it lists, within the
      // timeout: they are discovered one by one, and a view printed at the
      // first supervisor sample missed a corner's memory (CI, a loaded
      // machine). A lost corner may have no process to publish either: its
      // fault topic is waited for only until no new fault writer has been
      // matched for kQuiet.
      constexpr auto kQuiet = std::chrono::milliseconds(700);
      int fault_writers = faults.matched_writers();
      auto fault_writers_changed = Clock::now();
      auto complete = [&] {
        const int matched = faults.matched_writers();
        if (matched != fault_writers) {
          fault_writers = matched;
          fault_writers_changed = Clock::now();
        }
        std::lock_guard lock(view.mutex);
        if (!view.health) return false;
        bool every_fault_topic = true;
        for (const auto& c : view.health->corners()) {
          const std::string id = c.corner_id().to_string();
          if (c.alive() && !view.states.count(id)) return false;
          every_fault_topic = every_fault_topic && view.faults.count(id) > 0;
        }
        return every_fault_topic ||
               (static_cast<int>(view.faults.size()) >= matched && Clock::now() - fault_writers_changed >= kQuiet);
      };
      const auto states_by = Clock::now() + std::chrono::duration<double>(timeout_s);
      while (!complete() && Clock::now() < states_by) std::this_thread::sleep_for(std::chrono::milliseconds(20));
      std::lock_guard lock(view.mutex);
      if (json) {
        if (view.health) view.print_json_health(*view.health);
        for (const auto& [id, f] : view.faults) view.print_json_fault(f);
        view.print_json_states();
        const bool stale = view.vehicle_stale(Clock::now());
        print_json({{"event", "vehicle"},
                    {"level", stale ? "STALE" : level_name(view.health->health())},
                    {"stale", stale},
                    {"why", stale ? view.why_stale(Clock::now()) : ""}});
      } else {
        std::printf("%s", view.text().c_str());
      }
      std::fflush(stdout);
      // Stale: the supervisor not heard, or no corner within its deadline
      // (a vehicle that stopped; its supervisor says its corners LOST).
      if (view.vehicle_stale(Clock::now())) {
        std::fprintf(stderr, "suspension-monitor: the vehicle is stale: %s\n", view.why_stale(Clock::now()).c_str());
        return 3;
      }
      return 0;
    }
    auto last_states = Clock::now();
    // Found is not yet heard from every side: the first word is when the
    // vehicle is there (then each change).
    bool was_stale = true;
    while (!node::stop_requested()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
      std::lock_guard lock(view.mutex);
      if (json) {
        if (Clock::now() - last_states > std::chrono::seconds(1)) {
          view.print_json_states();
          last_states = Clock::now();
        }
        // A vehicle going stale sends nothing: say so when it does, and
        // when it is back.
        const bool stale = view.vehicle_stale(Clock::now());
        if (stale != was_stale) {
          print_json({{"event", "vehicle"},
                      {"level", stale         ? "STALE"
                                : view.health ? level_name(view.health->health())
                                              : "OK"},
                      {"stale", stale},
                      {"why", stale ? view.why_stale(Clock::now()) : ""}});
          was_stale = stale;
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
