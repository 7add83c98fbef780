// Accelerometer faults found by the vehicle-level check (the supervisor's
// rigid-body redundancy over the four body accelerometers), on the full car
// in the simulator with sensor noise, class C at 20 m/s, fault at FL at 40 s
// (the learning period is 30 s); and nothing found on fault-free driving.
// The whole table is tools/diagnosis-sweeps; this holds its accelerometer rows.

#include "config/scenario_config.h"
#include "config/vehicle_config.h"
#include "sim/simulation.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

namespace suspension {
namespace {

const std::string kDeploy = SUSPENSION_DEPLOY_DIR;

report::RunReport run(const std::string& scenario_file, const std::vector<std::string>& scenario_sets) {
  const auto vehicle = config::load_vehicle_config(kDeploy + "/config/sedan.pb.txt");
  EXPECT_TRUE(vehicle.ok());
  auto scenario = config::load_scenario(kDeploy + "/scenarios/" + scenario_file, scenario_sets, &vehicle.value);
  EXPECT_TRUE(scenario.ok()) << config::to_string(scenario.errors);
  return sim::Simulation(vehicle.value, scenario.value).run();
}

bool accelerometer_alarm(const report::RunReport& r) {
  for (const auto& a : r.false_alarms()) {
    if (a.corner() == "vehicle" || a.type() == "ACCEL_CONSISTENCY" || a.type() == "BODY_ACCEL_OFFSET" ||
        a.type() == "BODY_ACCEL_GAIN") {
      return true;
    }
  }
  return false;
}

void expect_found(const std::string& type, const std::string& magnitude, double within_s) {
  double worst = 0;
  for (int seed = 1; seed <= 5; ++seed) {
    const auto r = run("fault_body_accel_offset.pb.txt",
                       {"fault[0].type=" + type, "fault[0].magnitude=" + magnitude, "seed=" + std::to_string(seed)});
    ASSERT_EQ(r.faults_size(), 1);
    const auto& f = r.faults(0);
    ASSERT_TRUE(f.has_detected_at_s()) << type << " seed " << seed;
    const double delay = f.detected_at_s() - f.injected_at_s();
    worst = std::max(worst, delay);
    EXPECT_LE(delay, within_s) << type << " seed " << seed;
    EXPECT_EQ(f.isolated_as(), type) << "seed " << seed;
    EXPECT_EQ(f.final_state(), "CONFIRMED") << type << " seed " << seed << ": the sensor is still faulty at the end";
    EXPECT_FALSE(accelerometer_alarm(r)) << "seed " << seed;
  }
  std::printf("%s %s at FL: detected within %.0f ms in 5 of 5 seeds, isolated as itself\n", type.c_str(),
              magnitude.c_str(), 1e3 * worst);
}

TEST(AccelerometerDiagnosis, OffsetOfThreePercentFullScaleFoundWithin50ms) {
  expect_found("BODY_ACCEL_OFFSET", "0.6", 0.05);
  expect_found("BODY_ACCEL_OFFSET", "-0.6", 0.05);
}

TEST(AccelerometerDiagnosis, GainOfTwentyPercentFoundWithin3s) {
  expect_found("BODY_ACCEL_GAIN", "1.2", 3.0);
}

TEST(AccelerometerDiagnosis, QuietOnFaultFreeDrivingWithManoeuvresBoardsAndALoad) {
  // Lane changes, braking, boards and a load change: the rigid-body check
  // must not mistake any of them for a sensor.
  const auto r = run("demo.pb.txt", {"fault[0].type=BODY_MASS_CHANGE", "fault[0].corner=RR", "fault[0].magnitude=100",
                                     "fault[0].ramp_s=2"});
  EXPECT_FALSE(accelerometer_alarm(r));
  for (const auto& e : r.diagnosis_events()) EXPECT_NE(e.corner(), "vehicle") << e.type() << " at " << e.at_s();
}

}  // namespace
}  // namespace suspension
