// The vehicle on a bus with a participant that has it wrong (issue 22): the
// real services as processes in real time over DDS (private namespace,
// tools/netns-run), demo_short on the sedan, and tests/integration/
// hostile_peer (plain Fast DDS and the IDL's types, none of the project's
// DDS code) doing one wrong thing per run. Each run is held against the same
// run without the peer: the vehicle keeps controlling, the real FR fault is
// still found, each refusal is counted where it lands, and the monitor's
// JSON carries nothing the peer made up.
//   hostile_bus_test --bin DIR --deploy DIR --peer FILE --out DIR [gtest flags]

#include "process.h"
#include "sim/report_json.h"

#include "suspension/report.pb.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace suspension::test {
namespace {

std::string g_bin, g_deploy, g_peer, g_out;
const std::vector<std::string> kCorners = {"FL", "FR", "RL", "RR"};

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A corner's losses of the supervisor's demand ("no supervisor demand at
// T s: local control only"): how many from `from_s` of vehicle time on,
// and whether the last one was followed by "supervisor demands again".
struct DemandLosses {
  int after = 0;
  bool recovered = true;
};
DemandLosses demand_losses(const std::string& log, double from_s) {
  DemandLosses out;
  const std::string lost = "no supervisor demand at ";
  std::size_t last_loss = std::string::npos;
  for (auto at = log.find(lost); at != std::string::npos; at = log.find(lost, at + 1)) {
    if (std::strtod(log.c_str() + at + lost.size(), nullptr) >= from_s) ++out.after;
    last_loss = at;
  }
  if (last_loss != std::string::npos)
    out.recovered = log.find("supervisor demands again", last_loss) != std::string::npos;
  return out;
}

// Datagrams the kernel dropped at a full socket receive buffer, summed over
// this network namespace's UDP sockets (the test runs in its own,
// tools/netns-run): where a flood costs the real samples, if anywhere.
unsigned long long udp_receive_drops() {
  std::ifstream in("/proc/net/udp");
  std::string line;
  std::getline(in, line);  // the header; `drops` is the last column
  unsigned long long drops = 0;
  while (std::getline(in, line)) {
    std::istringstream fields(line);  // padded with spaces: the last field is the one before them
    std::string field, last;
    while (fields >> field) last = field;
    drops += std::strtoull(last.c_str(), nullptr, 10);
  }
  return drops;
}

struct VehicleRun {
  report::RunReport report;
  std::string dir;
  unsigned long long udp_drops = 0;
  std::string log(const std::string& name) const { return read_file(dir + "/" + name + ".log"); }
};

// One real-time run of demo_short with every service a process; `mode`
// empty: no peer.
VehicleRun run_vehicle(const std::string& name, const std::string& mode) {
  VehicleRun run;
  run.dir = g_out + "/" + name;
  std::filesystem::remove_all(run.dir);
  std::filesystem::create_directories(run.dir);
  const std::string config = g_deploy + "/config/sedan.pb.txt";
  std::vector<std::unique_ptr<ChildProcess>> services;
  services.push_back(
      std::make_unique<ChildProcess>(std::vector<std::string>{g_bin + "/services/supervisor/suspension-supervisor",
                                                              "--config", config, "--clock", "realtime"},
                                     run.dir + "/supervisor.log"));
  for (const auto& c : kCorners) {
    services.push_back(std::make_unique<ChildProcess>(
        std::vector<std::string>{g_bin + "/services/corner/suspension-corner", "--corner", c, "--config", config,
                                 "--clock", "realtime"},
        run.dir + "/corner_" + c + ".log"));
  }
  ChildProcess monitor({g_bin + "/tools/monitor/suspension-monitor", "--config", config, "--json"},
                       run.dir + "/monitor.json");
  std::unique_ptr<ChildProcess> peer;
  if (!mode.empty()) {
    peer = std::make_unique<ChildProcess>(std::vector<std::string>{g_peer, mode, g_deploy + "/dds/local.xml", "4"},
                                          run.dir + "/peer.log");
  }
  ChildProcess sim(
      {g_bin + "/tools/sim/suspension-sim", "--config", config, "--scenario", g_deploy + "/scenarios/demo_short.pb.txt",
       "--dds", "--clock", "realtime", "--report", run.dir + "/report.json", "--quiet"},
      run.dir + "/sim.log");
  EXPECT_EQ(sim.wait(), 0) << read_file(run.dir + "/sim.log");
  if (peer) {
    EXPECT_EQ(peer->wait(), 0) << read_file(run.dir + "/peer.log");
  }
  run.udp_drops = udp_receive_drops();
  monitor.kill(SIGTERM);
  EXPECT_EQ(monitor.wait(), 0);
  for (auto& s : services) {
    s->kill(SIGTERM);
    EXPECT_EQ(s->wait(), 0);
  }
  sim::read_json(run.dir + "/report.json", run.report);
  const auto& l = run.report.loop();
  std::printf(
      "%-16s %llu of %llu commands in period, %llu from a second writer, %llu forged fault reports, "
      "%llu datagrams dropped at full receive buffers, comfort %.4f safety %.4f\n",
      name.c_str(), static_cast<unsigned long long>(l.commands()), static_cast<unsigned long long>(l.samples()),
      static_cast<unsigned long long>(l.foreign_commands()), static_cast<unsigned long long>(l.foreign_fault_reports()),
      run.udp_drops, run.report.vehicle().comfort(), run.report.vehicle().safety());
  return run;
}

// What must hold whatever the peer did: the vehicle answered its samples,
// rode as without the peer, and the real FR fault was found as itself.
// Every sample gets its real command, none is dropped as stale (the attack
// of issue 22 had 2897 real FL commands dropped so): timing-free.
// Which of them came within the 1 ms period is the host's timing: on this
// shared 2-core VM runs without any peer ranged 28828-30852 of 32000 in one
// suite, and 25633-28325 with the peers that cost the receivers CPU on the
// same cores (a flood of 22 kHz, a second writer at 1 kHz; on a car the
// peer is another ECU). So the share in period is only held to
// `command_share` of the slower of two baselines, as a guard against a
// loop that answers everything but late; figures are the benchmarks'.
void expect_vehicle_unharmed(const VehicleRun& attacked, const VehicleRun& baseline, double command_share = 0.75) {
  const auto& a = attacked.report;
  const auto& b = baseline.report;
  ASSERT_EQ(a.samples(), b.samples());
  // (Best effort over loopback may lose a packet: one in a thousand at
  // most; in every run measured none was.)
  EXPECT_GE(a.loop().commands() + a.loop().late_commands(), a.loop().samples() - a.loop().samples() / 1000)
      << a.loop().commands() << " in period and " << a.loop().late_commands() << " late of " << a.loop().samples();
  EXPECT_LE(a.loop().stale_commands(), b.loop().stale_commands() + a.loop().samples() / 1000)
      << "real commands dropped as stale";
  EXPECT_GE(static_cast<double>(a.loop().commands()), command_share * static_cast<double>(b.loop().commands()))
      << a.loop().commands() << " commands in period against " << b.loop().commands() << " without the peer";
  // FL answered every sample of the vehicle's it took, and took nearly all
  // (8000 sent): the peer's samples displaced none of them.
  const std::string fl = attacked.log("corner_FL");
  const auto at = fl.find("stopped after ");
  ASSERT_NE(at, std::string::npos) << fl;
  unsigned long taken = 0, answered = 0;
  ASSERT_EQ(std::sscanf(fl.c_str() + at, "stopped after %lu samples (%lu commands", &taken, &answered), 2);
  EXPECT_EQ(taken, answered);
  EXPECT_GE(static_cast<double>(taken), 0.99 * static_cast<double>(a.samples()) / static_cast<double>(kCorners.size()));
  // Comfort and safety: the same road, the same controller; a real-time run
  // differs in which commands were in time (measured between two runs
  // without a peer: under 1 %).
  EXPECT_NEAR(a.vehicle().comfort(), b.vehicle().comfort(), 0.03 * b.vehicle().comfort());
  EXPECT_NEAR(a.vehicle().safety(), b.vehicle().safety(), 0.03 * b.vehicle().safety());
  ASSERT_EQ(a.faults_size(), 1);
  EXPECT_TRUE(a.faults(0).has_detected_at_s()) << "the real FR fault was not found";
  EXPECT_EQ(a.faults(0).isolated_as(), b.faults(0).isolated_as());
  // No fault at FL that the run without the peer did not have.
  std::size_t fl_events = 0, fl_baseline = 0;
  for (const auto& e : a.diagnosis_events()) fl_events += e.corner() == "FL" ? 1 : 0;
  for (const auto& e : b.diagnosis_events()) fl_baseline += e.corner() == "FL" ? 1 : 0;
  EXPECT_EQ(fl_events, fl_baseline) << "the peer made FL report a fault";
  // The monitor's stream: valid JSON line by line, nothing the peer wrote.
  std::istringstream lines(read_file(attacked.dir + "/monitor.json"));
  std::size_t parsed = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] != '{') continue;
    const auto j = nlohmann::json::parse(line, nullptr, false);
    EXPECT_FALSE(j.is_discarded()) << "not JSON: " << line;
    ++parsed;
    EXPECT_EQ(line.find("FORGED"), std::string::npos) << line;
  }
  EXPECT_GT(parsed, 0u);
}

class HostileBus : public ::testing::Test {
 protected:
  // Two runs without the peer, the slower the baseline: two such runs
  // differ by up to 7 % in commands in period on this VM (measured
  // 2026-12-20: 28828 and 30852 of 32000 in one suite).
  static void SetUpTestSuite() {
    baseline_ = new VehicleRun(run_vehicle("baseline", ""));
    auto* second = new VehicleRun(run_vehicle("baseline_2", ""));
    if (second->report.loop().commands() < baseline_->report.loop().commands()) std::swap(baseline_, second);
    delete second;
  }
  static void TearDownTestSuite() {
    delete baseline_;
    baseline_ = nullptr;
  }
  static VehicleRun* baseline_;
};
VehicleRun* HostileBus::baseline_ = nullptr;

TEST_F(HostileBus, OneSampleNumbered2To62IsRefusedAndFlGoesOn) {
  const VehicleRun run = run_vehicle("sample_seq", "sample-seq");
  expect_vehicle_unharmed(run, *baseline_);
  EXPECT_NE(run.log("corner_FL").find("refused: from a second writer"), std::string::npos) << run.log("corner_FL");
  EXPECT_NE(run.log("supervisor").find("refused: from a second writer"), std::string::npos);
  EXPECT_EQ(run.log("supervisor").find("joining the sample stream at sequence 4611686018427387904"), std::string::npos);
}

TEST_F(HostileBus, ASupervisorCommandFor2To62NsIsRefusedAndTheRealOnesAct) {
  const VehicleRun run = run_vehicle("supervisor_time", "supervisor-time");
  expect_vehicle_unharmed(run, *baseline_);
  const std::string fl = run.log("corner_FL");
  EXPECT_NE(fl.find("SupervisorCommand refused: computed for 4611686018427387904 ns, ahead of the newest sample"),
            std::string::npos)
      << fl;
  // The real supervisor's commands still act: FL did not lose them (a
  // refused forgery that was taken as the newest would have FL refuse every
  // later real command: a loss never recovered). Counted from when the
  // forgery was refused (at least 0.5 s, after the start, where a real-time
  // start may or may not lose the first demands once: a CI run, once in the
  // baseline, never with the peer): its effect cannot start before it
  // arrives. Before it, the peer's own writer joining FL's reader may cost
  // one 50 ms gap (a CI run, 2026-12-24: "no supervisor demand at 2.001 s",
  // the forgery refused at 2.05 s, demands again at 2.051 s).
  const std::string refused_at = "ahead of the newest sample at ";
  const auto at = fl.find(refused_at);
  ASSERT_NE(at, std::string::npos) << fl;
  const double forged_s = std::max(0.5, 1e-9 * std::strtod(fl.c_str() + at + refused_at.size(), nullptr));
  const DemandLosses attacked = demand_losses(fl, forged_s);
  const DemandLosses baseline = demand_losses(baseline_->log("corner_FL"), forged_s);
  EXPECT_TRUE(attacked.recovered) << fl;
  EXPECT_LE(attacked.after, baseline.after)
      << "FL lost the real demands after the forgery was refused at " << forged_s << " s\n"
      << fl;
}

TEST_F(HostileBus, ASecondDamperCommandWriterIsRefusedAndNamed) {
  const VehicleRun run = run_vehicle("damper_writer", "damper-writer");
  expect_vehicle_unharmed(run, *baseline_);
  EXPECT_GT(run.report.loop().foreign_commands(), 1000u) << "the peer answered about 4000 samples";
  EXPECT_NE(run.log("sim").find("DamperCommand of FL from a second writer"), std::string::npos) << run.log("sim");
  EXPECT_NE(run.log("supervisor").find("DamperCommand of FL from a second writer"), std::string::npos);
}

TEST_F(HostileBus, AForgedCornerFaultIsRefusedAndNeverPrinted) {
  const VehicleRun run = run_vehicle("forged_fault", "forged-fault");
  expect_vehicle_unharmed(run, *baseline_);
  EXPECT_NE(run.log("supervisor").find("CornerFault of FL from writer"), std::string::npos) << run.log("supervisor");
  EXPECT_GT(run.report.loop().foreign_fault_reports(), 0u);
  EXPECT_EQ(read_file(run.dir + "/monitor.json").find("HEALED"), std::string::npos);
}

TEST_F(HostileBus, AFloodOfPlausibleSamplesStarvesNothing) {
  const VehicleRun run = run_vehicle("flood", "flood");
  expect_vehicle_unharmed(run, *baseline_);
  EXPECT_NE(run.log("corner_FL").find("refused: from a second writer"), std::string::npos);
}

TEST_F(HostileBus, FlSamplesInPartitionRrAreNotTakenAsFls) {
  const VehicleRun run = run_vehicle("wrong_partition", "wrong-partition");
  expect_vehicle_unharmed(run, *baseline_);
  // Refused for its writer's partition before any other rule looks at it
  // (the supervisor reads every corner's partition: dds/reader.h).
  EXPECT_NE(run.log("supervisor").find("suspension/sensor_sample for FL from writer "), std::string::npos);
  EXPECT_NE(run.log("supervisor").find(" in partition RR: refused, not that corner's partition"), std::string::npos)
      << run.log("supervisor");
}

}  // namespace
}  // namespace suspension::test

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  using suspension::test::g_bin;
  using suspension::test::g_deploy;
  using suspension::test::g_out;
  using suspension::test::g_peer;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--bin") g_bin = argv[i + 1];
    if (flag == "--deploy") g_deploy = argv[i + 1];
    if (flag == "--peer") g_peer = argv[i + 1];
    if (flag == "--out") g_out = argv[i + 1];
  }
  if (g_bin.empty() || g_deploy.empty() || g_peer.empty() || g_out.empty()) {
    std::fprintf(stderr, "usage: hostile_bus_test --bin DIR --deploy DIR --peer FILE --out DIR\n");
    return 2;
  }
  return RUN_ALL_TESTS();
}
