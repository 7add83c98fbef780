// Faults found by the supervisor's vehicle-level checks, on the full car in
// the simulator with sensor noise, class C at 20 m/s, fault at FL at 40 s
// (the learning period is 30 s): accelerometer faults by the rigid-body
// redundancy of the four body accelerometers, deflection-sensor and
// mechanical faults by the force balance (vehicle_parity.h); and nothing
// found on fault-free driving. The whole table (20 seeds, an hour) is
// tools/diagnosis-sweeps; this holds its rows on fewer seeds.

#include "config/scenario_config.h"
#include "config/vehicle_config.h"
#include "sim/simulation.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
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
  // (The demo's worn damper, fault[1], made a healthy one.)
  const auto r = run("demo.pb.txt", {"fault[0].type=BODY_MASS_CHANGE", "fault[0].corner=RR", "fault[0].magnitude=100",
                                     "fault[0].ramp_s=2", "fault[1].magnitude=1"});
  EXPECT_FALSE(accelerometer_alarm(r));
  for (const auto& e : r.diagnosis_events()) EXPECT_NE(e.corner(), "vehicle") << e.type() << " at " << e.at_s();
}

// A sensor holding one value is stuck only while the corner moves
// (signal_checks.h). Sensors whose noise lies below their step (the body
// accelerometer's 0.001 m/s^2 under its 0.005, the deflection's 0.01 mm
// under its 0.05) read one value for long stretches between boards: no
// alarm, and the dampers keep their setting (fail-safe would be
// 2000 N s/m). Stuck for real, on class C at 20 m/s, either is isolated
// as stuck and stays confirmed: within 100 ms with the default (dithered)
// sensors and for the quiet accelerometer, after the half-second hold for
// the quiet deflection sensor.
TEST(SignalDiagnosis, AQuietSensorIsNotStuckAndAStuckOneIsIsolatedWithin100ms) {
  std::vector<std::string> quiet;
  for (const char* c : {"FL", "FR", "RL", "RR"}) {
    const std::string corner = std::string("corner[") + c + "].sensors.";
    quiet.push_back(corner + "body_accel.noise_std_mps2=0.001");
    quiet.push_back(corner + "deflection.noise_std_m=0.00001");
  }
  auto passive = quiet;
  passive.insert(passive.end(), {"controller.kind=PASSIVE", "controller.passive_damping_nspm=3000"});
  auto vehicle = config::load_vehicle_config(kDeploy + "/config/sedan.pb.txt", passive);
  ASSERT_TRUE(vehicle.ok()) << config::to_string(vehicle.errors);
  auto scenario = config::load_scenario(kDeploy + "/scenarios/boards_30kmh.pb.txt", {}, &vehicle.value);
  ASSERT_TRUE(scenario.ok());
  sim::Simulation boards(vehicle.value, scenario.value);
  // How long the quiet accelerometer held one value at a stretch: a repeat
  // alone (stuck_samples, 50) would call it stuck.
  int longest_repeat = 0, repeat = 0;
  double last = NAN;
  while (boards.step()) {
    const double a = boards.readings()[0].body_accel_mps2;
    repeat = a == last ? repeat + 1 : 0;
    longest_repeat = std::max(longest_repeat, repeat + 1);
    last = a;
  }
  const auto quiet_report = boards.report();
  EXPECT_GT(longest_repeat, 100) << "the quiet accelerometer should hold one value well past stuck_samples (50)";
  for (const auto& a : quiet_report.false_alarms())
    ADD_FAILURE() << a.corner() << " " << a.type() << " at " << a.at_s();
  for (const auto& c : quiet_report.corners()) {
    EXPECT_DOUBLE_EQ(c.truth().damping_compression_nspm(), 3000) << c.id() << " went to fail-safe";
  }
  std::printf("quiet sensors over boards: the accelerometer held one value up to %d samples, %d alarms\n",
              longest_repeat, quiet_report.false_alarms_size());

  // Stuck for real on class C at 20 m/s.
  for (const bool quiet_sensors : {false, true}) {
    auto car = config::load_vehicle_config(kDeploy + "/config/sedan.pb.txt",
                                           quiet_sensors ? quiet : std::vector<std::string>{});
    ASSERT_TRUE(car.ok());
    for (const std::string channel : {"CHANNEL_BODY_ACCEL", "CHANNEL_DEFLECTION"}) {
      double worst = 0;
      for (int seed = 1; seed <= 3; ++seed) {
        auto stuck = config::load_scenario(kDeploy + "/scenarios/fault_body_accel_offset.pb.txt",
                                           {"fault[0].type=SENSOR_STUCK", "fault[0].channel=" + channel,
                                            "seed=" + std::to_string(seed), "duration_s=45"},
                                           &car.value);
        ASSERT_TRUE(stuck.ok()) << config::to_string(stuck.errors);
        const auto r = sim::Simulation(car.value, stuck.value).run();
        ASSERT_EQ(r.faults_size(), 1);
        const auto& f = r.faults(0);
        // The four accelerometers' rigid-body check may see a stuck one first.
        ASSERT_TRUE(f.has_isolated_at_s()) << channel << " seed " << seed;
        EXPECT_EQ(f.isolated_as(), "SENSOR_STUCK") << channel << " seed " << seed;
        worst = std::max(worst, f.isolated_at_s() - f.injected_at_s());
        EXPECT_EQ(f.final_state(), "CONFIRMED") << channel << " seed " << seed;
        for (const auto& a : r.false_alarms()) ADD_FAILURE() << channel << " seed " << seed << ": " << a.type();
      }
      EXPECT_LE(worst, quiet_sensors && channel == "CHANNEL_DEFLECTION" ? 0.6 : 0.1) << channel;
      std::printf("%s stuck at FL, %s sensors: isolated within %.0f ms in 3 of 3 seeds\n", channel.c_str(),
                  quiet_sensors ? "quiet" : "default", 1e3 * worst);
    }
  }
}

// A deflection-sensor or mechanical fault: detected by the force balance,
// isolated as itself at its corner within `within_s`, nothing else said.
void expect_isolated(const std::string& type, const std::string& magnitude, double within_s) {
  double worst = 0;
  for (int seed = 1; seed <= 3; ++seed) {
    const auto r = run("fault_body_accel_offset.pb.txt", {"fault[0].type=" + type, "fault[0].magnitude=" + magnitude,
                                                          "seed=" + std::to_string(seed), "duration_s=62"});
    ASSERT_EQ(r.faults_size(), 1);
    const auto& f = r.faults(0);
    ASSERT_TRUE(f.has_detected_at_s()) << type << " seed " << seed;
    // The force balance's detection, or its isolation when both come at the same tick.
    EXPECT_TRUE(f.detected_as() == "VEHICLE_PARITY" || f.detected_as() == type) << f.detected_as() << " seed " << seed;
    EXPECT_EQ(f.isolated_as(), type) << type << " seed " << seed;
    ASSERT_TRUE(f.has_isolated_at_s()) << type << " seed " << seed;
    const double delay = f.isolated_at_s() - f.injected_at_s();
    worst = std::max(worst, delay);
    EXPECT_LE(delay, within_s) << type << " seed " << seed;
    EXPECT_EQ(f.final_state(), "CONFIRMED") << type << " seed " << seed << ": the fault is still there at the end";
    for (const auto& a : r.false_alarms())
      ADD_FAILURE() << type << " seed " << seed << ": " << a.corner() << " " << a.type() << " at " << a.at_s();
  }
  std::printf("%s %s at FL: isolated within %.1f s in 3 of 3 seeds, nothing else said\n", type.c_str(),
              magnitude.c_str(), worst);
}

TEST(ForceBalanceDiagnosis, WornDamperFrictionAndWeakSpringIsolatedWithin20s) {
  expect_isolated("DAMPING_CHANGE", "0.7", 20.0);
  expect_isolated("FRICTION_INCREASE", "100", 20.0);
  expect_isolated("SPRING_STIFFNESS_CHANGE", "0.9", 20.0);
}

TEST(ForceBalanceDiagnosis, DeflectionOffsetAndGainIsolatedAtTheirCorner) {
  // No time in the issue; they come within 8 s (the offset is decided once
  // its static force has settled).
  expect_isolated("DEFLECTION_OFFSET", "0.005", 20.0);
  expect_isolated("DEFLECTION_GAIN", "1.2", 20.0);
}

TEST(ForceBalanceDiagnosis, QuietOverALoadManoeuvresAndRoadsOfEveryClass) {
  // 100 kg placed at RR over 2 s (the force balance learns the loaded car
  // again), a lane change and a braking on class C, then class D at 8 m/s
  // with boards: no alarm of any kind.
  auto vehicle = config::load_vehicle_config(kDeploy + "/config/sedan.pb.txt");
  ASSERT_TRUE(vehicle.ok());
  for (const std::string& text :
       {std::string("name: \"load\" duration_s: 200 seed: 300 speed_mps: 20 road { random { road_class: C } }\n"
                    "fault { corner: \"RR\" type: BODY_MASS_CHANGE start_s: 60 magnitude: 100 ramp_s: 2 }\n"
                    "manoeuvre { kind: LANE_CHANGE start_s: 120 duration_s: 3 peak_accel_mps2: 6 }\n"
                    "manoeuvre { kind: BRAKING start_s: 160 duration_s: 2.5 peak_accel_mps2: 6 ramp_s: 0.3 }\n"),
        std::string("name: \"rough\" duration_s: 200 seed: 301 speed_mps: 8 road { random { road_class: D } obstacle "
                    "{ kind: BOARD position_m: 300 height_m: 0.02 length_m: 0.3 spacing_m: 40 count: 30 } }\n")}) {
    const auto scenario = config::parse_scenario(text, "diagnosis_quality_test", {}, &vehicle.value);
    ASSERT_TRUE(scenario.ok()) << config::to_string(scenario.errors);
    const auto r = sim::Simulation(vehicle.value, scenario.value).run();
    for (const auto& a : r.false_alarms())
      ADD_FAILURE() << scenario.value.name() << ": " << a.corner() << " " << a.type() << " at " << a.at_s();
    std::printf("%s: %.0f s fault-free, %d false alarms\n", scenario.value.name().c_str(), r.duration_s(),
                r.false_alarms_size());
  }
}

// Manoeuvres held and fast (issue 21): steady cornering at 3 and 6 m/s^2 on
// the sedan and the van, and lane changes at 40 m/s on the van. Each once
// raised VEHICLE_PARITY: the cornering through the simulator's valve held
// as a staircase (its sampled accelerations were not its motion's), the
// lane changes through M h ay leading the corners' filtered signals.
TEST(ForceBalanceDiagnosis, QuietThroughSteadyCorneringAndFastLaneChanges) {
  const std::string cornering =
      "duration_s: 150 seed: 201 speed_mps: 25 road { random { road_class: B } }\n"
      "manoeuvre { kind: STEADY_CORNERING start_s: 60 duration_s: 15 peak_accel_mps2: 3 ramp_s: 2 }\n"
      "manoeuvre { kind: STEADY_CORNERING start_s: 110 duration_s: 15 peak_accel_mps2: 6 ramp_s: 2 }\n";
  const std::string lane_changes =
      "duration_s: 200 seed: 300 speed_mps: 40 road { random { road_class: A } }\n"
      "manoeuvre { kind: LANE_CHANGE start_s: 60 duration_s: 3 peak_accel_mps2: 5 }\n"
      "manoeuvre { kind: LANE_CHANGE start_s: 180 duration_s: 3 peak_accel_mps2: 5 }\n";
  const struct {
    const char* config;
    std::string scenario;
  } runs[] = {{"sedan", "name: \"cornering\" " + cornering},
              {"van6", "name: \"cornering\" " + cornering},
              {"van6", "name: \"lane_changes\" " + lane_changes}};
  for (const auto& run : runs) {
    auto vehicle = config::load_vehicle_config(kDeploy + "/config/" + run.config + ".pb.txt");
    ASSERT_TRUE(vehicle.ok());
    const auto scenario = config::parse_scenario(run.scenario, "diagnosis_quality_test", {}, &vehicle.value);
    ASSERT_TRUE(scenario.ok()) << config::to_string(scenario.errors);
    const auto r = sim::Simulation(vehicle.value, scenario.value).run();
    for (const auto& a : r.false_alarms())
      ADD_FAILURE() << run.config << " " << scenario.value.name() << ": " << a.corner() << " " << a.type() << " at "
                    << a.at_s();
    std::printf("%s %s: %.0f s fault-free, %d false alarms\n", run.config, scenario.value.name().c_str(),
                r.duration_s(), r.false_alarms_size());
  }
}

// The car within its stated tolerance, from 0 s (as tools/diagnosis-sweeps):
// the body 10 % heavier (spread over the corners), every damper +6 %, the
// last corner's spring -4 %.
std::string within_tolerance(const config::VehicleConfig& vehicle) {
  const auto& corners = vehicle.corner();
  const double load_kg = 0.1 * vehicle.body().mass_kg() / corners.size();
  std::string text;
  for (const auto& c : corners) {
    text += "fault { corner: \"" + c.id() + "\" type: DAMPING_CHANGE start_s: 0 magnitude: 1.06 }\n";
    text += "fault { corner: \"" + c.id() +
            "\" type: BODY_MASS_CHANGE start_s: 0 magnitude: " + std::to_string(load_kg) + " }\n";
  }
  return text + "fault { corner: \"" + corners.rbegin()->id() +
         "\" type: SPRING_STIFFNESS_CHANGE start_s: 0 magnitude: 0.96 }\n";
}

// The car off its configuration within the stated tolerance (the body
// +10 %, one spring -4 %, every damper +6 %, from 0 s; as
// tools/diagnosis-sweeps makes it), through a minute's curve at 4 m/s^2 on
// the van and the SUV and a 25 s one on the sedan: every diagnosis event is
// a false alarm. Before the parts' tolerance was read as the car's (a
// residual a part within it explains as well is no fault; a fit just
// outside it by less than its uncertainty is at its edge), the van and the
// SUV raised VEHICLE_PARITY 12-15 s into the curve, UNKNOWN_FAULT 10 s
// later, and the sedan VEHICLE_PARITY at 10 s, before its curve.
TEST(ForceBalanceDiagnosis, QuietOnACarWithinItsToleranceThroughLongCurves) {
  const struct {
    const char* config;
    double duration_s, curve_start_s, curve_s;
  } runs[] = {{"sedan", 450, 30, 25}, {"van6", 130, 60, 60}, {"suv", 130, 60, 60}};
  for (const auto& run : runs) {
    auto vehicle = config::load_vehicle_config(kDeploy + "/config/" + run.config + ".pb.txt");
    ASSERT_TRUE(vehicle.ok());
    char head[256];
    std::snprintf(head, sizeof head,
                  "name: \"curve\" duration_s: %g seed: 105 speed_mps: 30 road { random { road_class: A } }\n"
                  "manoeuvre { kind: STEADY_CORNERING start_s: %g duration_s: %g peak_accel_mps2: 4 ramp_s: 5 }\n",
                  run.duration_s, run.curve_start_s, run.curve_s);
    const std::string text = head + within_tolerance(vehicle.value);
    const auto scenario = config::parse_scenario(text, "diagnosis_quality_test", {}, &vehicle.value);
    ASSERT_TRUE(scenario.ok()) << config::to_string(scenario.errors);
    const auto r = sim::Simulation(vehicle.value, scenario.value).run();
    for (const auto& e : r.diagnosis_events())
      ADD_FAILURE() << run.config << ": " << e.corner() << " " << e.type() << " at " << e.at_s();
    std::printf("%s within tolerance: %.0f s, %d diagnosis events\n", run.config, r.duration_s(),
                r.diagnosis_events_size());
  }
}

// SIGNAL_RANGE where the corner's travel truly reached its deflection
// sensor's full scale: what the sensor says, not a false alarm (an unknown
// corner is not).
template <class Report, class Event>
bool out_of_range_truly(const config::VehicleConfig& vehicle, const Report& r, const Event& e) {
  if (e.type() != "SIGNAL_RANGE") return false;
  const auto& corners = vehicle.corner();
  const auto c = std::find_if(corners.begin(), corners.end(), [&](const auto& k) { return k.id() == e.corner(); });
  const auto t =
      std::find_if(r.corners().begin(), r.corners().end(), [&](const auto& k) { return k.id() == e.corner(); });
  return c != corners.end() && t != r.corners().end() &&
         t->travel_max_m() >= 0.995 * c->sensors().deflection().full_scale_m();
}

// The residual's own power is no symptom where a part within its tolerance
// explains it: the van within its tolerance (as above), loaded with 100 kg
// at RR, through a 6 m/s^2 lane change. Before the energy was read less the
// within-tolerance fit, seed 302 (tools/diagnosis-sweeps, fault-free run
// "+100 kg at RR" of the van within tolerance) said VEHICLE_PARITY 4.6 s
// into the lane change, with nothing beyond a tolerance significant.
TEST(ForceBalanceDiagnosis, QuietOnALoadedVanWithinItsToleranceThroughALaneChange) {
  auto vehicle = config::load_vehicle_config(kDeploy + "/config/van6.pb.txt");
  ASSERT_TRUE(vehicle.ok());
  const std::string tolerance = within_tolerance(vehicle.value);
  for (const int seed : {302, 303, 304}) {
    const std::string text = "name: \"loaded van\" duration_s: 480 seed: " + std::to_string(seed) +
                             " speed_mps: 20 road { random { road_class: C } }\n"
                             "fault { corner: \"RR\" type: BODY_MASS_CHANGE start_s: 300 magnitude: 100 ramp_s: 2 }\n"
                             "manoeuvre { kind: LANE_CHANGE start_s: 450 duration_s: 3 peak_accel_mps2: 6 }\n" +
                             tolerance;
    const auto scenario = config::parse_scenario(text, "diagnosis_quality_test", {}, &vehicle.value);
    ASSERT_TRUE(scenario.ok()) << config::to_string(scenario.errors);
    const auto r = sim::Simulation(vehicle.value, scenario.value).run();
    for (const auto& e : r.diagnosis_events()) {
      // A deflection sensor at its full scale is out of its range, and so
      // said: seed 303 swings RL to 0.1256 m in the lane change (0.12 m).
      if (out_of_range_truly(vehicle.value, r, e)) continue;
      ADD_FAILURE() << "seed " << seed << ": " << e.corner() << " " << e.type() << " at " << e.at_s();
    }
    std::printf("loaded van within tolerance, seed %d: %.0f s, %d diagnosis events\n", seed, r.duration_s(),
                r.diagnosis_events_size());
  }
}

// The other springs within their tolerance together explain what one
// spring fitted alone beyond its tolerance does: the van within its
// tolerance (as above) through a 5 m/s^2 lane change at 40 m/s and a curve
// braked into at 20 m/s (the sweeps' fault-free runs of the lane changes
// and of the combined manoeuvres, 75 s of them). Before the other springs
// were fitted together, the ML spring fitted alone at +11 % scored 26-156
// above the best single part within its tolerance: SPRING_STIFFNESS_CHANGE
// and VEHICLE_PARITY at ML, 4.4-4.5 s after the lane change on seeds 100
// and 107, 10.4-10.6 s into the braked curve on seeds 109 and 112.
TEST(ForceBalanceDiagnosis, QuietOnAVanWithinItsToleranceThroughLaneChangesAndBrakedCurves) {
  auto vehicle = config::load_vehicle_config(kDeploy + "/config/van6.pb.txt");
  ASSERT_TRUE(vehicle.ok());
  const std::string tolerance = within_tolerance(vehicle.value);
  const std::string lane_change =
      " speed_mps: 40 road { random { road_class: A } }\n"
      "manoeuvre { kind: LANE_CHANGE start_s: 60 duration_s: 3 peak_accel_mps2: 5 }\n";
  const std::string braked_curve =
      " speed_mps: 20 road { random { road_class: C } }\n"
      "manoeuvre { kind: BRAKING start_s: 50 duration_s: 3 peak_accel_mps2: 4 ramp_s: 0.5 }\n"
      "manoeuvre { kind: STEADY_CORNERING start_s: 51.5 duration_s: 10 peak_accel_mps2: 4 ramp_s: 1.5 }\n"
      "manoeuvre { kind: ACCELERATION start_s: 60 duration_s: 4.5 peak_accel_mps2: 2.5 ramp_s: 0.5 }\n";
  const struct {
    int seed;
    const std::string& manoeuvres;
  } runs[] = {{100, lane_change}, {107, lane_change}, {109, braked_curve}, {112, braked_curve}};
  for (const auto& run : runs) {
    const std::string text =
        "name: \"van within tolerance\" duration_s: 75 seed: " + std::to_string(run.seed) + run.manoeuvres + tolerance;
    const auto scenario = config::parse_scenario(text, "diagnosis_quality_test", {}, &vehicle.value);
    ASSERT_TRUE(scenario.ok()) << config::to_string(scenario.errors);
    const auto r = sim::Simulation(vehicle.value, scenario.value).run();
    for (const auto& e : r.diagnosis_events())
      ADD_FAILURE() << "seed " << run.seed << ": " << e.corner() << " " << e.type() << " at " << e.at_s();
    std::printf("van within tolerance, seed %d: %.0f s, %d diagnosis events\n", run.seed, r.duration_s(),
                r.diagnosis_events_size());
  }
}

// A corner out (its sensor past its range) was known only after its first
// clipped samples had been tested: the tests start again once it is back.
// The van within its tolerance on the road of the sweeps' quarter hour of
// combined manoeuvres (seed 106; a seed's road depends on the run's
// length), with their first two rounds: in the lane change while braking
// at 100.5 s FR's deflection clips at 0.12 m, a residual of 40 times the
// noise in the last tests before SIGNAL_RANGE held them; before they
// restarted, they resumed at 108.1 s with that in their memory and said
// VEHICLE_PARITY at 109.1 s. What the sensors truly say (SIGNAL_RANGE,
// the travel at full scale) is no false alarm.
TEST(ForceBalanceDiagnosis, TestsStartAgainAfterACornerWasOut) {
  auto vehicle = config::load_vehicle_config(kDeploy + "/config/van6.pb.txt");
  ASSERT_TRUE(vehicle.ok());
  std::string text =
      "name: \"combined\" duration_s: 900 seed: 106 road { random { road_class: C } } speed_mps: 20\n"
      "manoeuvre { kind: BRAKING start_s: 50 duration_s: 3 peak_accel_mps2: 4 ramp_s: 0.5 }\n"
      "manoeuvre { kind: STEADY_CORNERING start_s: 51.5 duration_s: 10 peak_accel_mps2: 4 ramp_s: 1.5 }\n"
      "manoeuvre { kind: ACCELERATION start_s: 60 duration_s: 4.5 peak_accel_mps2: 2.5 ramp_s: 0.5 }\n"
      "manoeuvre { kind: BRAKING start_s: 100 duration_s: 4 peak_accel_mps2: 3 ramp_s: 0.5 }\n"
      "manoeuvre { kind: LANE_CHANGE start_s: 100.5 duration_s: 3 peak_accel_mps2: 4 }\n"
      "manoeuvre { kind: ACCELERATION start_s: 106 duration_s: 4.7 peak_accel_mps2: 2.5 ramp_s: 0.5 }\n";
  text += within_tolerance(vehicle.value);
  const auto scenario = config::parse_scenario(text, "diagnosis_quality_test", {}, &vehicle.value);
  ASSERT_TRUE(scenario.ok()) << config::to_string(scenario.errors);
  const auto r = sim::Simulation(vehicle.value, scenario.value).run();
  int out_of_range = 0;
  for (const auto& e : r.diagnosis_events()) {
    if (out_of_range_truly(vehicle.value, r, e)) {
      ++out_of_range;
      continue;
    }
    ADD_FAILURE() << e.corner() << " " << e.type() << " at " << e.at_s();
  }
  EXPECT_GT(out_of_range, 0);  // the corner was out, or this tests nothing
  std::printf("van within tolerance, combined: %.0f s, %d diagnosis events, %d out of range\n", r.duration_s(),
              r.diagnosis_events_size(), out_of_range);
}

// A corner's samples missing for a while (its sensor link, its ECU): the
// supervisor holds at most five lost samples, then has nothing of that
// corner. What the vehicle-level checks saw before and after the gap is
// no fault. Class C at 20 m/s, the gap at 40 s.
sim::Simulation simulation_with_gap(const std::string& config, int seed, const std::string& corner, double gap_s) {
  const auto vehicle = config::load_vehicle_config(kDeploy + "/config/" + config + ".pb.txt");
  EXPECT_TRUE(vehicle.ok());
  const std::string text =
      "name: \"gap\" duration_s: 60 seed: " + std::to_string(seed) +
      " speed_mps: 20 road { random { road_class: C } }\n"
      "fault { corner: \"" +
      corner + "\" type: SENSOR_DROPOUT channel: CHANNEL_DEFLECTION start_s: 40 end_s: " + std::to_string(40 + gap_s) +
      " magnitude: 1 }";
  const auto scenario = config::parse_scenario(text, "diagnosis_quality_test", {}, &vehicle.value);
  EXPECT_TRUE(scenario.ok()) << config::to_string(scenario.errors);
  return sim::Simulation(vehicle.value, scenario.value);
}

report::RunReport run_with_gap(const std::string& config, int seed, const std::string& corner, double gap_s) {
  return simulation_with_gap(config, seed, corner, gap_s).run();
}

TEST(VehicleDiagnosis, ACornersSamplesMissingFor20msRaiseNothing) {
  // Before the force balance counted the valves' unheard demands on every
  // sample and started its tests again after samples it could not use,
  // 13 of these 24 runs raised VEHICLE_PARITY about 1 s after the gap.
  int runs = 0;
  for (const std::string config : {"sedan", "suv", "van6"}) {
    for (int seed = 1; seed <= 4; ++seed) {
      for (const std::string corner : {"FL", "RR"}) {
        const auto r = run_with_gap(config, seed, corner, 0.02);
        ++runs;
        for (const auto& a : r.false_alarms()) {
          ADD_FAILURE() << config << " seed " << seed << " gap at " << corner << ": " << a.corner() << " " << a.type()
                        << " at " << a.at_s();
        }
      }
    }
  }
  std::printf("a 20 ms gap of one corner's samples: %d runs\n", runs);
}

TEST(VehicleDiagnosis, TheForceBalanceSaysWhyAndWhenItsTestsStartAgain) {
  // What the supervisor logs when its force balance decides nothing for a
  // while: the tests started again after the samples it could not use,
  // for as long as they were missing beyond the supervisor's five held
  // samples, and from when they test and are conclusive again.
  for (const double gap_s : {0.02, 2.0}) {
    auto simulation = simulation_with_gap("sedan", 3, "RR", gap_s);
    simulation.run();
    const auto& restarts = simulation.in_process().supervisor().vehicle_parity().test_restarts();
    EXPECT_EQ(restarts.count, 1u) << "gap " << gap_s << " s";
    EXPECT_EQ(restarts.last_cause, supervisor::VehicleParity::RestartCause::kSamplesBack);
    // At the gap's end, or as the corner is back (a long gap loses it: the
    // hold lasts until the supervisor hears its state again, 21 ms after
    // a 2 s gap here).
    EXPECT_GE(restarts.last_at_s, 40 + gap_s) << "gap " << gap_s << " s";
    EXPECT_LT(restarts.last_at_s, 40 + gap_s + 0.05) << "gap " << gap_s << " s";
    EXPECT_GT(restarts.last_hold_s, gap_s - 0.01) << "gap " << gap_s << " s";
    EXPECT_LT(restarts.last_hold_s, gap_s + 0.05) << "gap " << gap_s << " s";
    std::printf(
        "a %.2f s gap at RR: the tests started again at %.3f s after %.3f s, testing from %.3f s, conclusive "
        "from %.3f s\n",
        gap_s, restarts.last_at_s, restarts.last_hold_s, restarts.tests_from_s, restarts.conclusive_from_s);
    EXPECT_GT(restarts.tests_from_s, restarts.last_at_s);
    EXPECT_GT(restarts.conclusive_from_s, restarts.tests_from_s);
  }
}

TEST(VehicleDiagnosis, ACornersSamplesMissingFor5sIsolateNoAccelerometer) {
  // Held samples moved the accelerometer redundancy by the acceleration's
  // change, and the residual then froze over the gap: ACCEL_CONSISTENCY at
  // FR 30 ms into it and BODY_ACCEL_GAIN as the samples came back (seed 5).
  for (int seed = 1; seed <= 5; ++seed) {
    const auto r = run_with_gap("sedan", seed, "FR", 5.0);
    for (const auto& e : r.diagnosis_events()) {
      EXPECT_NE(e.type(), "ACCEL_CONSISTENCY") << "seed " << seed << " " << e.corner() << " at " << e.at_s();
      EXPECT_NE(e.type(), "BODY_ACCEL_GAIN") << "seed " << seed << " " << e.corner() << " at " << e.at_s();
      EXPECT_NE(e.type(), "BODY_ACCEL_OFFSET") << "seed " << seed << " " << e.corner() << " at " << e.at_s();
    }
  }
}

TEST(ForceBalanceDiagnosis, AConfirmedFaultStaysWhileALoadIsLearnedAgain) {
  // A worn RR damper from 0 s, found from the configuration within 7 s; 80 kg
  // placed at FR at 20 s, which the force balance learns again. The damper
  // stays confirmed through it. (Before, it healed while the load was
  // learned and was confirmed again at 42-45 s, in 6 of 6 seeds.)
  const auto vehicle = config::load_vehicle_config(kDeploy + "/config/sedan.pb.txt");
  ASSERT_TRUE(vehicle.ok());
  for (int seed = 1; seed <= 3; ++seed) {
    const std::string text = "name: \"worn damper, then a load\" duration_s: 60 seed: " + std::to_string(seed) +
                             " speed_mps: 20 road { random { road_class: C } }\n"
                             "fault { corner: \"RR\" type: DAMPING_CHANGE start_s: 0 magnitude: 0.6 }\n"
                             "fault { corner: \"FR\" type: BODY_MASS_CHANGE start_s: 20 magnitude: 80 }";
    const auto scenario = config::parse_scenario(text, "diagnosis_quality_test", {}, &vehicle.value);
    ASSERT_TRUE(scenario.ok()) << config::to_string(scenario.errors);
    const auto r = sim::Simulation(vehicle.value, scenario.value).run();
    ASSERT_EQ(r.faults_size(), 2);
    EXPECT_EQ(r.faults(0).isolated_as(), "DAMPING_CHANGE") << "seed " << seed;
    EXPECT_LT(r.faults(0).isolated_at_s(), 10.0) << "seed " << seed;
    EXPECT_EQ(r.faults(0).final_state(), "CONFIRMED") << "seed " << seed;
    int confirmations = 0;
    for (const auto& e : r.diagnosis_events()) {
      if (e.corner() == "RR" && e.type() == "DAMPING_CHANGE") ++confirmations;
    }
    EXPECT_EQ(confirmations, 1) << "seed " << seed << ": the damper healed and was found again";
    EXPECT_EQ(r.false_alarms_size(), 0) << "seed " << seed;
  }
}

// A restart keeps what was learned (issue 21, persistence): a sedan learns
// on one drive (class C, 20 m/s, seed 11) and saves its services'
// snapshots; later drives on other roads (seeds 12-14) restore them and a
// fault present from 1 s, which a first start learns as the reference and
// never finds, is isolated as itself at its corner, with nothing else said.
class RestartedDiagnosis : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ =
        new std::string(std::filesystem::temp_directory_path() / ("restarted_diagnosis_" + std::to_string(::getpid())));
    std::filesystem::create_directories(*dir_);
    const auto r =
        drive("name: \"learn\" duration_s: 60 seed: 11 speed_mps: 20 road { random { road_class: C } }", "", *dir_);
    for (const auto& a : r.false_alarms()) ADD_FAILURE() << "learning drive: " << a.corner() << " " << a.type();
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete dir_;
  }
  static report::RunReport drive(const std::string& text, const std::string& restore_from,
                                 const std::string& save_to = "", const std::string& config = "sedan") {
    auto vehicle = config::load_vehicle_config(kDeploy + "/config/" + config + ".pb.txt");
    EXPECT_TRUE(vehicle.ok());
    const auto scenario = config::parse_scenario(text, "diagnosis_quality_test", {}, &vehicle.value);
    EXPECT_TRUE(scenario.ok()) << config::to_string(scenario.errors);
    sim::SimOptions options;
    options.restore_from_dir = restore_from;
    options.save_to_dir = save_to;
    return sim::Simulation(vehicle.value, scenario.value, options).run();
  }
  static std::string* dir_;
};
std::string* RestartedDiagnosis::dir_ = nullptr;

TEST_F(RestartedDiagnosis, EveryPartIsRestoredAndAFaultFreeDriveSaysNothing) {
  const auto r =
      drive("name: \"later\" duration_s: 30 seed: 12 speed_mps: 20 road { random { road_class: C } }", *dir_);
  ASSERT_EQ(r.restored_size(), 4 * 2 + 2);
  for (const auto& line : r.restored()) EXPECT_NE(line.find(": restored"), std::string::npos) << line;
  for (const auto& e : r.diagnosis_events()) ADD_FAILURE() << e.corner() << " " << e.type() << " at " << e.at_s();
}

TEST_F(RestartedDiagnosis, AFaultPresentFromTheStartIsIsolatedAsItself) {
  struct Case {
    const char* type;
    const char* magnitude;
    int seed;
  };
  for (const Case c : {Case{"DAMPING_CHANGE", "0.7", 12}, Case{"FRICTION_INCREASE", "100", 13},
                       Case{"SPRING_STIFFNESS_CHANGE", "0.9", 14}}) {
    const std::string text = "name: \"faulty\" duration_s: 25 seed: " + std::to_string(c.seed) +
                             " speed_mps: 20 road { random { road_class: C } }\n"
                             "fault { corner: \"RR\" type: " +
                             c.type + " start_s: 1 magnitude: " + c.magnitude + " }";
    const auto restored = drive(text, *dir_);
    ASSERT_EQ(restored.faults_size(), 1);
    const auto& f = restored.faults(0);
    EXPECT_EQ(f.isolated_as(), c.type) << "restored, " << c.type;
    ASSERT_TRUE(f.has_isolated_at_s()) << "restored, " << c.type;
    // The issue-6 time, from the injection (the references are there at once).
    EXPECT_LE(f.isolated_at_s() - f.injected_at_s(), 20.0) << c.type;
    for (const auto& a : restored.false_alarms())
      ADD_FAILURE() << "restored, " << c.type << ": " << a.corner() << " " << a.type() << " at " << a.at_s();
    // A first start finds a damper or friction outside its tolerance
    // against the configuration once the force balance has identified the
    // body (diagnosis.force_balance_learn_period_s, 5 s). A spring it does
    // not identify: from the start it is found only sometimes
    // (docs/diagnosis.md, "Nominal references"), so it is not held here.
    const auto first = drive(text, "");
    ASSERT_EQ(first.faults_size(), 1);
    const auto& g = first.faults(0);
    const bool identified_part = std::string(c.type) != "SPRING_STIFFNESS_CHANGE";
    if (identified_part) {
      EXPECT_EQ(g.isolated_as(), c.type) << "first start, " << c.type;
      ASSERT_TRUE(g.has_isolated_at_s()) << "first start, " << c.type;
      EXPECT_LE(g.isolated_at_s() - 5.0, 5.0) << c.type;
      for (const auto& a : first.false_alarms())
        ADD_FAILURE() << "first start, " << c.type << ": " << a.corner() << " " << a.type() << " at " << a.at_s();
    }
    std::printf("%s %s at RR from 1 s: isolated after %.1f s with the restored references; at a first start %s%.1f s\n",
                c.type, c.magnitude, f.isolated_at_s() - f.injected_at_s(), g.has_isolated_at_s() ? "at " : "never, ",
                g.has_isolated_at_s() ? g.isolated_at_s() : 0.0);
  }
}

TEST_F(RestartedDiagnosis, AnotherVehiclesSnapshotsAreRefusedAndItLearnsAsAtAFirstStart) {
  const auto r =
      drive("name: \"van\" duration_s: 5 seed: 15 speed_mps: 20 road { random { road_class: C } }", *dir_, "", "van6");
  ASSERT_GT(r.restored_size(), 0);
  for (const auto& line : r.restored()) EXPECT_EQ(line.find(": restored"), std::string::npos) << line;
  bool named = false;
  for (const auto& line : r.restored()) {
    named |= line.find("supervisor: nothing restored") != std::string::npos ||
             line.find("saved for the corners [FL FR RL RR]") != std::string::npos;
  }
  EXPECT_TRUE(named) << "the supervisor's refusal says why";
}

}  // namespace
}  // namespace suspension
