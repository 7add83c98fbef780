// Recordings (issue 26), checked by an independent reader: the MCAP, OMG
// IDL and CDR libraries of Foxglove's viewer (tests/recording/
// check_mcap.mjs under Node.js), none of this project's code.
//   recording_test --bin DIR --deploy DIR --out DIR --checker FILE.mjs [gtest flags]
// The cases named Dds* start DDS participants: their ctest entries run
// them inside tools/netns-run.

#include "mcap/mcap_writer.h"
#include "process.h"
#include "sim/report_json.h"

#include "suspension/report.pb.h"
#include "vehicle_processes.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace suspension::test {
namespace {

std::string g_checker;

std::string record_bin() {
  return g_bin + "/tools/record/suspension-record";
}
std::string replay_bin() {
  return g_bin + "/tools/replay/suspension-replay";
}

// One run of the independent reader on `mcap`, its stdout in `out`: its
// exit code, or nothing if it did not finish within `deadline`. A reader
// that stalls is asked for Node's diagnostic report (JavaScript and native
// stacks, open handles: SIGUSR2 with --report-on-signal; Node writes it
// only if its event loop still turns), then killed. What its threads wait
// on is printed; its output is kept as OUT.stalled.ATTEMPT beside the
// report, OUT.report.ATTEMPT.json.
std::optional<int> run_checker(const std::string& mcap, const std::string& out, bool partial,
                               std::chrono::seconds deadline, int attempt) {
  const std::filesystem::path report = out + ".report." + std::to_string(attempt) + ".json";
  std::vector<std::string> argv{"/usr/bin/env",
                                "node",
                                "--report-on-signal",
                                "--report-directory=" + report.parent_path().string(),
                                "--report-filename=" + report.filename().string(),
                                g_checker,
                                mcap};
  if (partial) argv.emplace_back("--partial");
  std::filesystem::remove(out);
  ChildProcess node(argv, out);
  if (const auto code = node.wait_for(deadline)) return code;
  const std::string threads = threads_of(node.pid());
  node.kill(SIGUSR2);
  const bool reported = wait_until([&] { return std::filesystem::exists(report); }, std::chrono::seconds(10));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the report is written in one go, then closed
  node.kill(SIGKILL);
  node.wait();
  const std::string kept = out + ".stalled." + std::to_string(attempt);
  std::filesystem::rename(out, kept);
  std::fprintf(stderr,
               "the MCAP checker (node %s %s) did not finish within %lld s; its threads:\n%s"
               "its output: %s; Node's report: %s\n",
               g_checker.c_str(), mcap.c_str(), static_cast<long long>(deadline.count()), threads.c_str(), kept.c_str(),
               reported ? report.c_str() : "none (its event loop did not turn)");
  return std::nullopt;
}

// The independent reader's verdict on a file (check_mcap.mjs: exit 0 and
// no problem, or the problems it found). It reads a 5 MB recording in
// about 2 s; it once stalled for 295 s in CI with nothing written (a CI
// run of 4696d15, never reproduced in 114 runs). A stall is reported with
// what the reader waited on and the reader is run once more on the same
// bytes: a stall the file caused comes back and fails the test.
nlohmann::json check(const std::string& mcap, const std::string& dir, bool partial = false) {
  constexpr auto kDeadline = std::chrono::seconds(90);
  const std::string out = dir + "/" + std::filesystem::path(mcap).stem().string() + ".check.json";
  auto code = run_checker(mcap, out, partial, kDeadline, 1);
  if (!code) {
    ::testing::Test::RecordProperty("checker_stalled", mcap);
    code = run_checker(mcap, out, partial, kDeadline, 2);
  }
  if (!code) {
    ADD_FAILURE() << "the MCAP checker stalled twice on " << mcap << " (" << kDeadline.count()
                  << " s each; stderr has its threads)";
    return nlohmann::json::object();
  }
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_file(out));
  } catch (const std::exception& e) {
    ADD_FAILURE() << "the checker printed no JSON (exit " << *code << "): " << read_file(out);
    return nlohmann::json::object();
  }
  EXPECT_EQ(*code, 0) << "the checker found problems in " << mcap << ": " << j["problems"].dump();
  EXPECT_TRUE(j["problems"].empty()) << j["problems"].dump();
  return j;
}

std::uint64_t count(const nlohmann::json& j, const std::string& topic) {
  return j["channels"].contains(topic) ? j["channels"][topic]["count"].get<std::uint64_t>() : 0;
}

double field_sum(const nlohmann::json& j, const std::string& topic, const std::string& field) {
  return j["channels"][topic]["sums"][field].get<double>();
}

// The same values in two readings of a topic: the sums of every top-level
// number, summed in another order (the bus's arrival order), so equal to
// the rounding of the sum of their magnitudes.
void expect_same_sums(const nlohmann::json& got, const nlohmann::json& want, const std::string& topic) {
  for (const auto& [field, sum] : want["channels"][topic]["sums"].items()) {
    const auto& other = got["channels"][topic]["sums"][field];
    if (sum.is_null() || other.is_null()) {  // a NaN in the sum (a signal not fitted)
      EXPECT_EQ(sum.is_null(), other.is_null()) << topic << " " << field;
      continue;
    }
    const double a = sum.get<double>(), b = other.get<double>();
    const double scale = want["channels"][topic]["abs_sums"][field].get<double>();
    EXPECT_LE(std::abs(a - b), 1e-12 * scale) << topic << " " << field << ": " << a << " vs " << b;
  }
}

const std::string kSamples = "suspension/sensor_sample";
const std::string kCommands = "suspension/damper_command";
const std::string kStates = "suspension/corner_state";
const std::string kFaults = "suspension/corner_fault";
const std::string kSupervisor = "suspension/supervisor_command";
const std::string kMotion = "suspension/vehicle_motion";
const std::string kBody = "suspension/body_motion";
const std::string kHealth = "suspension/vehicle_fault_state";

// The in-process run of the check scenario, recorded; its report and the
// checker's reading of the recording.
struct Recorded {
  report::RunReport report;
  nlohmann::json check;
  std::string mcap;
};

Recorded record_in_process(const std::string& dir) {
  Recorded r;
  r.mcap = dir + "/in_process.mcap";
  ChildProcess sim(
      {sim_bin(), "--config", config_path(), "--scenario", g_deploy + "/scenarios/distributed_check.pb.txt", "--record",
       r.mcap, "--report", dir + "/in_process.json", "--quiet"},
      dir + "/sim_in_process.log");
  EXPECT_EQ(sim.wait(), 0) << read_file(dir + "/sim_in_process.log");
  sim::read_json(dir + "/in_process.json", r.report);
  r.check = check(r.mcap, dir);
  return r;
}

nlohmann::json rerun(const std::string& mcap, const std::string& corner, const std::string& dir, int expect_exit,
                     const std::vector<std::string>& sets = {}) {
  const std::string report = dir + "/rerun_" + corner + ".json";
  std::vector<std::string> argv{replay_bin(), mcap,          "--rerun-corner", corner,
                                "--config",   config_path(), "--report",       report};
  for (const auto& s : sets) argv.insert(argv.end(), {"--set", s});
  ChildProcess replay(argv, dir + "/rerun_" + corner + ".log");
  EXPECT_EQ(replay.wait(), expect_exit) << read_file(dir + "/rerun_" + corner + ".log");
  return nlohmann::json::parse(read_file(report));
}

// What the simulator sent (its report) is what the file holds, and the
// file is what every reader of MCAP reads.
TEST(Recording, SimulationRecordingHoldsWhatTheSimulatorSentAndReRunsBitForBit) {
  const std::string dir = out_dir("sim_record");
  const Recorded rec = record_in_process(dir);
  const auto& j = rec.check;
  ASSERT_TRUE(j.value("complete", false));
  EXPECT_GT(j["chunks"].get<int>(), 1);
  EXPECT_EQ(j["statistics_messages"].get<std::uint64_t>(), j["messages"].get<std::uint64_t>());
  const std::uint64_t samples = rec.report.samples();  // per corner
  EXPECT_EQ(count(j, kSamples), 4 * samples);
  EXPECT_EQ(count(j, kCommands), 4 * samples);
  EXPECT_EQ(count(j, kSupervisor), 4 * samples / 10);  // the supervisor's 100 Hz of 1 kHz
  EXPECT_EQ(count(j, kBody), samples / 10);
  EXPECT_EQ(count(j, kMotion), samples / 10);
  EXPECT_EQ(count(j, kStates), 4 * samples / 20);  // 50 Hz
  EXPECT_GE(count(j, kFaults), 4U);                // each corner's first report, and the RL sensor fault
  EXPECT_GE(count(j, kHealth), 16U);               // once a second at least
  // Values: the decoded messages are the simulation's.
  EXPECT_EQ(j["channels"][kSamples]["schema"], "suspension::SensorSample");
  EXPECT_EQ(j["channels"][kSamples]["first"]["corner_id"], "FL");
  EXPECT_EQ(j["channels"][kSamples]["first"]["sequence_number"], "1");
  // The sequence numbers of four corners, 1..samples each.
  EXPECT_DOUBLE_EQ(field_sum(j, kSamples, "sequence_number"),
                   4.0 * static_cast<double>(samples) * static_cast<double>(samples + 1) / 2);
  // The RL deflection sensor's fault is in what the corner published.
  bool rl_fault = false;
  for (const auto& f : j["channels"][kFaults]["first"]["faults"]) rl_fault = rl_fault || f["corner_id"] == "RL";
  EXPECT_FALSE(rl_fault) << "the first CornerFault is a corner's start, before any fault";
  EXPECT_EQ(rec.report.faults_size(), 1);

  // Every corner re-run offline gives the recorded commands bit for bit.
  for (const auto& corner : kCorners) {
    const auto r = rerun(rec.mcap, corner, dir, 0);
    EXPECT_EQ(r["compared"].get<std::uint64_t>(), samples) << corner;
    EXPECT_EQ(r["identical"].get<std::uint64_t>(), samples) << corner;
  }
  // One estimator parameter changed (the static mass estimate's time
  // constant, 3 s to 1 s): the commands part once the estimate is used.
  const auto changed = rerun(rec.mcap, "RL", dir, 5, {"estimator.static_mass_time_constant_s=1"});
  ASSERT_TRUE(changed.contains("first_difference")) << changed.dump();
  EXPECT_GT(changed["differing"].get<std::uint64_t>(), 0U);
  EXPECT_GT(changed["first_difference"]["time_s"].get<double>(), 0.5);
  EXPECT_EQ(changed["first_difference"]["field"], "damping_demand_nspm");
}

TEST(Recording, BadInputIsRefusedNamingWhat) {
  const std::string dir = out_dir("bad_input");
  std::ofstream(dir + "/not.mcap") << "not an mcap file";
  ChildProcess replay({replay_bin(), dir + "/not.mcap", "--rerun-corner", "FL", "--config", config_path()},
                      dir + "/replay.log");
  EXPECT_EQ(replay.wait(), 2);
  EXPECT_NE(read_file(dir + "/replay.log").find("does not start with the MCAP magic"), std::string::npos)
      << read_file(dir + "/replay.log");
  ChildProcess unknown({replay_bin(), dir + "/not.mcap", "--rerun-corner", "XX", "--config", config_path()},
                       dir + "/unknown.log");
  EXPECT_EQ(unknown.wait(), 2);
  EXPECT_NE(read_file(dir + "/unknown.log").find("corner 'XX' is not in the configuration"), std::string::npos);
  ChildProcess topics({record_bin(), "--out", dir + "/x.mcap", "--topics", "suspension/nope"}, dir + "/record.log");
  EXPECT_EQ(topics.wait(), 2);
  EXPECT_NE(read_file(dir + "/record.log").find("unknown topic 'suspension/nope'"), std::string::npos);
  ChildProcess replay_topics({replay_bin(), dir + "/not.mcap", "--topics", "suspension/nope"},
                             dir + "/replay_topics.log");
  EXPECT_EQ(replay_topics.wait(), 2);
  EXPECT_NE(read_file(dir + "/replay_topics.log").find("unknown topic 'suspension/nope'"), std::string::npos)
      << read_file(dir + "/replay_topics.log");
  ChildProcess dds({sim_bin(), "--config", config_path(), "--scenario",
                    g_deploy + "/scenarios/distributed_check.pb.txt", "--dds", "--record", dir + "/y.mcap"},
                   dir + "/sim.log");
  EXPECT_EQ(dds.wait(), 2);
  EXPECT_NE(read_file(dir + "/sim.log").find("suspension-record"), std::string::npos) << read_file(dir + "/sim.log");
}

// Lockstep over DDS with suspension-record beside it: the recording holds
// every message the processes sent (lossless readers), equal in count and
// value to the in-process recording, and every corner re-runs bit for bit
// on it.
TEST(Recording, DdsLockstepRecordingIsCompleteAndReRunsEveryCornerBitForBit) {
  const std::string dir = out_dir("dds_lockstep");
  const Recorded local = record_in_process(dir);
  Services services(dir, "lockstep");
  services.start_all();
  const std::string mcap = dir + "/bus.mcap";
  ChildProcess recorder({record_bin(), "--config", config_path(), "--out", mcap, "--lossless"}, dir + "/record.log");
  ASSERT_TRUE(
      wait_until([&] { return read_file(dir + "/record.log").find("recording to") != std::string::npos; }, 10s));
  std::this_thread::sleep_for(1s);  // its readers matched before the first sample
  ChildProcess sim(
      {sim_bin(), "--config", config_path(), "--scenario", g_deploy + "/scenarios/distributed_check.pb.txt", "--dds",
       "--clock", "lockstep", "--report", dir + "/dds.json", "--quiet"},
      dir + "/sim.log");
  ASSERT_EQ(sim.wait(), 0) << read_file(dir + "/sim.log");
  std::this_thread::sleep_for(1s);  // the last messages on their way
  recorder.kill(SIGINT);
  EXPECT_EQ(recorder.wait(), 0) << read_file(dir + "/record.log");
  EXPECT_TRUE(services.stop());
  EXPECT_NE(read_file(dir + "/record.log").find("recorded "), std::string::npos);

  const auto j = check(mcap, dir);
  ASSERT_TRUE(j.value("complete", false));
  report::RunReport dds_report;
  sim::read_json(dir + "/dds.json", dds_report);
  EXPECT_EQ(count(j, kSamples), dds_report.loop().samples());
  EXPECT_EQ(count(j, kCommands), dds_report.loop().commands());
  for (const auto& topic : {kSamples, kCommands, kSupervisor, kBody, kMotion, kStates}) {
    EXPECT_EQ(count(j, topic), count(local.check, topic)) << topic;
  }
  EXPECT_GE(count(j, kFaults), count(local.check, kFaults));
  EXPECT_GE(count(j, kHealth), 1U);
  // The same values: the sums of every top-level number of the streams.
  for (const auto& topic : {kSamples, kCommands, kSupervisor, kStates}) expect_same_sums(j, local.check, topic);
  for (const auto& corner : kCorners) {
    const auto r = rerun(mcap, corner, dir, 0);
    EXPECT_EQ(r["identical"].get<std::uint64_t>(), dds_report.samples()) << corner;
  }
}

// A recorder that joins a running vehicle gets the latched fault state of
// every corner; one killed outright leaves a file every reader reads up to
// its last chunk; SIGTERM finishes the file.
TEST(Recording, DdsLateRecorderHasTheLatchedStateAndAKilledOneLeavesAReadableFile) {
  const std::string dir = out_dir("dds_kill");
  Services services(dir, "realtime");
  services.start_all();
  ChildProcess sim({sim_bin(), "--config", config_path(), "--scenario", g_deploy + "/scenarios/iso_c_20mps.pb.txt",
                    "--duration", "12", "--dds", "--clock", "realtime", "--report", dir + "/dds.json", "--quiet"},
                   dir + "/sim.log");
  std::this_thread::sleep_for(4s);  // discovery and a few seconds of driving
  const std::string killed = dir + "/killed.mcap", stopped = dir + "/stopped.mcap";
  ChildProcess a({record_bin(), "--config", config_path(), "--out", killed}, dir + "/record_killed.log");
  ChildProcess b({record_bin(), "--config", config_path(), "--out", stopped}, dir + "/record_stopped.log");
  std::this_thread::sleep_for(4s);
  a.kill(SIGKILL);
  b.kill(SIGTERM);
  EXPECT_EQ(a.wait(), 128 + SIGKILL);
  EXPECT_EQ(b.wait(), 0) << read_file(dir + "/record_stopped.log");
  EXPECT_EQ(sim.wait(), 0) << read_file(dir + "/sim.log");
  EXPECT_TRUE(services.stop());

  const auto partial = check(killed, dir, /*partial=*/true);
  EXPECT_FALSE(partial.value("complete", true));
  // Written at least once a second: of about 4 s, 2 s at least.
  EXPECT_GT(count(partial, kSamples), 4U * 2000U) << partial["channels"].dump();
  const auto whole = check(stopped, dir);
  EXPECT_TRUE(whole.value("complete", false));
  EXPECT_GT(count(whole, kSamples), 4U * 3000U);
  EXPECT_GT(count(whole, kCommands), 4U * 3000U);
  // Each corner published its first fault report at vehicle time 0,
  // seconds before these recorders joined: only durability brings it.
  for (const auto* j : {&partial, &whole}) {
    const auto& head = (*j)["channels"][kFaults]["head_publish_times"];
    ASSERT_GE(head.size(), 4U) << (*j)["channels"][kFaults].dump();
    for (int i = 0; i < 4; ++i) EXPECT_EQ(head[static_cast<std::size_t>(i)], "0") << head.dump();
    EXPECT_GE(count(*j, kHealth), 1U);
  }
}

// A recording published back (suspension-replay) is what a recorder on the
// bus takes: as fast as the writers go, every message of every topic (each
// corner in its partition); paced at 8x, no faster than that.
TEST(Recording, DdsReplayPublishesTheRecordingBackOnItsTopics) {
  const std::string dir = out_dir("dds_replay");
  const Recorded original = record_in_process(dir);
  auto record_replay = [&](const std::string& name, const std::vector<std::string>& replay_args, bool lossless) {
    const std::string mcap = dir + "/" + name + ".mcap";
    std::vector<std::string> argv{record_bin(), "--config", config_path(), "--out", mcap};
    if (lossless) argv.emplace_back("--lossless");
    ChildProcess recorder(argv, dir + "/record_" + name + ".log");
    std::this_thread::sleep_for(1s);
    std::vector<std::string> replay{replay_bin(), original.mcap, "--config", config_path()};
    replay.insert(replay.end(), replay_args.begin(), replay_args.end());
    ChildProcess publisher(replay, dir + "/replay_" + name + ".log");
    EXPECT_EQ(publisher.wait(), 0) << read_file(dir + "/replay_" + name + ".log");
    std::this_thread::sleep_for(1s);
    recorder.kill(SIGINT);
    EXPECT_EQ(recorder.wait(), 0) << read_file(dir + "/record_" + name + ".log");
    return check(mcap, dir);
  };
  const auto fast = record_replay("fast", {"--fast"}, true);
  for (const auto& [topic, channel] : original.check["channels"].items()) {
    EXPECT_EQ(count(fast, topic), channel["count"].get<std::uint64_t>()) << topic;
  }
  // The same values (the corners' streams interleave in another order).
  for (const auto& topic : {kSamples, kCommands, kSupervisor, kStates}) expect_same_sums(fast, original.check, topic);

  // A recording with a channel of a topic this version does not have (a
  // newer version's, another domain's) replays what it knows and names the
  // rest.
  {
    mcap::Writer foreign(dir + "/foreign.mcap");
    const auto schema = foreign.add_schema("other::Thing", "omgidl", "struct Thing { long x; };");
    const auto channel = foreign.add_channel(schema, "other/thing", "cdr");
    for (std::uint32_t k = 0; k < 3; ++k)
      foreign.write(channel, k, 1000 + k, 1000 + k, std::string("\0\1\0\0\7\0\0\0", 8));
    foreign.finish();
  }
  ChildProcess replay_foreign({replay_bin(), dir + "/foreign.mcap", "--fast", "--discovery-wait", "0"},
                              dir + "/replay_foreign.log");
  EXPECT_EQ(replay_foreign.wait(), 0) << read_file(dir + "/replay_foreign.log");
  EXPECT_NE(read_file(dir + "/replay_foreign.log").find("3 messages of 'other/thing' not replayed"), std::string::npos)
      << read_file(dir + "/replay_foreign.log");

  const auto paced = record_replay("paced", {"--rate", "8"}, false);
  EXPECT_GT(count(paced, kSamples), 0U);
  // "replayed N messages: 16.00 s recorded in W s": W no less than 16/8.
  const std::string log = read_file(dir + "/replay_paced.log");
  const auto at = log.find(" s recorded in ");
  ASSERT_NE(at, std::string::npos) << log;
  const double wall_s = std::stod(log.substr(at + 15));
  EXPECT_GE(wall_s, 0.95 * 16.0 / 8) << log;
}

}  // namespace
}  // namespace suspension::test

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  const bool vehicle_flags = suspension::test::take_vehicle_flags(argc, argv);
  suspension::test::g_checker = suspension::test::flag_value(argc, argv, "--checker");
  if (!vehicle_flags || suspension::test::g_checker.empty()) {
    std::fprintf(stderr, "usage: recording_test --bin DIR --deploy DIR --out DIR --checker FILE.mjs [gtest flags]\n");
    return 2;
  }
  return RUN_ALL_TESTS();
}
