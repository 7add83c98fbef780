// The simulator: every shipped scenario runs on both vehicles, runs are
// reproducible, lift-off is reported, rear wheels follow the front, the
// passive conflict curve has its shape, and each injected fault changes the
// signals as specified from its start time (and not before).

#include "config/scenario_config.h"
#include "config/vehicle_config.h"
#include "corner/snapshot/corner_snapshot_file.h"
#include "sim/conflict.h"
#include "sim/report_json.h"
#include "sim/simulation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numeric>

namespace suspension::sim {
namespace {

const std::string kDeploy = SUSPENSION_DEPLOY_DIR;

// The plant's tests run the passive suspension: a controller in the loop
// would answer a fault and blur what the fault itself does.
config::VehicleConfig vehicle(const std::string& name = "sedan") {
  auto loaded = config::load_vehicle_config(kDeploy + "/config/" + name + ".pb.txt", {"controller.kind=PASSIVE"});
  EXPECT_TRUE(loaded.ok()) << config::to_string(loaded.errors);
  return loaded.value;
}

config::Scenario scenario_file(const std::string& name, const std::vector<std::string>& overrides = {}) {
  auto loaded = config::load_scenario(kDeploy + "/scenarios/" + name + ".pb.txt", overrides);
  EXPECT_TRUE(loaded.ok()) << config::to_string(loaded.errors);
  return loaded.value;
}

config::Scenario scenario_text(const std::string& text) {
  auto loaded = config::parse_scenario(text, "test.pb.txt");
  EXPECT_TRUE(loaded.ok()) << config::to_string(loaded.errors);
  return loaded.value;
}

TEST(Simulator, EveryShippedScenarioRunsOnBothVehicles) {
  int count = 0;
  for (const char* name : {"sedan", "van6"}) {
    const auto v = vehicle(name);
    for (const auto& entry : std::filesystem::directory_iterator(kDeploy + "/scenarios")) {
      auto s = config::load_scenario(entry.path().string(), {}, &v);
      ASSERT_TRUE(s.ok()) << config::to_string(s.errors);
      // Shortened, but long enough for every injected fault to start.
      double duration = 12;
      for (const auto& f : s.value.fault()) duration = std::max(duration, f.start_s() + 2);
      s.value.set_duration_s(std::min(duration, s.value.duration_s()));
      s.value.set_warmup_s(0.5);
      Simulation simulation(v, s.value);
      const auto r = simulation.run();
      EXPECT_EQ(r.corners_size(), v.corner_size()) << entry.path();
      EXPECT_EQ(r.samples(), static_cast<std::uint64_t>(std::llround(s.value.duration_s() * 1000)));
      EXPECT_TRUE(std::isfinite(r.vehicle().comfort()) && r.vehicle().comfort() >= 0) << entry.path();
      EXPECT_TRUE(std::isfinite(r.vehicle().safety()) && r.vehicle().safety() >= 0) << entry.path();
      ++count;
    }
  }
  EXPECT_GE(count, 2 * 9);
}

TEST(Simulator, SameSeedSameReportOtherSeedOtherRoad) {
  const auto v = vehicle();
  const auto a = Simulation(v, scenario_file("iso_c_20mps", {"duration_s=5"})).run();
  const auto b = Simulation(v, scenario_file("iso_c_20mps", {"duration_s=5"})).run();
  const auto c = Simulation(v, scenario_file("iso_c_20mps", {"duration_s=5", "seed=2"})).run();
  EXPECT_EQ(a.vehicle().comfort(), b.vehicle().comfort());
  EXPECT_EQ(a.corners(2).travel_max_m(), b.corners(2).travel_max_m());
  EXPECT_NE(a.vehicle().comfort(), c.vehicle().comfort());
}

TEST(Simulator, RoughRoadMetricsGrowWithRoadClassAndSpeed) {
  const auto v = vehicle();
  const auto b = Simulation(v, scenario_file("iso_b_10mps", {"duration_s=20"})).run();
  const auto c = Simulation(v, scenario_file("iso_c_20mps", {"duration_s=20"})).run();
  const auto d = Simulation(v, scenario_file("iso_d_30mps", {"duration_s=20"})).run();
  EXPECT_LT(b.vehicle().comfort(), c.vehicle().comfort());
  EXPECT_LT(c.vehicle().comfort(), d.vehicle().comfort());
  EXPECT_LT(b.vehicle().safety(), c.vehicle().safety());
  EXPECT_LT(c.vehicle().safety(), d.vehicle().safety());
}

TEST(Simulator, LargeBumpLiftsTheWheelsOfItsTrackAndTheReportShowsIt) {
  const auto v = vehicle();
  const auto r = Simulation(v, scenario_file("large_bump")).run();
  for (int i : {0, 2}) {  // FL, RL: the bump is on the left track
    EXPECT_GT(r.corners(i).lift_off_s(), 0.0) << r.corners(i).id();
    EXPECT_GE(r.corners(i).lift_off_events(), 1u) << r.corners(i).id();
  }
  for (int i : {1, 3}) EXPECT_EQ(r.corners(i).lift_off_s(), 0.0) << r.corners(i).id();
  const auto smooth = Simulation(v, scenario_file("iso_b_10mps", {"duration_s=10"})).run();
  for (const auto& c : smooth.corners()) EXPECT_EQ(c.lift_off_events(), 0u) << c.id();
}

TEST(Simulator, RearWheelsFollowTheFrontWithTheWheelbaseDelay) {
  const auto v = vehicle();
  Simulation simulation(v, scenario_file("iso_c_20mps", {"duration_s=4"}));
  std::vector<double> front, rear;
  while (simulation.step()) {
    front.push_back(simulation.car().corner(0).road_m);
    rear.push_back(simulation.car().corner(2).road_m);
  }
  // Best-matching delay in samples: wheelbase 2.7 m at 20 m/s = 135 ms.
  int best = 0;
  double best_error = 1e9;
  for (int lag = 100; lag <= 170; ++lag) {
    double error = 0;
    for (std::size_t k = 200; k < front.size(); ++k)
      error += std::abs(rear[k] - front[k - static_cast<std::size_t>(lag)]);
    if (error < best_error) {
      best_error = error;
      best = lag;
    }
  }
  EXPECT_EQ(best, 135);
  EXPECT_LT(best_error / static_cast<double>(front.size()), 1e-6);
}

TEST(Simulator, PassiveConflictCurveHasTheConflict) {
  const auto v = vehicle();
  ConflictOptions options;
  options.points = 7;
  const auto r = passive_conflict_curve(v, scenario_file("iso_c_20mps", {"duration_s=15"}), options);
  ASSERT_EQ(r.passive_curve_size(), 7);
  const auto& curve = r.passive_curve();
  EXPECT_NEAR(curve[0].damping_nspm(), 100.0, 1e-9);
  EXPECT_NEAR(curve[6].damping_nspm(), 5000.0, 1e-6);
  // Hard damping hurts comfort; very soft damping lets the wheel hop and
  // hurts safety: somewhere between is the safety optimum (Fig. 3).
  EXPECT_GT(curve[6].comfort(), curve[3].comfort());
  EXPECT_GT(curve[0].safety(), curve[3].safety());
  int safest = 0;
  for (int k = 1; k < 7; ++k) {
    if (curve[k].safety() < curve[safest].safety()) safest = k;
  }
  EXPECT_GT(safest, 0);
  EXPECT_LT(safest, 6);
}

TEST(Simulator, ReportJsonUsesTheSchemaNames) {
  const auto v = vehicle();
  auto r = Simulation(v, scenario_file("fault_body_accel_offset", {"duration_s=41"})).run();
  r.set_config("sedan.pb.txt");
  const std::string json = to_json(r);
  for (const char* key :
       {"\"scenario\"", "\"config\"", "\"seed\"", "\"corners\"", "\"id\"", "\"comfort\"", "\"safety\"",
        "\"travel_rms_m\"", "\"travel_max_m\"", "\"lift_off_s\"", "\"vehicle\"", "\"roll_rms_rad\"",
        "\"pitch_rms_rad\"", "\"actuator_energy_j\"", "\"faults\"", "\"injected_at_s\"", "\"BODY_ACCEL_OFFSET\""}) {
    EXPECT_NE(json.find(key), std::string::npos) << key;
  }
  // Integers as numbers (issue 27), not as proto3's strings; and the text
  // reads back to the same report.
  EXPECT_NE(json.find("\"samples\": " + std::to_string(r.samples())), std::string::npos) << json.substr(0, 400);
  EXPECT_NE(json.find("\"seed\": " + std::to_string(r.seed())), std::string::npos);
  EXPECT_EQ(json.find("\"samples\": \""), std::string::npos);
  const std::string path = ::testing::TempDir() + "/report_integers.json";
  write_json(path, r);
  report::RunReport back;
  read_json(path, back);
  EXPECT_EQ(back.SerializeAsString(), r.SerializeAsString());
}

// --- fault injection ---------------------------------------------------------

// Runs a scenario twice, without and with one fault, and hands each pair of
// samples to `check(t, clean, faulty)`.
template <typename Check>
void compare_runs(const std::string& fault_text, Check check, const std::string& corner_overrides = "") {
  // What the injection does to the signals, with nobody reacting to it:
  // the diagnosis' reaction (a corner told to fail-safe) would move the car.
  auto v = vehicle();
  v.mutable_diagnosis()->set_enabled(false);
  const std::string base =
      "name: \"f\" duration_s: 6 seed: 3 speed_mps: 20 road { random { road_class: C } }\n" + corner_overrides;
  Simulation clean(v, scenario_text(base));
  Simulation faulty(v, scenario_text(base + fault_text));
  while (clean.step() && faulty.step()) check(clean.time_s() - 0.001, clean, faulty);
}

constexpr double kStart = 3.0;

TEST(FaultInjection, NothingChangesBeforeTheStartTime) {
  for (const char* fault : {"fault { corner: \"FL\" type: BODY_ACCEL_OFFSET start_s: 3 magnitude: 0.6 }",
                            "fault { corner: \"FL\" type: DAMPING_CHANGE start_s: 3 magnitude: 0.7 }",
                            "fault { corner: \"FL\" type: BODY_MASS_CHANGE start_s: 3 magnitude: 100 }"}) {
    int compared = 0;
    compare_runs(fault, [&](double t, const Simulation& a, const Simulation& b) {
      if (t >= kStart - 1e-9) return;
      ASSERT_EQ(a.readings()[0].body_accel_mps2, b.readings()[0].body_accel_mps2) << fault << " at " << t;
      ASSERT_EQ(a.readings()[0].deflection_m, b.readings()[0].deflection_m) << fault << " at " << t;
      ASSERT_EQ(a.car().corner(0).body_m, b.car().corner(0).body_m) << fault << " at " << t;
      ++compared;
    });
    EXPECT_EQ(compared, 3000) << fault;
  }
}

TEST(FaultInjection, SensorOffsetShiftsTheReadingByItsMagnitude) {
  const double resolution = 0.005;  // default body accelerometer step
  int after = 0;
  compare_runs("fault { corner: \"FR\" type: BODY_ACCEL_OFFSET start_s: 3 magnitude: 0.6 }",
               [&](double t, const Simulation& a, const Simulation& b) {
                 const double diff = b.readings()[1].body_accel_mps2 - a.readings()[1].body_accel_mps2;
                 if (t < kStart - 1e-9) return;
                 ASSERT_NEAR(diff, 0.6, resolution + 1e-12) << "at " << t;
                 EXPECT_EQ(b.readings()[0].body_accel_mps2, a.readings()[0].body_accel_mps2);  // other corner
                 ++after;
               });
  EXPECT_EQ(after, 3000);
}

TEST(FaultInjection, DeflectionGainScalesTheReading) {
  std::vector<double> clean, faulty;
  compare_runs("fault { corner: \"RL\" type: DEFLECTION_GAIN start_s: 3 magnitude: 1.2 }",
               [&](double t, const Simulation& a, const Simulation& b) {
                 if (t < kStart + 0.1) return;
                 clean.push_back(a.readings()[2].deflection_m);
                 faulty.push_back(b.readings()[2].deflection_m);
               });
  // Least-squares slope of faulty on clean: 1.2, up to noise and steps.
  double xy = 0, xx = 0;
  for (std::size_t k = 0; k < clean.size(); ++k) {
    xy += clean[k] * faulty[k];
    xx += clean[k] * clean[k];
  }
  EXPECT_NEAR(xy / xx, 1.2, 0.01);
}

TEST(FaultInjection, StuckSensorHoldsItsValue) {
  double held = NAN;
  compare_runs("fault { corner: \"FL\" type: SENSOR_STUCK channel: CHANNEL_DEFLECTION start_s: 3 }",
               [&](double t, const Simulation&, const Simulation& b) {
                 if (t < kStart - 1e-9) return;
                 if (std::isnan(held)) held = b.readings()[0].deflection_m;
                 ASSERT_EQ(b.readings()[0].deflection_m, held) << "at " << t;
               });
  EXPECT_FALSE(std::isnan(held));
}

TEST(FaultInjection, NoiseIncreaseRaisesTheNoiseByItsFactor) {
  std::vector<double> diff;
  compare_runs("fault { corner: \"FL\" type: SENSOR_NOISE channel: CHANNEL_BODY_ACCEL start_s: 3 magnitude: 6 }",
               [&](double t, const Simulation& a, const Simulation& b) {
                 if (t < kStart) return;
                 diff.push_back(b.readings()[0].body_accel_mps2 - a.readings()[0].body_accel_mps2);
               });
  // faulty - clean = (6 - 1) * noise: std 5 * 0.02 m/s^2.
  const double mean = std::accumulate(diff.begin(), diff.end(), 0.0) / static_cast<double>(diff.size());
  double var = 0;
  for (double d : diff) var += (d - mean) * (d - mean);
  EXPECT_NEAR(std::sqrt(var / static_cast<double>(diff.size())), 0.1, 0.01);
}

TEST(FaultInjection, DropoutGivesNaNWithValidityClearedOrNoSampleAtAll) {
  compare_runs(
      "fault { corner: \"FL\" type: SENSOR_DROPOUT channel: CHANNEL_BODY_ACCEL start_s: 3 magnitude: 0 }\n"
      "fault { corner: \"RR\" type: SENSOR_DROPOUT channel: CHANNEL_DEFLECTION start_s: 3 magnitude: 1 }",
      [&](double t, const Simulation&, const Simulation& b) {
        const bool on = t >= kStart - 1e-9;
        const auto& fl = b.readings()[0];
        ASSERT_EQ(std::isnan(fl.body_accel_mps2), on) << t;
        ASSERT_EQ((fl.validity & corner::kBodyAccelValid) == 0, on) << t;
        ASSERT_TRUE(std::isfinite(fl.deflection_m));
        ASSERT_EQ(b.published(3), !on) << t;
        ASSERT_TRUE(b.published(0));
        // The corner counts what it rejects and commands fail-safe damping.
        if (on) {
          ASSERT_GT(b.corner_core(0).invalid_samples(), 0u);
          ASSERT_EQ(b.commands()[0].mode, corner::ActuatorMode::kFailSafe);
        } else {
          ASSERT_EQ(b.corner_core(0).invalid_samples(), 0u);
        }
      });
}

TEST(FaultInjection, WornDamperAndFrictionChangeTheDamperForce) {
  compare_runs(
      "fault { corner: \"FL\" type: DAMPING_CHANGE start_s: 3 magnitude: 0.7 }\n"
      "fault { corner: \"FR\" type: FRICTION_INCREASE start_s: 3 magnitude: 100 }",
      [&](double t, const Simulation&, const Simulation& b) {
        const double scale = t >= kStart - 1e-9 ? 0.7 : 1.0;
        const double extra = t >= kStart - 1e-9 ? 100.0 : 0.0;
        const auto& fl = b.car().corner(0);
        const auto& fr = b.car().corner(1);
        const double friction = 40.0;  // schema default
        ASSERT_NEAR(fl.damper_force_n,
                    scale * fl.damping_nspm * fl.deflection_velocity_mps +
                        friction * std::tanh(fl.deflection_velocity_mps / 1e-3),
                    1e-9);
        ASSERT_NEAR(fr.damper_force_n,
                    fr.damping_nspm * fr.deflection_velocity_mps +
                        (friction + extra) * std::tanh(fr.deflection_velocity_mps / 1e-3),
                    1e-9);
      });
}

TEST(FaultInjection, SpringChangeAndLoadChangeActOnThePlant) {
  double deflection_clean = 0, deflection_faulty = 0;
  int n = 0;
  compare_runs(
      "fault { corner: \"RL\" type: SPRING_STIFFNESS_CHANGE start_s: 3 magnitude: 0.9 }\n"
      "fault { corner: \"RR\" type: BODY_MASS_CHANGE start_s: 3 magnitude: 100 }",
      [&](double t, const Simulation& a, const Simulation& b) {
        const bool on = t >= kStart - 1e-9;
        ASSERT_DOUBLE_EQ(b.car().corner(2).spring_stiffness_npm, (on ? 0.9 : 1.0) * 17000.0) << t;
        ASSERT_DOUBLE_EQ(b.car().total_mass_kg(), 1400.0 + (on ? 100.0 : 0.0)) << t;
        if (t > 4.5) {
          deflection_clean += a.car().corner(3).deflection_m;
          deflection_faulty += b.car().corner(3).deflection_m;
          ++n;
        }
      });
  // 100 kg at RR: the body sinks there (D grows), by millimetres.
  const double sink_m = (deflection_faulty - deflection_clean) / n;
  EXPECT_GT(sink_m, 0.005);
  EXPECT_LT(sink_m, 0.06);
}

TEST(FaultInjection, StuckAndSlowActuator) {
  // A dropped deflection sensor makes the corner command fail-safe damping
  // (2000 Ns/m, from the passive 1500): a healthy valve follows, a stuck one
  // stays, a slow one gets there later.
  const std::string dropout =
      "fault { corner: \"FL\" type: SENSOR_DROPOUT channel: CHANNEL_DEFLECTION start_s: 3 magnitude: 0 }\n";
  double healthy_at = -1, slow_at = -1;
  compare_runs(dropout +
                   "fault { corner: \"FR\" type: SENSOR_DROPOUT channel: CHANNEL_DEFLECTION start_s: 3 }\n"
                   "fault { corner: \"FR\" type: ACTUATOR_STUCK start_s: 3 }\n"
                   "fault { corner: \"RL\" type: SENSOR_DROPOUT channel: CHANNEL_DEFLECTION start_s: 3 }\n"
                   "fault { corner: \"RL\" type: ACTUATOR_SLOW start_s: 3 magnitude: 4 }",
               [&](double t, const Simulation&, const Simulation& b) {
                 if (t < kStart) return;
                 ASSERT_EQ(b.commands()[1].damping_demand_nspm, 2000.0);
                 ASSERT_DOUBLE_EQ(b.car().corner(1).damping_nspm, 1500.0) << "stuck valve moved at " << t;
                 const double target = 1500.0 + 500.0 * (1.0 - std::exp(-1.0));
                 if (healthy_at < 0 && b.car().corner(0).damping_nspm >= target) healthy_at = t;
                 if (slow_at < 0 && b.car().corner(2).damping_nspm >= target) slow_at = t;
               });
  // Dead time 2 ms plus one time constant (8 ms; slow: 32 ms).
  EXPECT_NEAR(healthy_at - kStart, 0.010, 0.0015);
  EXPECT_NEAR(slow_at - kStart, 0.034, 0.0015);
}

// What the services learned survives a restart only where it fits: a
// restore takes each part on its own and says why it refused one.
namespace restore_checks {

struct Learned {
  config::VehicleConfig vehicle;
  supervisor::SupervisorSnapshot supervisor;
  corner::CornerSnapshot corner;  // FL's
};

const Learned& learned() {
  static const Learned l = [] {
    Learned out;
    auto vehicle = config::load_vehicle_config(kDeploy + "/config/sedan.pb.txt");
    EXPECT_TRUE(vehicle.ok());
    out.vehicle = vehicle.value;
    auto scenario = config::parse_scenario(
        "name: \"learn\" duration_s: 60 seed: 11 speed_mps: 20 road { random { road_class: C } }", "sim_test", {},
        &out.vehicle);
    EXPECT_TRUE(scenario.ok());
    Simulation sim(out.vehicle, scenario.value);
    sim.run();
    out.supervisor = sim.in_process().supervisor().snapshot(sim.time_s());
    out.corner = sim.corner_core(0).snapshot(sim.time_s());
    return out;
  }();
  return l;
}

TEST(RestoredReferences, ALearnedVehicleSavesEveryPartAndAFreshOneTakesThem) {
  const auto& l = learned();
  ASSERT_TRUE(l.supervisor.has_force_balance());
  ASSERT_TRUE(l.supervisor.has_accel_consistency());
  ASSERT_TRUE(l.corner.diagnosis);
  EXPECT_TRUE(l.corner.diagnosis->signature_reference_set);
  supervisor::SupervisorCore fresh(l.vehicle);
  EXPECT_FALSE(fresh.vehicle_parity().learned());
  const auto r = fresh.restore(l.supervisor);
  EXPECT_TRUE(r.force_balance) << r.force_balance_why;
  EXPECT_TRUE(r.accel_consistency) << r.accel_consistency_why;
  EXPECT_TRUE(fresh.vehicle_parity().learned());
  EXPECT_TRUE(fresh.accel_consistency().learned());
  // What it restored is what it saves again.
  const auto again = fresh.snapshot(0);
  EXPECT_EQ(again.force_balance().SerializeAsString(), l.supervisor.force_balance().SerializeAsString());
  EXPECT_EQ(again.accel_consistency().SerializeAsString(), l.supervisor.accel_consistency().SerializeAsString());
  corner::CornerCore corner(l.vehicle, 0);
  std::string why;
  EXPECT_FALSE(corner.diagnosis().learned());
  ASSERT_TRUE(corner.restore_diagnosis(l.corner, why)) << why;
  EXPECT_TRUE(corner.diagnosis().learned());
  EXPECT_EQ(corner.snapshot(0).diagnosis, l.corner.diagnosis);
  // A learned corner through its file's message and back: nothing lost.
  EXPECT_EQ(corner::from_message(corner::to_message(l.corner)), l.corner);
}

TEST(RestoredReferences, WhatDoesNotFitIsRefusedWithTheReasonAndChangesNothing) {
  const auto& l = learned();
  const auto refused = [&](const supervisor::SupervisorSnapshot& s, const std::string& part,
                           const std::string& reason) {
    supervisor::SupervisorCore core(l.vehicle);
    const auto r = core.restore(s);
    const bool ok = part == "force balance" ? r.force_balance : r.accel_consistency;
    const std::string& why = part == "force balance" ? r.force_balance_why : r.accel_consistency_why;
    EXPECT_FALSE(ok) << part << " taken; expected: " << reason;
    EXPECT_NE(why.find(reason), std::string::npos) << why;
    if (part == "force balance") {
      EXPECT_FALSE(core.vehicle_parity().learned());
    }
  };
  auto s = l.supervisor;
  s.set_corner_ids(0, "XX");
  refused(s, "force balance", "saved for the corners [XX FR RL RR]");
  refused(s, "accelerometer check", "saved for the corners [XX FR RL RR]");
  s = l.supervisor;
  s.set_format_version(2);
  refused(s, "force balance", "unknown snapshot format 2");
  s = l.supervisor;
  s.mutable_force_balance()->set_configuration(1, s.force_balance().configuration(1) + 0.01);
  refused(s, "force balance", "identified with another vehicle configuration");
  s = l.supervisor;
  s.mutable_force_balance()->set_theta(0, -1400);
  refused(s, "force balance", "not positive");
  s = l.supervisor;
  s.mutable_force_balance()->set_noise_variance(2, std::nan(""));
  refused(s, "force balance", "not finite");
  s = l.supervisor;
  s.mutable_force_balance()->mutable_theta()->RemoveLast();
  refused(s, "force balance", "parameters, the force balance");
  s = l.supervisor;
  s.mutable_accel_consistency()->set_threshold_mps2(std::numeric_limits<double>::infinity());
  refused(s, "accelerometer check", "is not finite or outside the configured");
  s = l.supervisor;
  s.clear_force_balance();
  refused(s, "force balance", "not in the snapshot");

  const auto refused_corner = [&](const corner::CornerSnapshot& c, const std::string& reason) {
    corner::CornerCore core(l.vehicle, 0);
    std::string why;
    EXPECT_FALSE(core.restore_diagnosis(c, why)) << "expected: " << reason;
    EXPECT_NE(why.find(reason), std::string::npos) << why;
    EXPECT_FALSE(core.diagnosis().learned());
  };
  auto c = l.corner;
  c.diagnosis->spring_stiffness_npm = 21000;
  refused_corner(c, "learned with cB 21000");
  c = l.corner;
  c.diagnosis->residual_mean_spread = 0;
  refused_corner(c, "the parity references are not finite and positive");
  c = l.corner;
  c.diagnosis->reference_damping_rebound_nspm = std::nan("");
  refused_corner(c, "the signature reference is not finite");
  c = l.corner;
  c.diagnosis->signature_estimator.algorithm = "RLS";
  refused_corner(c, "signature estimator: snapshot is for RLS");
  c = l.corner;
  c.diagnosis.reset();
  refused_corner(c, "no diagnosis references");
  // Another corner's references, of another spring (the rear's 17000 N/m).
  corner::CornerCore rear(l.vehicle, 2);
  std::string why;
  EXPECT_FALSE(rear.restore_diagnosis(l.corner, why));
  EXPECT_NE(why.find("learned with cB 20000"), std::string::npos) << why;
}

}  // namespace restore_checks

}  // namespace
}  // namespace suspension::sim
