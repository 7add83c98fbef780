// The vehicle on the secured bus (issue 23): deploy/dds/secure.xml with key
// material tools/pki made for the sedan, every service a process in a
// private namespace (tools/netns-run).
//  - Lockstep over the secured profile reproduces the in-process run to
//    the last bit, while an outsider (plain Fast DDS, no certificate, same
//    domain and ports: tests/integration/hostile_peer) forges FL's samples,
//    commands, supervisor commands, faults and FAIL_SAFE health all along:
//    it hears nothing and changes nothing; and while an insider with FR's
//    certificate sends commands naming FL from FR's partition: refused.
//  - An insider's permissions decide what it may write: a corner's only
//    its own commands, state and faults; the monitor none of those.
//  - A corner with key material that does not hold refuses to start and
//    names the file.
//   secure_bus_test --bin DIR --deploy DIR --out DIR --peer FILE --pki FILE [gtest flags]

#include "process.h"
#include "same_run.h"
#include "sim/report_json.h"
#include "vehicle_processes.h"

#include "suspension/report.pb.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <initializer_list>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace suspension::test {
namespace {

std::string g_peer, g_pki;

// Key material for the sedan, made once per test program by tools/pki
// (each ctest entry is one program: their folders are apart).
std::string security_dir() {
  static const std::string dir = [] {
    const std::string d = g_out + "/pki_" + ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::remove_all(d);
    ChildProcess pki({g_pki, "--config", config_path(), "--out", d}, d + ".log");
    EXPECT_EQ(pki.wait(), 0) << read_file(d + ".log");
    return d;
  }();
  return dir;
}

// Every child from here on runs on the secured profile with that material.
void secure_the_environment() {
  ::setenv("SUSPENSION_DDS_PROFILE", (g_deploy + "/dds/secure.xml").c_str(), 1);
  ::setenv("SUSPENSION_SECURITY_DIR", security_dir().c_str(), 1);
}

// The writers an identity may create: "TOPIC PARTITION" of each created one.
// What a peer with `identity`'s certificate may create: "TOPIC PARTITION"
// of each writer (or reader) its permissions let it create.
struct Allowed {
  std::set<std::string> writers, readers;
};
Allowed endpoints_allowed(const std::string& dir, const std::string& identity) {
  const std::string log = dir + "/try_" + identity + ".log";
  ChildProcess peer({g_peer, "try-endpoints", g_deploy + "/dds/local.xml", "1", security_dir(), identity}, log);
  EXPECT_EQ(peer.wait(), 0) << read_file(log);
  Allowed allowed;
  std::istringstream lines(read_file(log));
  for (std::string line; std::getline(lines, line);) {
    // The peer's line, "TOPIC PARTITION writer created", may share its line
    // with the head of a Fast DDS log line written to stderr at the same
    // moment (a CI run: "...DATA_READER Error] suspension/corner_state FR
    // writer created"): it is the tail from the last topic name on. Fast
    // DDS's own lines naming a topic end otherwise.
    const auto from = line.rfind("suspension/");
    if (from == std::string::npos) continue;
    const std::string said = line.substr(from);
    for (auto [kind, set] : {std::pair{std::string(" writer created"), &allowed.writers},
                             std::pair{std::string(" reader created"), &allowed.readers}}) {
      if (said.size() > kind.size() && said.compare(said.size() - kind.size(), kind.size(), kind) == 0) {
        set->insert(said.substr(0, said.size() - kind.size()));
      }
    }
  }
  return allowed;
}

TEST(SecureBus, LockstepRunReproducesTheInProcessRunWhileAnOutsiderForges) {
  const std::string dir = out_dir("secure_lockstep");
  secure_the_environment();
  const std::string scenario_path = g_deploy + "/scenarios/distributed_check.pb.txt";
  Services services(dir, "lockstep");
  services.start_all();
  // Unsecured: the default profile, as any program that joins the domain.
  ChildProcess outsider({g_peer, "outsider", g_deploy + "/dds/local.xml", "20"}, dir + "/outsider.log");
  // An insider with FR's certificate, naming FL in its commands.
  ChildProcess insider({g_peer, "fl-commands-from-fr", g_deploy + "/dds/local.xml", "5", security_dir(), "corner-FR"},
                       dir + "/insider.log");
  ChildProcess sim({sim_bin(), "--config", config_path(), "--scenario", scenario_path, "--dds", "--clock", "lockstep",
                    "--report", dir + "/dds.json", "--quiet"},
                   dir + "/sim.log");
  ASSERT_EQ(sim.wait(), 0) << read_file(dir + "/sim.log");
  EXPECT_TRUE(services.stop()) << "a service did not shut down cleanly";
  ASSERT_EQ(outsider.wait(), 0) << read_file(dir + "/outsider.log");
  ASSERT_EQ(insider.wait(), 0) << read_file(dir + "/insider.log");
  const std::string said = read_file(dir + "/outsider.log");
  EXPECT_NE(said.find("heard 0, sent "), std::string::npos) << said;
  // Nothing it sent reached a service: nothing refused, nothing from a
  // second writer, in any log.
  EXPECT_NE(services.log("corner_FL").find("0 too early, 0 from a second writer, 0 implausible, 0 commands refused"),
            std::string::npos)
      << services.log("corner_FL");
  // The insider's commands for FL came from FR's partition: refused by the
  // vehicle and the supervisor, named, and never in the loop.
  const std::string refusal = "suspension/damper_command for FL from writer ";
  const std::string why = " in partition FR: refused, not that corner's partition";
  const std::string sim_log = read_file(dir + "/sim.log");
  EXPECT_NE(sim_log.find(refusal), std::string::npos) << sim_log;
  EXPECT_NE(sim_log.find(why), std::string::npos) << sim_log;
  EXPECT_NE(services.log("supervisor").find(why), std::string::npos) << services.log("supervisor");

  report::RunReport dds_report;
  sim::read_json(dir + "/dds.json", dds_report);
  const report::RunReport local = in_process_run(scenario_path);
  expect_same_run(dds_report, local);
  const std::string insider_said = read_file(dir + "/insider.log");
  unsigned long long insider_sent = 0;
  ASSERT_EQ(std::sscanf(insider_said.c_str() + insider_said.find("sent "), "sent %llu", &insider_sent), 1);
  EXPECT_GT(insider_sent, 0u);
  // Every insider command the vehicle took was refused so (some may arrive
  // after the run's end); the outsider's reached nothing.
  EXPECT_GT(dds_report.loop().foreign_commands(), 0u);
  EXPECT_LE(dds_report.loop().foreign_commands(), insider_sent);
  EXPECT_EQ(dds_report.loop().foreign_fault_reports(), 0u);
  std::printf(
      "secured lockstep: %llu samples in %.2f s wall (%.2fx real time), comfort %.6f = %.6f; outsider: %s"
      "insider: %llu FL commands sent from FR's partition, %llu refused by the vehicle\n",
      static_cast<unsigned long long>(dds_report.samples()), dds_report.wall_time_s(), dds_report.real_time_factor(),
      dds_report.vehicle().comfort(), local.vehicle().comfort(), said.c_str(), insider_sent,
      static_cast<unsigned long long>(dds_report.loop().foreign_commands()));
}

// A grant of partition "*" names every partition: a reader of that topic
// may be created in FL's, FR's, the default one or "*".
std::set<std::string> in_every_partition(std::initializer_list<const char*> topics) {
  std::set<std::string> all;
  for (const char* topic : topics) {
    for (const char* partition : {"FL", "FR", "-", "*"}) all.insert(std::string(topic) + " " + partition);
  }
  return all;
}

std::set<std::string> joined(std::set<std::string> a, const std::set<std::string>& b) {
  a.insert(b.begin(), b.end());
  return a;
}

TEST(SecureBus, AnInsiderMayWriteAndReadOnlyWhatItsRoleAllows) {
  const std::string dir = out_dir("secure_insider");
  // FR's certificate: FR's commands, state and faults, nothing of FL's;
  // it reads FR's samples and supervisor commands only: not FL's, and not
  // through "*" either (every partition, FL's among them).
  const Allowed fr = endpoints_allowed(dir, "corner-FR");
  EXPECT_EQ(fr.writers, (std::set<std::string>{"suspension/damper_command FR", "suspension/corner_state FR",
                                               "suspension/corner_fault FR"}));
  EXPECT_EQ(fr.readers, (std::set<std::string>{"suspension/sensor_sample FR", "suspension/supervisor_command FR"}));
  // The monitor's: it writes none of these; it reads every corner's state
  // and faults, and the health.
  const Allowed monitor = endpoints_allowed(dir, "monitor");
  EXPECT_EQ(monitor.writers, std::set<std::string>{});
  EXPECT_EQ(monitor.readers, joined(in_every_partition({"suspension/corner_state", "suspension/corner_fault"}),
                                    {"suspension/vehicle_fault_state -"}));
  // The vehicle's: every corner's samples; it reads commands, states,
  // faults and supervisor commands of every corner, and the health.
  const Allowed vehicle = endpoints_allowed(dir, "vehicle");
  EXPECT_EQ(vehicle.writers, (std::set<std::string>{"suspension/sensor_sample FL", "suspension/sensor_sample FR"}));
  EXPECT_EQ(vehicle.readers, joined(in_every_partition({"suspension/damper_command", "suspension/corner_state",
                                                        "suspension/corner_fault", "suspension/supervisor_command"}),
                                    {"suspension/vehicle_fault_state -"}));
  // The supervisor's: the corners' supervisor commands and the health; it
  // reads every corner's samples, commands, states and faults, and not
  // its own supervisor commands or the health.
  const Allowed supervisor = endpoints_allowed(dir, "supervisor");
  EXPECT_EQ(supervisor.writers,
            (std::set<std::string>{"suspension/supervisor_command FL", "suspension/supervisor_command FR",
                                   "suspension/vehicle_fault_state -"}));
  EXPECT_EQ(supervisor.readers, in_every_partition({"suspension/sensor_sample", "suspension/damper_command",
                                                    "suspension/corner_state", "suspension/corner_fault"}));
  // Another domain's: writes none of these; reads the faults and the health.
  const Allowed other = endpoints_allowed(dir, "other-domain");
  EXPECT_EQ(other.writers, std::set<std::string>{});
  EXPECT_EQ(other.readers,
            joined(in_every_partition({"suspension/corner_fault"}), {"suspension/vehicle_fault_state -"}));
}

TEST(SecureBus, ACornerWithKeyMaterialThatDoesNotHoldRefusesToStartNamingTheFile) {
  const std::string dir = out_dir("secure_refused");
  // FR's identity where FL's should be.
  const std::string swapped = dir + "/pki";
  std::filesystem::copy(security_dir(), swapped, std::filesystem::copy_options::recursive);
  std::filesystem::remove_all(swapped + "/corner-FL");
  std::filesystem::copy(swapped + "/corner-FR", swapped + "/corner-FL", std::filesystem::copy_options::recursive);
  ::setenv("SUSPENSION_DDS_PROFILE", (g_deploy + "/dds/secure.xml").c_str(), 1);
  ::setenv("SUSPENSION_SECURITY_DIR", swapped.c_str(), 1);
  ChildProcess corner({corner_bin(), "--corner", "FL", "--config", config_path(), "--clock", "lockstep"},
                      dir + "/corner_FL.log");
  EXPECT_EQ(corner.wait(), 1) << read_file(dir + "/corner_FL.log");
  EXPECT_NE(read_file(dir + "/corner_FL.log").find("corner-FL/cert.pem' is of 'corner-FR', not of 'corner-FL'"),
            std::string::npos)
      << read_file(dir + "/corner_FL.log");
  // A relative security folder.
  ::setenv("SUSPENSION_SECURITY_DIR", "relative/pki", 1);
  ChildProcess relative({corner_bin(), "--corner", "FL", "--config", config_path(), "--clock", "lockstep"},
                        dir + "/relative.log");
  EXPECT_EQ(relative.wait(), 1);
  EXPECT_NE(read_file(dir + "/relative.log").find("SUSPENSION_SECURITY_DIR must be an absolute path"),
            std::string::npos)
      << read_file(dir + "/relative.log");
  // No security folder at all.
  ::unsetenv("SUSPENSION_SECURITY_DIR");
  ChildProcess unset({corner_bin(), "--corner", "FL", "--config", config_path(), "--clock", "lockstep"},
                     dir + "/unset.log");
  EXPECT_EQ(unset.wait(), 1);
  EXPECT_NE(read_file(dir + "/unset.log").find("${SUSPENSION_SECURITY_DIR} is not set"), std::string::npos)
      << read_file(dir + "/unset.log");
  ::unsetenv("SUSPENSION_DDS_PROFILE");
}

}  // namespace
}  // namespace suspension::test

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  const bool vehicle_flags = suspension::test::take_vehicle_flags(argc, argv);
  suspension::test::g_peer = suspension::test::flag_value(argc, argv, "--peer");
  suspension::test::g_pki = suspension::test::flag_value(argc, argv, "--pki");
  if (!vehicle_flags || suspension::test::g_peer.empty() || suspension::test::g_pki.empty()) {
    std::fprintf(stderr, "usage: secure_bus_test --bin DIR --deploy DIR --out DIR --peer FILE --pki FILE\n");
    return 2;
  }
  return RUN_ALL_TESTS();
}
