// The distributed system as separate processes over real Fast DDS, inside
// the private namespace (tools/netns-run): suspension-supervisor, one
// suspension-corner per corner and suspension-sim --dds as the vehicle.
// This process joins as a monitor (and, for bad input, as a rogue
// publisher).
//   distributed_test --bin DIR --deploy DIR --out DIR [gtest flags]
// (DIR of the build tree holding services/ and tools/.)

#include "dds/participant.h"
#include "dds/topics.h"
#include "diagnosis/fault_state.h"
#include "process.h"
#include "same_run.h"
#include "sim/report_json.h"
#include "sim/simulation.h"
#include "vehicle_processes.h"

#include "config/scenario_config.h"
#include "config/vehicle_config.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace suspension::test {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

// When the first log line containing `needle` was written, in ms after
// `since` (spdlog's local-time stamp, "YYYY-MM-DDTHH:MM:SS.mmm", to the ms).
std::optional<double> log_delay_ms(const std::string& log, const std::string& needle,
                                   std::chrono::system_clock::time_point since) {
  const auto at = log.find(needle);
  if (at == std::string::npos) return std::nullopt;
  const auto line_start = log.rfind('\n', at);
  const std::string stamp = log.substr(line_start == std::string::npos ? 0 : line_start + 1, 23);
  std::tm tm{};
  std::istringstream in(stamp);
  in >> std::get_time(&tm, "%Y-%m-%dT%H:%M:%S");
  int ms = 0;
  char dot = 0;
  in >> dot >> ms;
  if (in.fail() || dot != '.') return std::nullopt;
  tm.tm_isdst = -1;
  const auto written = std::chrono::system_clock::from_time_t(std::mktime(&tm)) + std::chrono::milliseconds(ms);
  return std::chrono::duration<double, std::milli>(written - since).count();
}

// The threads of a running child, for a test that finds it silent (gdb,
// where installed; written to `path` too).
std::string stacks_of(ChildProcess& child, const std::string& path) {
  if (!child.alive() || !std::filesystem::exists("/usr/bin/gdb")) return "(no gdb, or not running)\n";
  ChildProcess gdb({"/usr/bin/gdb", "-p", std::to_string(child.pid()), "-batch", "-ex", "thread apply all bt"}, path);
  gdb.wait();
  return read_file(path);
}

// This process on the bus: what an engineer's monitor sees.
struct Monitor {
  std::mutex mutex;
  std::optional<VehicleFaultState> health;
  std::map<std::string, CornerState> states;
  std::map<std::string, Clock::time_point> state_at;
  std::map<std::string, CornerFault> faults;
  std::map<std::string, std::set<std::string>> faults_ever;  // every fault type a corner has reported
  // Every corner a VehicleFaultState said was not alive or LOST, with the
  // vehicle time of the newest CornerState heard then (a stopped vehicle's
  // corners are lost after its last sample).
  std::set<std::pair<std::string, double>> ever_lost;
  double newest_state_s = 0;

  dds::TopicTiming timing{};
  dds::Participant participant{dds::ParticipantOptions{.name = "distributed_test"}};
  dds::TopicReader<VehicleFaultState> health_reader{participant, dds::Topic<VehicleFaultState>::name,
                                                    dds::Topic<VehicleFaultState>::qos(timing), health_events()};
  dds::TopicReader<CornerState> state_reader{participant, dds::Topic<CornerState>::name,
                                             dds::Topic<CornerState>::qos(timing), state_events(), "*"};
  dds::TopicReader<CornerFault> fault_reader{participant, dds::Topic<CornerFault>::name,
                                             dds::Topic<CornerFault>::qos(timing), fault_events(), "*"};

  dds::ReaderEvents<VehicleFaultState> health_events() {
    dds::ReaderEvents<VehicleFaultState> e;
    e.on_data = [this](const VehicleFaultState& s, const dds::SampleMeta&) {
      std::lock_guard lock(mutex);
      health = s;
      for (const auto& c : s.corners()) {
        if (!c.alive() || c.health() == HEALTH_LOST) ever_lost.emplace(c.corner_id().to_string(), newest_state_s);
      }
    };
    return e;
  }
  dds::ReaderEvents<CornerState> state_events() {
    dds::ReaderEvents<CornerState> e;
    e.on_data = [this](const CornerState& s, const dds::SampleMeta&) {
      std::lock_guard lock(mutex);
      states[s.corner_id().to_string()] = s;
      state_at[s.corner_id().to_string()] = Clock::now();
      newest_state_s = std::max(newest_state_s, 1e-9 * static_cast<double>(s.sample_time_ns()));
    };
    return e;
  }
  dds::ReaderEvents<CornerFault> fault_events() {
    dds::ReaderEvents<CornerFault> e;
    e.on_data = [this](const CornerFault& f, const dds::SampleMeta&) {
      std::lock_guard lock(mutex);
      faults[f.corner_id().to_string()] = f;
      for (const auto& a : f.faults()) faults_ever[f.corner_id().to_string()].insert(a.fault_name().to_string());
    };
    return e;
  }

  // The status of a corner in the latest VehicleFaultState.
  std::optional<CornerStatus> status(const std::string& id) {
    std::lock_guard lock(mutex);
    if (!health) return std::nullopt;
    for (const auto& c : health->corners()) {
      if (c.corner_id() == id) return c;
    }
    return std::nullopt;
  }
  std::optional<Health> vehicle_health() {
    std::lock_guard lock(mutex);
    if (!health) return std::nullopt;
    return health->health();
  }
  std::optional<CornerState> state(const std::string& id) {
    std::lock_guard lock(mutex);
    const auto it = states.find(id);
    if (it == states.end()) return std::nullopt;
    return it->second;
  }
  bool all_alive() {
    for (const auto& c : kCorners) {
      const auto s = status(c);
      if (!s || !s->alive()) return false;
    }
    return true;
  }
};

config::VehicleConfig load_vehicle() {
  auto loaded = config::load_vehicle_config(config_path());
  EXPECT_TRUE(loaded.ok());
  return loaded.value;
}

// ---------------------------------------------------------------------------

TEST(Distributed, LockstepRunReproducesTheInProcessRun) {
  const std::string dir = out_dir("lockstep");
  const std::string scenario_path = g_deploy + "/scenarios/distributed_check.pb.txt";
  Services services(dir, "lockstep");
  services.start_all();
  ChildProcess sim({sim_bin(), "--config", config_path(), "--scenario", scenario_path, "--dds", "--clock", "lockstep",
                    "--report", dir + "/dds.json", "--quiet"},
                   dir + "/sim.log");
  ASSERT_EQ(sim.wait(), 0) << read_file(dir + "/sim.log");
  EXPECT_TRUE(services.stop()) << "a service did not shut down cleanly";

  report::RunReport dds_report;
  sim::read_json(dir + "/dds.json", dds_report);
  const report::RunReport local = in_process_run(scenario_path);
  expect_same_run(dds_report, local);
  std::printf(
      "lockstep over DDS: %llu samples in %.2f s wall (%.2fx real time), comfort %.6f = %.6f, "
      "fault detected at %.3f s both ways\n",
      static_cast<unsigned long long>(dds_report.samples()), dds_report.wall_time_s(), dds_report.real_time_factor(),
      dds_report.vehicle().comfort(), local.vehicle().comfort(), dds_report.faults(0).detected_at_s());
}

// The bus under loss (issue 22): the ctest entries run these with
// SUSPENSION_LOSS_PERCENT set, and tools/netns-run drops that share of
// every UDP datagram on the namespace's loopback at random (nftables), the
// discovery's among them. How many it dropped is read back from its counter.
std::uint64_t datagrams_dropped() {
  const std::string path = std::filesystem::temp_directory_path() / ("nft_" + std::to_string(::getpid()) + ".txt");
  ChildProcess nft({"/usr/sbin/nft", "list", "table", "inet", "suspension_loss"}, path);
  nft.wait();
  const std::string text = read_file(path);
  std::filesystem::remove(path);
  const auto at = text.find("counter packets ");
  return at == std::string::npos ? 0 : std::stoull(text.substr(at + 16));
}

int loss_percent() {
  const char* loss = std::getenv("SUSPENSION_LOSS_PERCENT");
  return loss == nullptr ? 0 : std::atoi(loss);
}

// Lockstep: every lost sample, command, state and acknowledgement is
// repaired (reliable streams, a 2 ms heartbeat: qos.cpp), and the run
// equals the in-process one to the last bit. ctest runs it at 5 %
// (Distributed.LockstepUnder5PercentLoss); other shares by hand
// (docs/robustness.md, "Loss"), as
//   SUSPENSION_LOSS_PERCENT=20 tools/netns-run build/default/tests/integration/distributed_test
//     --bin build/default --deploy deploy --out /tmp/loss
//     --gtest_filter=Distributed.LockstepUnderLossReproducesTheInProcessRun
TEST(Distributed, LockstepUnderLossReproducesTheInProcessRun) {
  const int loss = loss_percent();
  ASSERT_GT(loss, 0) << "run by its ctest entries, which set SUSPENSION_LOSS_PERCENT";
  const std::string dir = out_dir("lockstep_loss_" + std::to_string(loss));
  const std::string scenario_path = g_deploy + "/scenarios/distributed_check.pb.txt";
  Services services(dir, "lockstep");
  services.start_all();
  ChildProcess sim({sim_bin(), "--config", config_path(), "--scenario", scenario_path, "--dds", "--clock", "lockstep",
                    "--report", dir + "/dds.json", "--quiet"},
                   dir + "/sim.log");
  const auto code = sim.wait_for(240s);
  ASSERT_TRUE(code.has_value()) << "the lockstep run did not finish in 240 s at " << loss << " % loss";
  ASSERT_EQ(*code, 0) << read_file(dir + "/sim.log");
  EXPECT_TRUE(services.stop()) << "a service did not shut down cleanly";
  const std::uint64_t dropped = datagrams_dropped();
  EXPECT_GT(dropped, 1000u) << "the loss was not applied";
  report::RunReport dds_report;
  sim::read_json(dir + "/dds.json", dds_report);
  expect_same_run(dds_report, in_process_run(scenario_path));
  std::printf(
      "lockstep at %d %% loss: %llu datagrams dropped, %llu samples in %.2f s wall (%.2fx real time), equal "
      "to the in-process run\n",
      loss, static_cast<unsigned long long>(dropped), static_cast<unsigned long long>(dds_report.samples()),
      dds_report.wall_time_s(), dds_report.real_time_factor());
}

// Real time: a lost sample is lost (best effort), but no healthy corner is
// declared lost, and the vehicle keeps controlling.
TEST(Distributed, RealTimeUnderLossDeclaresNoHealthyCornerLost) {
  const int loss = loss_percent();
  ASSERT_GT(loss, 0) << "run by its ctest entry, which sets SUSPENSION_LOSS_PERCENT";
  const std::string dir = out_dir("realtime_loss_" + std::to_string(loss));
  Monitor monitor;
  Services services(dir, "realtime");
  services.start_all();
  ChildProcess sim({sim_bin(), "--config", config_path(), "--scenario", g_deploy + "/scenarios/iso_c_20mps.pb.txt",
                    "--duration", "12", "--dds", "--clock", "realtime", "--report", dir + "/rt.json", "--quiet"},
                   dir + "/sim.log");
  // Healthy: every corner running and heard, by this monitor and by the
  // supervisor. (Under loss the matching at the start takes longer than
  // the supervisor's corner timeout: a corner not yet heard is counted
  // lost then; docs/robustness.md, "Open".) The supervisor calls a corner
  // it has not heard yet alive until its corner timeout from the first
  // tick, so only a health said after that timeout tells.
  const double heard_by_s = load_vehicle().supervisor().corner_timeout_s() + 0.05;
  ASSERT_TRUE(wait_until(
      [&] {
        std::lock_guard lock(monitor.mutex);
        if (monitor.states.size() < kCorners.size() || !monitor.health) return false;
        if (1e-9 * static_cast<double>(monitor.health->sample_time_ns()) < heard_by_s) return false;
        for (const auto& c : monitor.health->corners()) {
          if (!c.alive()) return false;
        }
        return true;
      },
      20s))
      << read_file(dir + "/sim.log");
  // From here to the end of the drive, nothing may be said lost.
  double healthy_from_s = 0;
  {
    std::lock_guard lock(monitor.mutex);
    monitor.ever_lost.clear();
    healthy_from_s = monitor.newest_state_s;
  }
  const auto code = sim.wait_for(60s);
  ASSERT_TRUE(code.has_value());
  ASSERT_EQ(*code, 0) << read_file(dir + "/sim.log");
  int lost_during_drive = 0;
  {
    // During the drive: what is said after its last half second is the
    // vehicle stopping, its corners rightly lost.
    std::lock_guard lock(monitor.mutex);
    for (const auto& [c, at_s] : monitor.ever_lost) {
      if (at_s >= 11.5 || at_s <= healthy_from_s) continue;
      ++lost_during_drive;
      ADD_FAILURE() << "corner " << c << " was declared lost at " << at_s << " s at " << loss << " %";
    }
  }
  EXPECT_TRUE(services.stop()) << "a service did not shut down cleanly";
  report::RunReport r;
  sim::read_json(dir + "/rt.json", r);
  const auto& l = r.loop();
  const double answered = static_cast<double>(l.commands() + l.late_commands()) / static_cast<double>(l.samples());
  // Each sample and each command crosses the wire once: about
  // (1 - loss)^2 of the samples are answered, from when the corner's
  // command writer has matched the vehicle's reader. Before that (discovery
  // runs each way on its own, and under loss its repair waits for Fast
  // DDS's builtin heartbeat) a corner is unanswered: that start is
  // reported, and bounded, on its own.
  ASSERT_EQ(l.corners_size(), static_cast<int>(kCorners.size()));
  std::uint64_t after_first = 0, answered_after_first = 0;
  std::string starts;
  for (const auto& c : l.corners()) {
    ASSERT_LT(c.samples_before_first_answer(), c.samples()) << "corner " << c.corner_id() << " never answered";
    after_first += c.samples() - c.samples_before_first_answer();
    answered_after_first += c.answered();
    char at[32];
    std::snprintf(at, sizeof at, " %.3f s", c.first_answer_s());
    starts += " " + c.corner_id() + at;
    EXPECT_LT(c.first_answer_s(), 6.0) << "corner " << c.corner_id() << " first answered half way through the drive";
  }
  // The latency to the vehicle thread's take counts every answered command,
  // late ones too (all but any answering a sample more than 256 back).
  EXPECT_GE(l.taken_latency_commands(), answered_after_first - answered_after_first / 1000);
  EXPECT_LE(l.taken_latency_commands(), answered_after_first);
  EXPECT_GE(l.taken_latency_p99_us(), l.latency_p50_us());
  const double answered_once_matched = static_cast<double>(answered_after_first) / static_cast<double>(after_first);
  EXPECT_GT(answered_once_matched, 0.9 * (1 - loss / 100.0) * (1 - loss / 100.0)) << answered_once_matched;
  EXPECT_EQ(r.false_alarms_size(), 0) << "first: " << r.false_alarms(0).corner() << " " << r.false_alarms(0).type();
  std::printf(
      "real time at %d %% loss: %llu datagrams dropped, %.1f %% of the samples answered (%.1f %% within the "
      "period, %.1f %% once each corner's first command came; first commands at:%s), every corner heard by the "
      "supervisor from %.3f s, %d corners declared lost during the drive after that; latency p50/p99 %.0f/%.0f us, "
      "to the take %.0f/%.0f us\n",
      loss, static_cast<unsigned long long>(datagrams_dropped()), 100 * answered, 100 * l.within_period_share(),
      100 * answered_once_matched, starts.c_str(), healthy_from_s, lost_during_drive, l.latency_p50_us(),
      l.latency_p99_us(), l.taken_latency_p50_us(), l.taken_latency_p99_us());
}

// A corner that stops answering in lockstep: the vehicle gives the run up
// after three samples unanswered in a row, naming the corner, instead of
// waiting the lockstep timeout on every sample for ever (a CI run hung so
// for its test's whole 300 s).
TEST(Distributed, LockstepGivesUpNamingACornerThatStoppedAnswering) {
  const std::string dir = out_dir("lockstep_lost_corner");
  Services services(dir, "lockstep");
  services.start_all();
  ChildProcess sim(
      {sim_bin(), "--config", config_path(), "--scenario", g_deploy + "/scenarios/iso_c_20mps.pb.txt", "--dds",
       "--clock", "lockstep", "--lockstep-timeout-ms", "300", "--report", dir + "/dds.json", "--quiet"},
      dir + "/sim.log");
  ASSERT_TRUE(wait_until([&] { return read_file(dir + "/sim.log").find("found") != std::string::npos; }, 40s))
      << read_file(dir + "/sim.log");
  std::this_thread::sleep_for(500ms);
  services.corner("RL").kill(SIGKILL);
  services.corner("RL").wait();
  const auto killed_at = Clock::now();
  const auto code = sim.wait_for(30s);
  ASSERT_TRUE(code.has_value()) << "the vehicle still waits for RL 30 s after it was killed:\n"
                                << read_file(dir + "/sim.log");
  EXPECT_EQ(*code, 1) << read_file(dir + "/sim.log");
  // Three timeouts of 0.3 s, and the time the others take to answer.
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - killed_at).count(), 10.0);
  const std::string log = read_file(dir + "/sim.log");
  EXPECT_NE(log.find("3 samples in a row not answered within 300 ms each"), std::string::npos) << log;
  EXPECT_NE(log.find("by corner RL"), std::string::npos) << log;
  EXPECT_EQ(log.find("corner FL"), std::string::npos) << log;
}

// A restart keeps what was learned (issue 21): the supervisor and the RR
// corner are killed (SIGKILL) in a real-time run while RR's worn damper is
// confirmed, and started again. Each restores its references from its
// snapshot within a second of its start (the log says so), and the
// restarted supervisor confirms the fault again, as sensitive as before (a
// first start would learn the worn damper as the reference); the fault
// memory holds the one record, nothing else is said.
TEST(Distributed, KilledSupervisorAndCornerComeBackWithWhatTheyLearned) {
  const std::string dir = out_dir("restart_references");
  const std::vector<std::string> sets{"diagnosis.learn_period_s=8"};
  const std::string scenario_path = dir + "/worn_damper.pb.txt";
  {
    std::ofstream f(scenario_path);
    // The onset once the corners' parity has learned too (8 s of excited,
    // fault-free samples: about 11 s here).
    f << "name: \"worn_damper\" duration_s: 26 seed: 5 speed_mps: 20 road { random { road_class: C } }\n"
         "fault { corner: \"RR\" type: DAMPING_CHANGE start_s: 14 magnitude: 0.7 }\n";
  }
  Monitor monitor;
  Services services(dir, "realtime", dir, sets);
  services.start_all();
  std::vector<std::string> argv{sim_bin(), "--config", config_path(), "--scenario",     scenario_path, "--dds",
                                "--clock", "realtime", "--report",    dir + "/rt.json", "--quiet"};
  for (const auto& set : sets) argv.insert(argv.end(), {"--set", set});
  ChildProcess sim(argv, dir + "/sim.log");
  // Vehicle time of the confirmation of RR's worn damper in the given
  // operation cycle of the supervisor, if it is.
  std::optional<double> confirmed_s;
  auto worn_at_rr = [&](std::uint32_t cycle) {
    std::lock_guard lock(monitor.mutex);
    if (!monitor.health || monitor.health->operation_cycle() != cycle) return false;
    for (const auto& f : monitor.health->faults()) {
      if (f.corner_id().to_string() == "RR" && f.fault_type() == config::DAMPING_CHANGE &&
          (f.status() == FAULT_CONFIRMED || f.status() == FAULT_LATCHED)) {
        confirmed_s = 1e-9 * static_cast<double>(f.confirmed_ns());
        return true;
      }
    }
    return false;
  };
  ASSERT_TRUE(wait_until([&] { return worn_at_rr(1); }, 40s))
      << "RR's worn damper never confirmed: " << services.log("supervisor");
  const double first_confirmed_s = *confirmed_s;
  // The memory file is written within about 20 ms of a change
  // (docs/diagnosis.md); a kill before that loses the record, as a power
  // cut would.
  std::this_thread::sleep_for(500ms);

  services.supervisor().kill(SIGKILL);
  services.supervisor().wait();
  services.corner("RR").kill(SIGKILL);
  services.corner("RR").wait();
  const auto wall_restarted = std::chrono::system_clock::now();
  const auto restarted = Clock::now();
  services.start_supervisor();
  services.start_corner("RR");
  std::optional<double> supervisor_ms, corner_ms;
  ASSERT_TRUE(wait_until(
      [&] {
        supervisor_ms = log_delay_ms(services.log("supervisor"), "force balance references restored", wall_restarted);
        corner_ms = log_delay_ms(services.log("corner_RR"), "diagnosis references restored", wall_restarted);
        return supervisor_ms && corner_ms;
      },
      5s))
      << services.log("supervisor") << services.log("corner_RR");
  EXPECT_LE(*supervisor_ms, 1000.0);
  EXPECT_LE(*corner_ms, 1000.0);
  EXPECT_NE(services.log("supervisor").find("accelerometer check references restored"), std::string::npos);
  // The restarted supervisor finds it again: its second operation cycle.
  ASSERT_TRUE(wait_until([&] { return worn_at_rr(2); }, 20s))
      << "the restarted supervisor did not confirm RR's worn damper again:\n"
      << services.log("supervisor");
  const double reconfirmed_after_s = std::chrono::duration<double>(Clock::now() - restarted).count();
  const double reconfirmed_s = *confirmed_s;
  ASSERT_EQ(sim.wait(), 0) << read_file(dir + "/sim.log");
  {
    std::lock_guard lock(monitor.mutex);
    ASSERT_TRUE(monitor.health.has_value());
    constexpr std::uint32_t kRrWorn = 4 * 100 + config::DAMPING_CHANGE;
    std::size_t records = 0;
    for (const auto& m : monitor.health->memory()) {
      ++records;
      if (m.code() != kRrWorn) continue;
      EXPECT_TRUE(m.status() & 0x08) << "confirmedDTC kept; status 0x" << std::hex << int{m.status()};
      EXPECT_EQ(m.first_cycle(), 1u);
      EXPECT_EQ(m.occurrences(), 1u) << "it never passed in between";
    }
    EXPECT_GE(records, 1u);
  }
  EXPECT_TRUE(services.stop()) << "a service did not shut down cleanly";
  report::RunReport r;
  sim::read_json(dir + "/rt.json", r);
  for (const auto& a : r.false_alarms()) ADD_FAILURE() << a.corner() << " " << a.type() << " at " << a.at_s();
  std::printf(
      "worn damper at RR from 14 s: confirmed at %.2f s; SIGKILL and restart: references back %.0f ms (supervisor) "
      "and %.0f ms (corner) after the start, the fault confirmed again at %.2f s (%.1f s of wall clock after the "
      "restart)\n",
      first_confirmed_s, *supervisor_ms, *corner_ms, reconfirmed_s, reconfirmed_after_s);
}

// The force balance over DDS: the supervisor models each valve from the
// corners' DamperCommand as the in-process run does from their commands; a
// worn damper at FR (learning shortened to 8 s) is found and isolated at
// the same sample both ways.
TEST(Distributed, ForceBalanceOverDdsIsolatesAWornDamperAsInProcess) {
  const std::string dir = out_dir("force_balance");
  const std::vector<std::string> sets{"diagnosis.learn_period_s=8"};
  const std::string scenario_path = dir + "/worn_damper.pb.txt";
  {
    std::ofstream f(scenario_path);
    f << "name: \"worn_damper\" duration_s: 24 seed: 5 speed_mps: 20 road { random { road_class: C } }\n"
         "fault { corner: \"FR\" type: DAMPING_CHANGE start_s: 12 magnitude: 0.7 }\n";
  }
  Services services(dir, "lockstep", "", sets);
  services.start_all();
  std::vector<std::string> argv{sim_bin(), "--config", config_path(), "--scenario",      scenario_path, "--dds",
                                "--clock", "lockstep", "--report",    dir + "/dds.json", "--quiet"};
  for (const auto& set : sets) argv.insert(argv.end(), {"--set", set});
  ChildProcess sim(argv, dir + "/sim.log");
  ASSERT_EQ(sim.wait(), 0) << read_file(dir + "/sim.log");
  // What the supervisor confirmed is the operator's to see: the worn damper
  // in its fault memory, a "(sup)" row of the monitor's text view and the
  // memory of --json's vehicle_fault_state (the demo's damper was once
  // active but missing from the memory the monitor showed). The vehicle has
  // stopped: --once says so in its exit code, and still prints the view.
  const std::string monitor_bin = g_bin + "/tools/monitor/suspension-monitor";
  ChildProcess text({monitor_bin, "--config", config_path(), "--once"}, dir + "/monitor.txt");
  ASSERT_TRUE(text.wait_for(30s).has_value());
  ChildProcess json({monitor_bin, "--config", config_path(), "--once", "--json"}, dir + "/monitor.json");
  ASSERT_TRUE(json.wait_for(30s).has_value());
  EXPECT_TRUE(services.stop()) << "a service did not shut down cleanly";
  const std::string shown = read_file(dir + "/monitor.txt");
  bool sup_row = false;
  std::istringstream text_lines(shown);
  for (std::string line; std::getline(text_lines, line);) {
    sup_row = sup_row || (line.rfind("  (sup)", 0) == 0 && line.find("DAMPING_CHANGE") != std::string::npos);
  }
  EXPECT_TRUE(sup_row) << shown;
  bool in_memory = false;
  std::istringstream json_lines(read_file(dir + "/monitor.json"));
  for (std::string line; std::getline(json_lines, line);) {
    if (line.find("\"event\":\"vehicle_fault_state\"") == std::string::npos) continue;
    const auto memory = line.find("\"memory\":[");
    in_memory = in_memory ||
                (memory != std::string::npos && line.find("\"type\":\"DAMPING_CHANGE\"", memory) != std::string::npos);
  }
  EXPECT_TRUE(in_memory) << read_file(dir + "/monitor.json");
  // One log line names it, at warning (a worn damper does not request the
  // warning indicator; a stuck sensor's line is at error, below).
  EXPECT_NE(services.log("supervisor").find("warning [supervisor] supervisor: fault 220 DAMPING_CHANGE confirmed at"),
            std::string::npos)
      << services.log("supervisor");
  report::RunReport dds_report;
  sim::read_json(dir + "/dds.json", dds_report);
  const report::RunReport local = in_process_run(scenario_path, sets);
  ASSERT_EQ(local.faults_size(), 1);
  ASSERT_EQ(dds_report.faults_size(), 1);
  EXPECT_EQ(local.faults(0).isolated_as(), "DAMPING_CHANGE");
  EXPECT_EQ(dds_report.faults(0).isolated_as(), "DAMPING_CHANGE");
  ASSERT_TRUE(local.faults(0).has_isolated_at_s());
  ASSERT_TRUE(dds_report.faults(0).has_isolated_at_s());
  expect_close(dds_report.faults(0).isolated_at_s(), local.faults(0).isolated_at_s(), "isolation time");
  EXPECT_EQ(dds_report.false_alarms_size(), 0);
  EXPECT_EQ(local.false_alarms_size(), 0);
  std::printf("worn damper at FR over DDS: isolated at %.3f s, in-process at %.3f s\n",
              dds_report.faults(0).isolated_at_s(), local.faults(0).isolated_at_s());
}

// Every service on its own "ECU": a network namespace with its own address on
// a bridge, its own /dev/shm, only the multi-ECU profiles (tools/multi-ecu).
// The lockstep result equals the single-host one (which equals in-process).
void run_on_ecus(const std::string& discovery, bool secure = false) {
  const std::string dir = out_dir("multi_ecu_" + discovery + (secure ? "_secure" : ""));
  const std::string scenario_path = g_deploy + "/scenarios/distributed_check.pb.txt";
  std::vector<std::string> argv{g_deploy + "/../tools/multi-ecu",
                                "--bin",
                                g_bin,
                                "--config",
                                config_path(),
                                "--scenario",
                                scenario_path,
                                "--discovery",
                                discovery,
                                "--out",
                                dir,
                                "--log-level",
                                "info"};
  if (secure) argv.emplace_back("--secure");
  ChildProcess ecus(argv, dir + "/multi-ecu.log");
  // The script bounds every wait of its own (the vehicle's lockstep, each
  // service's stop); past this it hangs somewhere else: stop it, and say.
  const auto code = ecus.wait_for(240s);
  if (!code) ecus.kill(SIGTERM);
  ASSERT_TRUE(code.has_value()) << "tools/multi-ecu still running after 240 s:\n"
                                << read_file(dir + "/multi-ecu.log") << read_file(dir + "/sim.log");
  ASSERT_EQ(*code, 0) << read_file(dir + "/multi-ecu.log") << read_file(dir + "/sim.log");
  if (discovery == "server") {
    // Found through the server, which ran on the supervisor's ECU.
    EXPECT_NE(read_file(dir + "/discovery_server.log").find("Server is running"), std::string::npos);
  }
  report::RunReport dds_report;
  sim::read_json(dir + "/report.json", dds_report);
  const report::RunReport local = in_process_run(scenario_path);
  expect_same_run(dds_report, local);
  std::printf("%zu ECUs (discovery: %s): %llu samples in %.2f s wall (%.2fx real time), comfort %.6f = %.6f\n",
              kCorners.size() + 2, discovery.c_str(), static_cast<unsigned long long>(dds_report.samples()),
              dds_report.wall_time_s(), dds_report.real_time_factor(), dds_report.vehicle().comfort(),
              local.vehicle().comfort());
}

TEST(Distributed, MultiEcuUnicastLockstepRunEqualsTheSingleHostRun) {
  run_on_ecus("unicast");
}

TEST(Distributed, MultiEcuDiscoveryServerLockstepRunEqualsTheSingleHostRun) {
  run_on_ecus("server");
}

// Every ECU on deploy/dds/secure-ecus.xml with tools/pki's key material
// (issue 23, docs/security.md).
TEST(Distributed, MultiEcuSecuredLockstepRunEqualsTheSingleHostRun) {
  run_on_ecus("unicast", true);
}

// ---------------------------------------------------------------------------

TEST(Distributed, KilledCornerIsLostDegradedFailsSafeAndComesBackWithItsEstimates) {
  const std::string dir = out_dir("corner_killed");
  Monitor monitor;
  Services services(dir, "realtime", dir);
  services.start_all();
  ChildProcess sim(
      {sim_bin(), "--config", config_path(), "--scenario", g_deploy + "/scenarios/iso_c_20mps.pb.txt", "--duration",
       "14", "--dds", "--clock", "realtime", "--report", dir + "/rt.json", "--trace", dir + "/trace.csv", "--quiet"},
      dir + "/sim.log");
  ASSERT_TRUE(wait_until([&] { return monitor.all_alive() && monitor.state("FL").has_value(); }, 20s))
      << "the vehicle never came up: " << read_file(dir + "/sim.log");
  std::this_thread::sleep_for(3s);  // long enough for a snapshot (every 0.5 s)
  const auto before = monitor.state("FL");
  ASSERT_TRUE(before.has_value());

  const auto killed_at = Clock::now();
  services.corner("FL").kill(SIGKILL);
  services.corner("FL").wait();
  ASSERT_TRUE(wait_until([&] { return monitor.status("FL") && !monitor.status("FL")->alive(); }, 3s))
      << "the supervisor never reported FL lost; its threads then:\n"
      << stacks_of(services.supervisor(), dir + "/supervisor_stacks.txt") << read_file(dir + "/supervisor.log");
  const double lost_after_ms = std::chrono::duration<double, std::milli>(Clock::now() - killed_at).count();
  // The per-instance deadline or, at the latest, the participant lease of
  // the profile, plus 50 ms.
  const double lease_ms = std::chrono::duration<double, std::milli>(monitor.participant.lease_duration()).count();
  EXPECT_LE(lost_after_ms, lease_ms + 50.0);
  EXPECT_EQ(monitor.vehicle_health(), HEALTH_DEGRADED);
  EXPECT_EQ(monitor.status("FL")->health(), HEALTH_LOST);
  // The others keep controlling: their states keep coming, in normal mode.
  const auto fr_before = monitor.state("FR")->counter();
  std::this_thread::sleep_for(500ms);
  EXPECT_GT(monitor.state("FR")->counter(), fr_before + 10);
  EXPECT_EQ(monitor.state("FR")->controller_mode(), CONTROLLER_NORMAL);
  EXPECT_TRUE(services.corner("FR").alive());
  EXPECT_TRUE(services.supervisor().alive());
  // Each way of noticing fired on its own and says when: FL's CornerState
  // instance missed its deadline (per instance, although the reader has
  // four writers), and its participant left or ran out of lease. No other
  // corner's deadline was missed.
  const auto wall_killed = std::chrono::system_clock::now() -
                           std::chrono::duration_cast<std::chrono::system_clock::duration>(Clock::now() - killed_at);
  std::optional<double> deadline_ms, participant_ms;
  ASSERT_TRUE(wait_until(
      [&] {
        const std::string log = services.log("supervisor");
        deadline_ms = log_delay_ms(log, "corner FL: CornerState deadline missed", wall_killed);
        participant_ms = log_delay_ms(log, "corner FL: its participant left or its lease ran out", wall_killed);
        return deadline_ms && participant_ms;
      },
      std::chrono::duration_cast<std::chrono::milliseconds>(monitor.participant.lease_duration()) + 2s))
      << "a way of noticing never fired:\n"
      << services.log("supervisor");
  const auto deadline = dds::Topic<CornerState>::qos(dds::TopicTiming{}).deadline.value();
  const double deadline_period_ms = std::chrono::duration<double, std::milli>(deadline).count();
  EXPECT_LE(*deadline_ms, deadline_period_ms + 100.0);
  EXPECT_LE(*participant_ms, lease_ms + 50.0) << "the profile's participant lease plus 50 ms";
  for (const std::string c : {"FR", "RL", "RR"}) {
    EXPECT_EQ(services.log("supervisor").find("corner " + c + ": CornerState deadline missed"), std::string::npos) << c;
  }

  // Back with what it had learned.
  const auto restarted_at = Clock::now();
  services.start_corner("FL");
  ASSERT_TRUE(wait_until([&] { return monitor.status("FL") && monitor.status("FL")->alive(); }, 5s))
      << "FL never came back";
  const double back_after_ms = std::chrono::duration<double, std::milli>(Clock::now() - restarted_at).count();
  const auto after = monitor.state("FL");
  ASSERT_TRUE(after.has_value());
  EXPECT_NE(services.log("corner_FL").find("estimator restored"), std::string::npos) << services.log("corner_FL");
  const double mass_before = before->body_mass_kg().value(), mass_after = after->body_mass_kg().value();
  EXPECT_NEAR(mass_after, mass_before, 0.02 * mass_before);

  ASSERT_EQ(sim.wait(), 0) << read_file(dir + "/sim.log");
  EXPECT_TRUE(services.stop());
  // The vehicle side: FL's actuator went to its own fail-safe damping (no
  // command for longer than its timeout) while the others kept changing.
  std::ifstream trace(dir + "/trace.csv");
  std::string header, line;
  std::getline(trace, header);
  int fl_column = -1, fr_column = -1, column = 0;
  std::stringstream hs(header);
  for (std::string name; std::getline(hs, name, ','); ++column) {
    if (name == "FL_damping_nspm") fl_column = column;
    if (name == "FR_damping_nspm") fr_column = column;
  }
  ASSERT_GE(fl_column, 0);
  int run = 0, longest = 0;
  double fr_min = 1e9, fr_max = 0;
  while (std::getline(trace, line)) {
    std::stringstream ls(line);
    std::string cell;
    double fl = 0, fr = 0;
    for (int c = 0; std::getline(ls, cell, ','); ++c) {
      if (c == fl_column) fl = std::stod(cell);
      if (c == fr_column) fr = std::stod(cell);
    }
    run = std::abs(fl - 2000.0) < 1e-6 ? run + 1 : 0;
    if (run > 0) {
      fr_min = std::min(fr_min, fr);
      fr_max = std::max(fr_max, fr);
    }
    longest = std::max(longest, run);
  }
  EXPECT_GE(longest, 200) << "FL's actuator never held its fail-safe damping for 0.2 s";
  EXPECT_GT(fr_max - fr_min, 100.0) << "FR stopped controlling while FL was gone";
  std::printf(
      "FL killed: reported lost after %.0f ms (deadline missed after %.0f ms, participant gone after %.0f ms), "
      "actuator fail-safe for %d ms, back %.0f ms after restart; body mass %.1f kg before, %.1f kg restored\n",
      lost_after_ms, *deadline_ms, *participant_ms, longest, back_after_ms, mass_before, mass_after);
}

// ---------------------------------------------------------------------------

TEST(Distributed, KilledSupervisorLeavesTheCornersOnLocalControlUntilItIsBack) {
  const std::string dir = out_dir("supervisor_killed");
  Monitor monitor;
  Services services(dir, "realtime");
  services.start_all();
  ChildProcess sim({sim_bin(), "--config", config_path(), "--scenario", g_deploy + "/scenarios/iso_c_20mps.pb.txt",
                    "--duration", "10", "--dds", "--clock", "realtime", "--report", dir + "/rt.json", "--quiet"},
                   dir + "/sim.log");
  ASSERT_TRUE(wait_until([&] { return monitor.all_alive() && monitor.state("RR").has_value(); }, 20s));
  std::this_thread::sleep_for(1s);
  ASSERT_EQ(monitor.state("RR")->controller_mode(), CONTROLLER_NORMAL);

  // Vehicle time of the newest state before the kill: how long the corners
  // take is measured in the vehicle's time (a loaded machine slows the
  // simulated vehicle, not the rule), and printed in wall time too.
  const std::int64_t vehicle_at_kill_ns = monitor.state("RR")->sample_time_ns();
  const auto killed_at = Clock::now();
  services.supervisor().kill(SIGKILL);
  services.supervisor().wait();
  std::int64_t first_local_ns = 0;
  const auto all_local = [&] {
    std::int64_t latest = 0;
    for (const auto& c : kCorners) {
      const auto s = monitor.state(c);
      if (!s || s->controller_mode() != CONTROLLER_LOCAL) return false;
      latest = std::max<std::int64_t>(latest, s->sample_time_ns());
    }
    first_local_ns = latest;
    return true;
  };
  ASSERT_TRUE(wait_until(all_local, 5s)) << "the corners did not notice the supervisor was gone";
  const double noticed_ms = std::chrono::duration<double, std::milli>(Clock::now() - killed_at).count();
  const double noticed_vehicle_ms = static_cast<double>(first_local_ns - vehicle_at_kill_ns) * 1e-6;
  // Five supervisor periods (50 ms) without a demand, plus a corner state
  // period (20 ms) each side of it for the states that show it.
  EXPECT_LE(noticed_vehicle_ms, 50.0 + 2 * 20.0 + 10.0);
  for (const auto& c : kCorners) EXPECT_TRUE(services.corner(c).alive()) << c;
  const auto counter = monitor.state("FL")->counter();
  std::this_thread::sleep_for(300ms);
  EXPECT_GT(monitor.state("FL")->counter(), counter + 5) << "FL stalled without its supervisor";

  services.start_supervisor();
  const auto all_normal = [&] {
    for (const auto& c : kCorners) {
      const auto s = monitor.state(c);
      if (!s || s->controller_mode() != CONTROLLER_NORMAL) return false;
    }
    return true;
  };
  ASSERT_TRUE(wait_until(all_normal, 5s)) << "the restarted supervisor did not take over";
  ASSERT_EQ(sim.wait(), 0);
  EXPECT_TRUE(services.stop());
  report::RunReport r;
  sim::read_json(dir + "/rt.json", r);
  std::printf(
      "supervisor killed: corners on local control after %.0f ms of vehicle time (%.0f ms wall); late commands "
      "over the run %llu of %llu\n",
      noticed_vehicle_ms, noticed_ms, static_cast<unsigned long long>(r.loop().late_commands()),
      static_cast<unsigned long long>(r.loop().samples()));
}

// ---------------------------------------------------------------------------

// The t_s of the first vehicle_fault_state event in a --json stream that
// lists `fault` (a `"corner":..,"code":..,"type":..` fragment); NaN if none.
double first_listing(const std::string& stream, const std::string& fault) {
  std::istringstream lines(stream);
  for (std::string line; std::getline(lines, line);) {
    if (line.find("\"event\":\"vehicle_fault_state\"") == std::string::npos || line.find(fault) == std::string::npos) {
      continue;
    }
    const auto at = line.find("\"t_s\":");
    if (at != std::string::npos) return std::stod(line.substr(at + 6));
  }
  return std::nan("");
}

TEST(Distributed, MonitorSaysWhenNothingIsThereAndALateOneSeesTheCurrentState) {
  const std::string dir = out_dir("monitor");
  const std::string monitor_bin = g_bin + "/tools/monitor/suspension-monitor";
  ChildProcess empty({monitor_bin, "--config", config_path(), "--once", "--timeout", "1"}, dir + "/empty.log");
  EXPECT_EQ(empty.wait(), 3);
  EXPECT_NE(read_file(dir + "/empty.log").find("no suspension found on domain 0"), std::string::npos);

  // What the scenario injects, and the code the fault topics must give it:
  // (the corner's place on the vehicle + 1) * 100 + fault type.
  const std::string scenario_path = g_deploy + "/scenarios/distributed_check.pb.txt";
  const auto vehicle = load_vehicle();
  const auto scenario = config::load_scenario(scenario_path, {}, &vehicle);
  ASSERT_TRUE(scenario.ok());
  ASSERT_EQ(scenario.value.fault_size(), 1);
  const auto& injected = scenario.value.fault(0);
  int corner_index = -1;
  for (int i = 0; i < vehicle.corner_size(); ++i) {
    if (vehicle.corner(i).id() == injected.corner()) corner_index = i;
  }
  ASSERT_GE(corner_index, 0);
  const std::string type = config::FaultType_Name(injected.type());
  const std::string listed =
      "\"corner\":\"" + injected.corner() + "\",\"code\":" +
      std::to_string(diagnosis::fault_code(diagnosis::code_position(vehicle, corner_index), injected.type())) +
      ",\"type\":\"" + type + "\"";

  Services services(dir, "realtime");
  services.start_all();
  // A monitor following the vehicle from the start, one JSON object per event.
  ChildProcess follower({monitor_bin, "--config", config_path(), "--json"}, dir + "/follow.json");
  ChildProcess sim({sim_bin(), "--config", config_path(), "--scenario", scenario_path, "--dds", "--clock", "realtime",
                    "--report", dir + "/rt.json", "--quiet"},
                   dir + "/sim.log");
  // Past the fault in vehicle time, as the follower sees it (wall time is
  // not vehicle time: after a host stall the vehicle's clock moves on
  // rather than catching up, and discovery comes first).
  auto vehicle_time_s = [&] {
    std::istringstream lines(read_file(dir + "/follow.json"));
    double latest = 0;
    for (std::string line; std::getline(lines, line);) {
      const auto at = line.find("\"t_s\":");
      if (line.find("\"event\":\"corner_state\"") == std::string::npos || at == std::string::npos) continue;
      latest = std::max(latest, std::atof(line.c_str() + at + 6));
    }
    return latest;
  };
  ASSERT_TRUE(wait_until([&] { return vehicle_time_s() > injected.start_s() + 2.0; }, 60s))
      << "the vehicle never got 2 s past the fault: " << read_file(dir + "/sim.log");
  ChildProcess late({monitor_bin, "--config", config_path(), "--once", "--json"}, dir + "/late.json");
  EXPECT_EQ(late.wait(), 0);
  // Without the vehicle's configuration (issue 27): the corners come from
  // the topics, the rest from the schema's defaults.
  ChildProcess late_text({monitor_bin, "--once"}, dir + "/late.txt");
  EXPECT_EQ(late_text.wait(), 0);
  EXPECT_EQ(sim.wait(), 0);
  // The vehicle stopped, its services still run (issue 27): the supervisor
  // says every corner LOST without a sample to tick on, the follower says
  // the vehicle is STALE, and a --once now exits 3 saying why.
  auto follower_says = [&](const std::string& what) { return read_file(dir + "/follow.json").find(what); };
  EXPECT_TRUE(
      wait_until([&] { return follower_says("\"event\":\"vehicle\",\"level\":\"STALE\"") != std::string::npos; }, 5s))
      << read_file(dir + "/follow.json").substr(0, 2000);
  EXPECT_NE(follower_says("{\"id\":\"RR\",\"health\":\"LOST\",\"alive\":false"), std::string::npos);
  ChildProcess stopped({monitor_bin, "--config", config_path(), "--once"}, dir + "/stopped.txt");
  EXPECT_EQ(stopped.wait(), 3);
  const std::string stopped_text = read_file(dir + "/stopped.txt");
  EXPECT_NE(stopped_text.find("vehicle STALE      no CornerState"), std::string::npos) << stopped_text;
  EXPECT_NE(stopped_text.find("the vehicle is stale"), std::string::npos) << stopped_text;
  for (const auto& c : kCorners) {
    EXPECT_NE(stopped_text.find(c + std::string(8 - c.size(), ' ') + "LOST        STALE"), std::string::npos)
        << c << " not LOST and STALE in\n"
        << stopped_text;
  }
  EXPECT_NE(services.log("supervisor").find("error [supervisor] supervisor: vehicle FAIL_SAFE"), std::string::npos)
      << services.log("supervisor");
  follower.kill(SIGTERM);
  EXPECT_EQ(follower.wait(), 0);
  EXPECT_TRUE(services.stop());

  // The late joiner (--once --json) gets the current state at once.
  const std::string out = read_file(dir + "/late.json");
  EXPECT_NE(out.find("\"event\":\"vehicle_fault_state\""), std::string::npos) << out;
  EXPECT_NE(out.find("\"health\":\"DEGRADED\""), std::string::npos) << out;
  EXPECT_NE(out.find(listed), std::string::npos) << listed << " not in " << out;
  for (const auto& c : kCorners) EXPECT_NE(out.find("\"corner\":\"" + c + "\",\"t_s\""), std::string::npos) << c;
  // The same in the terminal view: the fault's code, corner and type, the
  // corner in fail-safe.
  const std::string text = read_file(dir + "/late.txt");
  EXPECT_NE(text.find("DEGRADED"), std::string::npos) << text;
  for (const auto& c : kCorners)
    EXPECT_NE(text.find("\n" + c + " "), std::string::npos) << c << " not listed:\n" << text;
  EXPECT_NE(text.find(std::to_string(
                diagnosis::fault_code(diagnosis::code_position(vehicle, corner_index), injected.type()))),
            std::string::npos)
      << text;
  EXPECT_NE(text.find(type), std::string::npos) << text;
  // The follower saw the vehicle healthy first, then the fault appear after
  // its injection, within the detection time the report gives.
  const std::string stream = read_file(dir + "/follow.json");
  EXPECT_NE(stream.find("\"health\":\"OK\""), std::string::npos) << "never healthy before the fault";
  report::RunReport rt;
  sim::read_json(dir + "/rt.json", rt);
  ASSERT_EQ(rt.faults_size(), 1);
  ASSERT_TRUE(rt.faults(0).has_detected_at_s());
  const double listed_at = first_listing(stream, listed);
  ASSERT_FALSE(std::isnan(listed_at)) << listed << " never in the --json stream";
  EXPECT_GE(listed_at, injected.start_s());
  EXPECT_LE(listed_at, rt.faults(0).detected_at_s() + 0.5);
  std::printf("monitor: %s %s injected at %.3f s, detected at %.3f s (report), first in the --json stream at %.3f s\n",
              injected.corner().c_str(), type.c_str(), injected.start_s(), rt.faults(0).detected_at_s(), listed_at);
}

// ---------------------------------------------------------------------------

TEST(Distributed, BadInputOnTheWireIsRefusedCountedAndBecomesAFault) {
  const std::string dir = out_dir("bad_input");
  Monitor monitor;
  Services services(dir, "realtime");
  services.start_all();
  // The rogue "vehicle": FL's samples in FL's partition, FR's in FR's, and
  // a corner nobody has.
  dds::TopicTiming timing{};
  std::map<std::string, std::unique_ptr<dds::TopicWriter<SensorSample>>> writers;
  for (const std::string id : {"FL", "FR", "RL", "RR", "XX"}) {
    writers[id] = std::make_unique<dds::TopicWriter<SensorSample>>(monitor.participant, dds::Topic<SensorSample>::name,
                                                                   dds::Topic<SensorSample>::qos(timing),
                                                                   dds::WriterEvents{}, id);
  }
  ASSERT_TRUE(wait_until(
      [&] {
        for (const auto& c : kCorners) {
          if (writers[c]->matched_readers() < 2) return false;  // the corner and the supervisor
        }
        return writers["XX"]->matched_readers() >= 1;  // the supervisor, which reads every partition
      },
      10s));
  std::this_thread::sleep_for(500ms);
  std::uint64_t seq = 0;
  std::int64_t t_ns = 0;
  auto sample = [&](const std::string& id, std::uint64_t s, std::int64_t t, double accel, double deflection) {
    SensorSample m;
    m.corner_id(id);
    m.sequence_number(s);
    m.sample_time_ns(t);
    m.body_accel_mps2(accel);
    m.wheel_accel_mps2(std::nan(""));
    m.deflection_m(deflection);
    m.validity(1 | 4);
    writers[id]->write(m);
  };
  auto good = [&](int n) {
    for (int i = 0; i < n; ++i) {
      ++seq;
      t_ns += 1'000'000;
      const double d = 0.01 * std::sin(static_cast<double>(seq) * 0.05);
      for (const auto& c : kCorners) sample(c, seq, t_ns, 0.3 * std::sin(static_cast<double>(seq) * 0.07), d);
      std::this_thread::sleep_for(1ms);
    }
  };
  good(1000);
  auto fl = [&] { return monitor.state("FL"); };
  ASSERT_TRUE(wait_until([&] { return fl().has_value(); }, 3s));
  const auto start = *fl();
  // Repeated and old sequence numbers: refused.
  for (int i = 0; i < 20; ++i) sample("FL", seq - static_cast<std::uint64_t>(i % 5), t_ns, 0, 0);
  // A burst at 10x the rate: 100 samples 0.1 ms apart.
  for (int i = 0; i < 100; ++i) {
    ++seq;
    t_ns += 100'000;
    for (const auto& c : kCorners) sample(c, seq, t_ns, 0, 0);
  }
  // An unknown corner (at the rate: the burst is the case above).
  for (int i = 0; i < 50; ++i) {
    sample("XX", seq + static_cast<std::uint64_t>(i), t_ns, 0, 0);
    std::this_thread::sleep_for(1ms);
  }
  good(200);
  // NaN and out-of-range values, held long enough to be a fault.
  for (int i = 0; i < 500; ++i) {
    ++seq;
    t_ns += 1'000'000;
    sample("FL", seq, t_ns, i % 2 ? std::nan("") : 1e6, i % 3 ? 0.0 : std::nan(""));
    for (const std::string c : {"FR", "RL", "RR"}) {
      sample(c, seq, t_ns, 0.3 * std::sin(static_cast<double>(seq) * 0.07),
             0.01 * std::sin(static_cast<double>(seq) * 0.05));
    }
    std::this_thread::sleep_for(1ms);
  }
  good(300);
  std::this_thread::sleep_for(200ms);
  const auto end = *fl();
  // 20 repeated or old; the whole burst, whose time moves 0.1 ms a step
  // where its numbering says 1 ms (common/bus/stream_gate.h: implausible);
  // and the good samples after it until the stream is re-joined: the
  // burst's last item and the next seven agree as a stream would (8 items),
  // so 6 good ones are refused before the 7th re-joins.
  EXPECT_EQ(end.rejected_samples() - start.rejected_samples(), 20u + 100u + 6u)
      << "repeated, old, burst samples and a stream out of step must be refused and counted";
  // Non-finite values (odd samples: NaN acceleration; every sixth: NaN
  // deflection); the 1e6 m/s^2 ones are finite and go to the range check.
  EXPECT_EQ(end.invalid_samples() - start.invalid_samples(), 250u + 84u);
  bool signal_fault = false;
  std::string fl_faults;
  {
    std::lock_guard lock(monitor.mutex);
    for (const auto& name : monitor.faults_ever["FL"]) {
      fl_faults += " " + name;
      if (name == "SIGNAL_NAN" || name == "SIGNAL_RANGE") signal_fault = true;
    }
  }
  EXPECT_TRUE(signal_fault) << "persistent NaN / out-of-range input must become a signal fault; FL has:" << fl_faults;
  // Nobody crashed; FR, fed good samples throughout, is unaffected.
  for (const auto& c : kCorners) EXPECT_TRUE(services.corner(c).alive()) << c;
  EXPECT_TRUE(services.supervisor().alive());
  const auto fr = monitor.state("FR");
  ASSERT_TRUE(fr.has_value());
  EXPECT_EQ(fr->invalid_samples(), 0u);
  EXPECT_EQ(fr->controller_mode() == CONTROLLER_FAIL_SAFE, false);
  EXPECT_TRUE(services.stop());
  EXPECT_NE(services.log("supervisor").find("unknown corner 'XX'"), std::string::npos);
  std::printf("bad input: FL refused %u, invalid %u; FR invalid %u\n",
              end.rejected_samples() - start.rejected_samples(), end.invalid_samples() - start.invalid_samples(),
              fr->invalid_samples());
}

// The supervisor's side of the wire, forged: one corner service fed by a
// rogue vehicle and a rogue supervisor in its partition. Every bad command
// is refused and counted, none moves the corner off its good ones, and a
// finite but absurd force demand leaves the command within the valve's range.
TEST(Distributed, BadSupervisorCommandsAreRefusedCountedAndChangeNothing) {
  const std::string dir = out_dir("bad_supervisor_commands");
  Monitor monitor;
  Services services(dir, "realtime");
  services.start_corner("FL");
  dds::TopicTiming timing{};
  dds::TopicWriter<SensorSample> samples(monitor.participant, dds::Topic<SensorSample>::name,
                                         dds::Topic<SensorSample>::qos(timing), dds::WriterEvents{}, "FL");
  dds::TopicWriter<SupervisorCommand> commands(monitor.participant, dds::Topic<SupervisorCommand>::name,
                                               dds::Topic<SupervisorCommand>::qos(timing), dds::WriterEvents{}, "FL");
  ASSERT_TRUE(wait_until([&] { return samples.matched_readers() >= 1 && commands.matched_readers() >= 1; }, 10s));
  std::this_thread::sleep_for(500ms);
  std::uint64_t seq = 0, counter = 0;
  std::int64_t t_ns = 0;
  auto command = [&](std::uint64_t c, std::int64_t at_ns, double force_n, double floor_nspm,
                     const char* corner = "FL") {
    SupervisorCommand m;
    m.corner_id(corner);
    m.counter(c);
    m.sample_time_ns(at_ns);
    m.force_demand_n(force_n);
    m.damping_demand_nspm(floor_nspm);
    m.vehicle_health(HEALTH_OK);
    m.fail_safe(false);
    commands.write(m);
  };
  // A sample every millisecond, a good demand every tenth (100 Hz) with
  // `force_n`, and `bad(i)` after the sample of step i when given.
  auto drive = [&](int steps, double force_n, const std::function<void(int)>& bad = {}) {
    for (int i = 0; i < steps; ++i) {
      ++seq;
      t_ns += 1'000'000;
      SensorSample m;
      m.corner_id("FL");
      m.sequence_number(seq);
      m.sample_time_ns(t_ns);
      m.body_accel_mps2(0.5 * std::sin(static_cast<double>(seq) * 0.07));
      m.wheel_accel_mps2(std::nan(""));
      m.deflection_m(0.01 * std::sin(static_cast<double>(seq) * 0.05));
      m.validity(1 | 4);
      samples.write(m);
      if (seq % 10 == 0) command(++counter, t_ns, force_n, std::nan(""));
      if (bad) bad(i);
      std::this_thread::sleep_for(1ms);
    }
  };
  drive(1500, 0.0);
  auto fl = [&] { return monitor.state("FL"); };
  ASSERT_TRUE(wait_until([&] { return fl().has_value() && fl()->controller_mode() == CONTROLLER_NORMAL; }, 3s))
      << "FL under the rogue supervisor's good demands";
  const auto start = *fl();
  const double nan = std::nan("");
  int sent_bad = 0;
  drive(600, 0.0, [&](int i) {
    if (i % 10 != 5) return;              // between two good demands
    const std::int64_t fresh = t_ns + 1;  // newer than the held demand
    switch ((i / 10) % 6) {
      case 0:
        command(counter, fresh, 0, nan);
        break;  // counter repeated
      case 1:
        command(counter > 3 ? counter - 3 : 0, fresh, 0, nan);
        break;  // counter old
      case 2:
        command(counter + 1000, t_ns - 50'000'000, 0, nan);
        break;  // computed for an older sample
      case 3:
        command(counter + 1000, fresh, nan, nan);
        break;  // force not finite
      case 4:
        command(counter + 1000, fresh, 0, (i / 60) % 2 ? -500.0 : std::numeric_limits<double>::infinity());
        break;  // not a damping
      case 5:
        command(counter + 1000, fresh, 0, nan, "RR");
        break;  // another corner's, in FL's partition
    }
    ++sent_bad;
  });
  // The refused ones must not have moved the counter on: good demands
  // still count from `counter`, and are taken (mode stays NORMAL).
  drive(300, 0.0);
  std::this_thread::sleep_for(200ms);
  const auto after_bad = *fl();
  EXPECT_EQ(after_bad.rejected_commands() - start.rejected_commands(), static_cast<unsigned>(sent_bad))
      << "every forged supervisor command refused and counted, and nothing else";
  EXPECT_EQ(after_bad.controller_mode(), CONTROLLER_NORMAL) << "the good demands after them are still taken";
  EXPECT_EQ(after_bad.rejected_samples(), start.rejected_samples());
  // Finite but absurd: 10 MN on a corner. Taken (the corner clips), and the
  // valve command never leaves its range.
  const auto vehicle = load_vehicle();
  const double lo = vehicle.corner(0).damper_actuator().damping_min_nspm();
  const double hi = vehicle.corner(0).damper_actuator().damping_max_nspm();
  double seen_lo = INFINITY, seen_hi = -INFINITY;
  drive(500, 1e7, [&](int i) {
    if (i % 20 != 0) return;
    const auto s = fl();
    if (!s) return;
    seen_lo = std::min(seen_lo, s->damping_command_nspm());
    seen_hi = std::max(seen_hi, s->damping_command_nspm());
  });
  EXPECT_GE(seen_lo, lo);
  EXPECT_LE(seen_hi, hi);
  EXPECT_TRUE(services.corner("FL").alive());
  EXPECT_TRUE(services.stop());
  const std::string log = services.log("corner_FL");
  EXPECT_NE(log.find("SupervisorCommand refused"), std::string::npos);
  std::printf(
      "bad supervisor commands: %d sent, %u refused; damping command under 10 MN demands %.0f..%.0f N s/m "
      "(range %.0f..%.0f)\n",
      sent_bad, after_bad.rejected_commands() - start.rejected_commands(), seen_lo, seen_hi, lo, hi);
}

// The corners' side of the wire, forged, while the vehicle runs in real
// time with four real corners: commands for a corner that does not exist,
// non-finite and negative dampings, an infinite force, a negative spring and
// answers to samples never sent are
// refused and counted by the vehicle, and the real corners' commands still
// drive it.
TEST(Distributed, BadDamperCommandsAreRefusedCountedByTheVehicle) {
  const std::string dir = out_dir("bad_damper_commands");
  Monitor monitor;
  Services services(dir, "realtime");
  for (const auto& c : kCorners) services.start_corner(c);
  const std::string report_path = dir + "/report.json";
  ChildProcess sim(
      {sim_bin(), "--config", config_path(), "--scenario", g_deploy + "/scenarios/iso_c_20mps.pb.txt", "--dds",
       "--clock", "realtime", "--no-supervisor", "--duration", "6", "--report", report_path, "--quiet"},
      dir + "/sim.log");
  dds::TopicTiming timing{};
  // In FL's partition, where the vehicle reads FL's commands; those for a
  // corner nobody has in that corner's own partition (from FL's they would
  // be refused for their partition before their content is looked at).
  dds::TopicWriter<DamperCommand> forged(monitor.participant, dds::Topic<DamperCommand>::name,
                                         dds::Topic<DamperCommand>::qos(timing), dds::WriterEvents{}, "FL");
  dds::TopicWriter<DamperCommand> forged_xx(monitor.participant, dds::Topic<DamperCommand>::name,
                                            dds::Topic<DamperCommand>::qos(timing), dds::WriterEvents{}, "XX");
  // The loop runs once the corners report.
  ASSERT_TRUE(wait_until(
      [&] {
        return monitor.state("FL").has_value() && forged.matched_readers() >= 1 && forged_xx.matched_readers() >= 1;
      },
      30s));
  std::this_thread::sleep_for(500ms);
  const double nan = std::nan("");
  int sent = 0;
  for (int i = 0; i < 60; ++i) {
    DamperCommand m;
    const int kind = i % 6;
    m.corner_id(kind == 0 ? "XX" : "FL");  // a corner nobody has
    m.counter(1'000'000 + static_cast<std::uint64_t>(i));
    m.answers_sequence(kind == 3 ? 1ull << 40 : 1);  // a sample never sent
    m.answers_sample_time_ns(0);
    m.mode(ACTUATOR_NORMAL);
    m.damping_demand_nspm(kind == 1 ? nan : kind == 2 ? -100.0 : 1500.0);  // not a damping
    m.valve_current_a(nan);
    m.active_force_n(kind == 4 ? std::numeric_limits<double>::infinity() : nan);
    m.spring_stiffness_demand_npm(kind == 5 ? -2e4 : nan);
    (kind == 0 ? forged_xx : forged).write(m);
    ++sent;
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_TRUE(wait_until([&] { return !sim.alive(); }, 30s)) << "the run did not end";
  EXPECT_EQ(sim.wait(), 0) << read_file(dir + "/sim.log");
  report::RunReport r;
  sim::read_json(report_path, r);
  // Each refused once: a corner nobody has by its content; the rest (for
  // FL, whose own service is followed) as from a second writer, before
  // their content is looked at (messages_test covers each content check).
  EXPECT_EQ(r.loop().rejected_commands(), static_cast<std::uint64_t>(sent / 6));
  EXPECT_EQ(r.loop().foreign_commands(), static_cast<std::uint64_t>(sent - sent / 6));
  // The real corners kept driving the vehicle (real time on two cores:
  // most, not all, in their period).
  EXPECT_GT(static_cast<double>(r.loop().commands()), 0.9 * static_cast<double>(r.loop().samples()));
  for (const auto& c : kCorners) EXPECT_TRUE(services.corner(c).alive()) << c;
  EXPECT_TRUE(services.stop());
  const std::string log = read_file(dir + "/sim.log");
  EXPECT_NE(log.find("unknown corner 'XX'"), std::string::npos) << log;
  EXPECT_NE(log.find("DamperCommand of FL from a second writer"), std::string::npos) << log;
  std::printf(
      "forged damper commands: %d sent, %llu refused, %llu from a second writer; %llu of %llu samples answered\n", sent,
      static_cast<unsigned long long>(r.loop().rejected_commands()),
      static_cast<unsigned long long>(r.loop().foreign_commands()),
      static_cast<unsigned long long>(r.loop().commands()), static_cast<unsigned long long>(r.loop().samples()));
}

// The fault memory over DDS (issue 21): a sensor fault confirmed in a
// real-time run is stored with its ISO 14229-1 status, survives a SIGKILL
// of its corner (the next start closes the cycle the kill left open), is
// shown by the monitor, and is cleared through the monitor; a clear of an
// unknown code is answered by every service; a corrupt file is reported
// and the corner starts an empty memory.
std::optional<StoredFault> stored_fault(Monitor& monitor, const std::string& corner, std::uint32_t code,
                                        std::uint32_t* cycle = nullptr) {
  std::lock_guard lock(monitor.mutex);
  const auto it = monitor.faults.find(corner);
  if (it == monitor.faults.end()) return std::nullopt;
  if (cycle != nullptr) *cycle = it->second.operation_cycle();
  for (const auto& m : it->second.memory()) {
    if (m.code() == code) return m;
  }
  return std::nullopt;
}

TEST(Distributed, FaultMemorySurvivesAKillAndIsClearedThroughTheMonitor) {
  const std::string dir = out_dir("fault_memory");
  const std::string monitor_bin = g_bin + "/tools/monitor/suspension-monitor";
  constexpr std::uint32_t kRlStuck = 3 * 100 + config::SENSOR_STUCK;  // distributed_check: RL stuck at 11 s
  Monitor monitor;
  Services services(dir, "realtime", dir);
  services.start_all();
  ChildProcess sim(
      {sim_bin(), "--config", config_path(), "--scenario", g_deploy + "/scenarios/distributed_check.pb.txt",
       "--duration", "13", "--dds", "--clock", "realtime", "--report", dir + "/rt.json", "--quiet"},
      dir + "/sim.log");
  ASSERT_TRUE(wait_until([&] { return stored_fault(monitor, "RL", kRlStuck).has_value(); }, 60s))
      << "RL's stuck sensor never reached its fault memory: " << read_file(dir + "/sim.log");
  EXPECT_EQ(sim.wait(), 0);
  std::this_thread::sleep_for(300ms);
  std::uint32_t cycle = 0;
  const auto first = stored_fault(monitor, "RL", kRlStuck, &cycle);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(cycle, 1u);
  // testFailed, ..ThisOperationCycle, pending, confirmed, ..SinceLastClear,
  // warning indicator (a stuck sensor is critical).
  EXPECT_EQ(first->status(), 0xAF) << "status 0x" << std::hex << int{first->status()};
  EXPECT_EQ(first->occurrences(), 1u);
  EXPECT_EQ(first->first_cycle(), 1u);
  const double first_s = static_cast<double>(first->first_ns()) * 1e-9;
  EXPECT_GE(first_s, 11.0);
  EXPECT_LE(first_s, 11.6);
  EXPECT_TRUE(std::isfinite(first->freeze_frame().deflection_m()));
  EXPECT_NEAR(first->freeze_frame().time_s(), first_s, 1e-6);
  EXPECT_GT(first->freeze_frame().vehicle_speed_mps(), 1.0);
  for (const std::string c : {"FL", "FR", "RR"}) {
    std::lock_guard lock(monitor.mutex);
    EXPECT_TRUE(monitor.faults[c].memory().empty()) << c << " stored something";
  }
  // One log line names it, at error (it requests the warning indicator).
  EXPECT_NE(services.log("corner_RL").find("error [corner/RL] corner-RL: fault 307 SENSOR_STUCK confirmed at 11."),
            std::string::npos)
      << services.log("corner_RL");

  // SIGKILL: no stop, no end of the cycle. The next start closes it (it
  // failed: no aging) and opens cycle 2 with the record as it was.
  services.corner("RL").kill(SIGKILL);
  services.corner("RL").wait();
  services.start_corner("RL");
  ASSERT_TRUE(wait_until(
      [&] {
        std::uint32_t c = 0;
        return stored_fault(monitor, "RL", kRlStuck, &c).has_value() && c == 2;
      },
      10s))
      << services.log("corner_RL");
  const auto restored = stored_fault(monitor, "RL", kRlStuck);
  ASSERT_TRUE(restored.has_value());
  EXPECT_EQ(restored->status(), 0xED) << "this cycle not yet tested, the rest held; status 0x" << std::hex
                                      << int{restored->status()};
  EXPECT_EQ(restored->occurrences(), 1u);
  EXPECT_EQ(restored->first_cycle(), 1u);
  EXPECT_EQ(restored->first_ns(), first->first_ns());
  EXPECT_EQ(restored->freeze_frame().deflection_m(), first->freeze_frame().deflection_m());
  EXPECT_NE(services.log("corner_RL").find("fault memory restored from"), std::string::npos)
      << services.log("corner_RL");

  // The monitor shows it, with its status; the vehicle itself has stopped
  // (stale: exit 3), its memories are still there to read.
  ChildProcess view({monitor_bin, "--config", config_path(), "--once"}, dir + "/view.txt");
  EXPECT_EQ(view.wait(), 3);
  const std::string text = read_file(dir + "/view.txt");
  EXPECT_NE(text.find("vehicle STALE"), std::string::npos) << text;
  EXPECT_NE(text.find("307 SENSOR_STUCK"), std::string::npos) << text;
  EXPECT_NE(text.find("0xED"), std::string::npos) << text;

  // An unknown code: every service answers, nothing is cleared, exit 4.
  ChildProcess unknown({monitor_bin, "--config", config_path(), "--clear", "999"}, dir + "/clear_999.txt");
  EXPECT_EQ(unknown.wait(), 4);
  const std::string answers = read_file(dir + "/clear_999.txt");
  for (const std::string s : {"FL", "FR", "RL", "RR", "supervisor"}) {
    EXPECT_NE(answers.find(s + std::string(10 - s.size(), ' ') + " nothing cleared: code 999 is not one of"),
              std::string::npos)
        << s << " did not answer:\n"
        << answers;
  }
  ASSERT_TRUE(stored_fault(monitor, "RL", kRlStuck).has_value());

  // The code itself, at RL: cleared, and the memory published without it.
  ChildProcess clear({monitor_bin, "--config", config_path(), "--clear", std::to_string(kRlStuck), "--target", "RL"},
                     dir + "/clear.txt");
  EXPECT_EQ(clear.wait(), 0);
  EXPECT_NE(read_file(dir + "/clear.txt").find("RL         cleared 307"), std::string::npos)
      << read_file(dir + "/clear.txt");
  EXPECT_TRUE(wait_until([&] { return !stored_fault(monitor, "RL", kRlStuck).has_value(); }, 3s));
  EXPECT_NE(services.log("corner_RL").find("fault memory cleared at the request of 'suspension-monitor@"),
            std::string::npos);

  // A corrupt file: reported, and the corner starts an empty memory.
  services.corner("RL").kill(SIGTERM);
  EXPECT_EQ(services.corner("RL").wait(), 0);
  std::ofstream(dir + "/RL.snapshot.faults", std::ios::trunc) << "not a fault memory";
  std::filesystem::remove(dir + "/corner_RL.log");
  services.start_corner("RL");
  ASSERT_TRUE(wait_until([&] { return services.log("corner_RL").find("running") != std::string::npos; }, 10s));
  EXPECT_NE(services.log("corner_RL").find("is not a fault memory; starting an empty one"), std::string::npos)
      << services.log("corner_RL");
  EXPECT_TRUE(wait_until(
      [&] {
        std::uint32_t c = 0;
        stored_fault(monitor, "RL", 0, &c);
        return c == 1;
      },
      5s));
  EXPECT_TRUE(services.stop());
}

// A corner's snapshot that is not one, or is another corner's: reported,
// ignored, and the corner starts from its configuration; its own snapshot,
// written on shutdown over the bad one, is restored the next time.
TEST(Distributed, CorruptOrMismatchedSnapshotIsReportedAndIgnored) {
  const std::string dir = out_dir("bad_snapshot");
  Services services(dir, "realtime", dir);
  const std::string fl_snapshot = dir + "/FL.snapshot", rr_snapshot = dir + "/RR.snapshot";
  std::ofstream(fl_snapshot) << "this is not an estimator snapshot\n";
  auto started = [&](const std::string& id) {
    return wait_until([&] { return services.log("corner_" + id).find("running") != std::string::npos; }, 10s);
  };
  services.start_corner("FL");
  ASSERT_TRUE(started("FL")) << services.log("corner_FL");
  EXPECT_NE(services.log("corner_FL").find("no estimator snapshot restored from '" + fl_snapshot + "'"),
            std::string::npos)
      << services.log("corner_FL");
  std::this_thread::sleep_for(300ms);
  EXPECT_TRUE(services.corner("FL").alive());
  services.corner("FL").kill(SIGTERM);
  EXPECT_EQ(services.corner("FL").wait(), 0);
  // FL's own snapshot, now valid, given to RR.
  std::filesystem::copy_file(fl_snapshot, rr_snapshot);
  services.start_corner("RR");
  ASSERT_TRUE(started("RR")) << services.log("corner_RR");
  EXPECT_NE(services.log("corner_RR").find("ignored: snapshot is of corner 'FL', not 'RR'"), std::string::npos)
      << services.log("corner_RR");
  std::this_thread::sleep_for(300ms);
  EXPECT_TRUE(services.corner("RR").alive());
  // And FL takes its own.
  std::filesystem::remove(dir + "/corner_FL.log");
  services.start_corner("FL");
  ASSERT_TRUE(started("FL")) << services.log("corner_FL");
  EXPECT_NE(services.log("corner_FL").find("estimator restored from '" + fl_snapshot + "'"), std::string::npos)
      << services.log("corner_FL");
  EXPECT_TRUE(services.stop());
}

// Stopped as a service manager or Ctrl-C stops it: the vehicle ends the run
// at the current sample, reports what ran (marked interrupted), leaves the
// bus cleanly and says so in its exit code; the services stop cleanly too,
// and nobody leaves a shared-memory segment behind (with a profile that
// uses shared memory, a participant killed by the default action of SIGTERM
// leaves its own and its references on every peer's port; the default
// profile has none, deploy/dds/local.xml says why).
TEST(Distributed, StoppedVehicleReportsWhatRanAndLeavesCleanly) {
  const std::string dir = out_dir("vehicle_stopped");
  std::optional<Monitor> monitor(std::in_place);
  Services services(dir, "lockstep");
  services.start_all();
  ChildProcess sim(
      {sim_bin(), "--config", config_path(), "--scenario", g_deploy + "/scenarios/distributed_check.pb.txt",
       "--duration", "120", "--dds", "--clock", "lockstep", "--report", dir + "/dds.json", "--quiet"},
      dir + "/sim.log");
  // Past the scenario's warm-up, so the ride metrics have samples (the
  // sanitized build runs at about a third of real time here).
  ASSERT_TRUE(wait_until(
      [&] {
        const auto s = monitor->state("FL");
        return s && s->sample_time_ns() > 2'000'000'000;
      },
      60s))
      << read_file(dir + "/sim.log");
  monitor.reset();  // this process leaves the bus before the check of /dev/shm
  sim.kill(SIGTERM);
  EXPECT_EQ(sim.wait(), 130) << read_file(dir + "/sim.log");
  report::RunReport report;
  sim::read_json(dir + "/dds.json", report);
  EXPECT_TRUE(report.interrupted());
  EXPECT_GT(report.duration_s(), 2.0);
  EXPECT_LT(report.duration_s(), 120.0);
  EXPECT_EQ(report.samples(), static_cast<std::uint64_t>(std::llround(report.duration_s() * report.sample_rate_hz())));
  ASSERT_EQ(report.corners_size(), 4);
  EXPECT_GT(report.vehicle().comfort(), 0.0);
  EXPECT_NE(read_file(dir + "/sim.log").find("interrupted at"), std::string::npos) << read_file(dir + "/sim.log");
  EXPECT_TRUE(services.stop()) << "a service did not shut down cleanly";
  std::vector<std::string> left;
  for (const auto& entry : std::filesystem::directory_iterator("/dev/shm")) {
    if (entry.path().filename().string().find("fastrtps") != std::string::npos) left.push_back(entry.path());
  }
  EXPECT_TRUE(left.empty()) << left.size() << " shared-memory files left, first " << left.front();
}

}  // namespace
}  // namespace suspension::test

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (!suspension::test::take_vehicle_flags(argc, argv)) {
    std::fprintf(stderr, "usage: distributed_test --bin DIR --deploy DIR --out DIR [gtest flags]\n");
    return 2;
  }
  return RUN_ALL_TESTS();
}
