// Control quality against the passive conflict curve (docs/equations.md
// sections 3 and 5), full car, sensor noise, the observer's states (never
// truth), valve lag and dead time, ISO 8608 class C at 20 m/s. Each check
// is a number the control note and tools/control-sweeps report; the
// bounds sit under the measured values with the margin a seed change
// moves them, never at the wish where it was not reached.

#include "config/scenario_config.h"
#include "config/vehicle_config.h"
#include "sim/conflict.h"
#include "sim/simulation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace suspension {
namespace {

const std::string kDeploy = SUSPENSION_DEPLOY_DIR;
const std::vector<std::string> kCorners = {"FL", "FR", "RL", "RR"};

config::VehicleConfig sedan(const std::vector<std::string>& overrides = {}) {
  auto loaded = config::load_vehicle_config(kDeploy + "/config/sedan.pb.txt", overrides);
  EXPECT_TRUE(loaded.ok()) << config::to_string(loaded.errors);
  return loaded.value;
}

config::Scenario class_c(const config::VehicleConfig& vehicle, const std::string& extra = "",
                         const std::vector<std::string>& overrides = {}) {
  auto loaded = config::parse_scenario(
      "name: 'control_c' duration_s: 30 seed: 1 speed_mps: 20 road { random { road_class: C } } " + extra,
      "control_quality", overrides, &vehicle);
  EXPECT_TRUE(loaded.ok()) << config::to_string(loaded.errors);
  return loaded.value;
}

std::vector<std::string> per_corner(const std::string& field, const std::string& value) {
  std::vector<std::string> out;
  out.reserve(kCorners.size());
  for (const auto& c : kCorners) {
    std::string set = "corner[";
    set += c;
    set += "].";
    set += field;
    set += "=";
    set += value;
    out.push_back(std::move(set));
  }
  return out;
}

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

double total_violations(const report::RunReport& r) {
  double v = 0;
  for (const auto& c : r.corners()) v += c.control().limit_violations();
  return v;
}

class ControlQuality : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const auto vehicle = sedan({"controller.kind=PASSIVE"});
    const auto curve = sim::passive_conflict_curve(vehicle, class_c(vehicle));
    passive_ = new std::vector<report::PassivePoint>(curve.passive_curve().begin(), curve.passive_curve().end());
  }
  static void TearDownTestSuite() { delete passive_; }
  static report::RunReport against_passive(const config::VehicleConfig& vehicle) {
    return sim::controlled_against(vehicle, class_c(vehicle), *passive_);
  }
  static std::vector<report::PassivePoint>* passive_;
};
std::vector<report::PassivePoint>* ControlQuality::passive_ = nullptr;

TEST_F(ControlQuality, SemiActiveLqBeatsThePassiveCurveWithinItsLimits) {
  const auto r = against_passive(sedan({"controller.kind=LQ"}));
  std::printf("semi-active LQ, T_S 10 ms: comfort %.4f safety %.4f, %+.1f %% comfort at equal safety\n",
              r.vehicle().comfort(), r.vehicle().safety(), 100 * r.comfort_improvement_at_equal_safety());
  EXPECT_EQ(r.controller(), "LQ");
  EXPECT_EQ(r.controller_settings().kind(), "LQ");
  EXPECT_NEAR(r.controller_settings().sum_time_constant_s(), 0.010, 1e-12);
  // Measured 18-19 % (the paper: about 20 % at 10 ms); the 25 % is
  // not reached, see the control note.
  EXPECT_GT(r.comfort_improvement_at_equal_safety(), 0.15);
  // Its comfort is beyond any passive setting's; its safety within 5 % of
  // the most comfortable passive setting's.
  EXPECT_GT(r.safety_improvement_at_equal_comfort(), -0.05);
  EXPECT_EQ(total_violations(r), 0.0);
  for (const auto& c : r.corners()) {
    EXPECT_GE(c.control().damping_command_min_nspm(), 100.0);
    EXPECT_LE(c.control().damping_command_max_nspm(), 5000.0);
    EXPECT_EQ(c.control().lq_gain_size(), 4);
  }
}

double worst(const report::RunReport& r, double (report::CornerControl::*field)() const) {
  double w = 0;
  for (const auto& c : r.corners()) w = std::max(w, (c.control().*field)());
  return w;
}

TEST_F(ControlQuality, PredictiveRealisationSmoothsTheCommandAndLosesNoComfort) {
  // (5.4) at one instant divides by Ddot's noise at its zero crossings.
  // Over the valve's 10 ms horizon with rate weight 0.1 the command
  // reverses about 40 % less often, with a third less of its variance
  // above the valve's bandwidth. Its operating point lies further towards
  // comfort on the same curve, so it is compared at a tyre-load weight
  // (5e-7 against 3e-7) that brings it back to (5.4)'s safety: there it is
  // no worse in either (the sweeps: 0.1191 / 0.2558 against 0.1201 / 0.2571).
  const auto instant = against_passive(sedan({"controller.kind=LQ", "controller.realisation_horizon_s=0"}));
  const auto horizon =
      against_passive(sedan({"controller.kind=LQ", "controller.realisation_horizon_s=0.01",
                             "controller.realisation_rate_weight_m2ps2=0.1", "controller.lq_weight_tyre_load=5e-7"}));
  const auto rate = &report::CornerControl::damping_reversal_rate_hz;
  const auto above = &report::CornerControl::command_power_above_bandwidth;
  std::printf(
      "LQ, (5.4) at one instant: %.0f reversals/s, %.2f above the bandwidth, comfort %.4f safety %.4f; "
      "over 10 ms: %.0f/s, %.2f, comfort %.4f safety %.4f\n",
      worst(instant, rate), worst(instant, above), instant.vehicle().comfort(), instant.vehicle().safety(),
      worst(horizon, rate), worst(horizon, above), horizon.vehicle().comfort(), horizon.vehicle().safety());
  EXPECT_LT(worst(horizon, rate), 0.7 * worst(instant, rate));
  EXPECT_LT(worst(horizon, above), 0.8 * worst(instant, above));
  EXPECT_LE(horizon.vehicle().comfort(), instant.vehicle().comfort());
  EXPECT_LE(horizon.vehicle().safety(), instant.vehicle().safety());
  EXPECT_EQ(total_violations(horizon), 0.0);
}

TEST_F(ControlQuality, ComfortGainFallsWithTheSumTimeConstant) {
  // Fig. 11a: 0/10/20/30 ms, paper 32/20/14/11 %.
  std::vector<double> gains;
  for (double ts : {0.0, 0.010, 0.020, 0.030}) {
    const double dead = ts > 0 ? 0.002 : 0.0;
    auto overrides = with(per_corner("damper_actuator.time_constant_s", std::to_string(ts - dead)),
                          per_corner("damper_actuator.dead_time_s", std::to_string(dead)));
    overrides.push_back("controller.kind=LQ");
    overrides.push_back("controller.prediction_horizon_s=" + std::to_string(ts / 2));
    const auto r = against_passive(sedan(overrides));
    gains.push_back(r.comfort_improvement_at_equal_safety());
    std::printf("T_S %2.0f ms: %+.1f %%\n", 1000 * ts, 100 * gains.back());
    EXPECT_EQ(total_violations(r), 0.0);
  }
  for (std::size_t k = 1; k < gains.size(); ++k) EXPECT_LT(gains[k], gains[k - 1] - 0.03) << k;
  EXPECT_GT(gains[0], 0.22);
}

TEST_F(ControlQuality, ActiveSuspensionBeatsSemiActiveAndReportsItsPower) {
  auto overrides = per_corner("active_actuator.fitted", "true");
  overrides.insert(overrides.end(), {"controller.kind=LQ", "controller.passive_damping_nspm=300",
                                     "controller.lq_weight_deflection=100"});
  const auto active = against_passive(sedan(overrides));
  const auto semi = against_passive(sedan({"controller.kind=LQ"}));
  std::printf("active: %+.1f %%, semi-active %+.1f %%\n", 100 * active.comfort_improvement_at_equal_safety(),
              100 * semi.comfort_improvement_at_equal_safety());
  EXPECT_GT(active.comfort_improvement_at_equal_safety(), semi.comfort_improvement_at_equal_safety() + 0.1);
  for (const auto& c : active.corners()) {
    EXPECT_GT(c.control().actuator_power_abs_mean_w(), 1.0);
    EXPECT_LE(c.control().active_force_max_abs_n(), 3000.0);
  }
  EXPECT_EQ(total_violations(active), 0.0);
}

// Both readings of every controller against the one passive curve. The
// comfort gain at equal safety alone ranks SKYHOOK and HYBRID above LQ,
// though they buy it with 34-49 % of safety (the sweeps, 60 s); the smaller
// reading, the ranking measure, puts the LQ pair first.
TEST_F(ControlQuality, EveryControllerGetsBothReadingsAndTradingSafetyDoesNotRank) {
  std::vector<std::pair<std::string, report::RunReport>> runs;
  for (const char* kind : {"SKYHOOK", "SKYHOOK_ON_OFF", "GROUNDHOOK", "HYBRID", "LQ", "ADAPTIVE_LQ"}) {
    runs.emplace_back(kind, against_passive(sedan({std::string("controller.kind=") + kind})));
  }
  for (const auto& [kind, r] : runs) {
    std::printf(
        "%-14s comfort %.4f safety %.4f: %+6.1f %% at equal safety, %+6.1f %% at equal comfort, gain %+6.1f %%%s%s\n",
        kind.c_str(), r.vehicle().comfort(), r.vehicle().safety(), 100 * r.comfort_improvement_at_equal_safety(),
        100 * r.safety_improvement_at_equal_comfort(), 100 * r.gain_over_passive_curve(),
        r.safety_below_passive_curve() ? ", below in safety" : "",
        r.comfort_beyond_passive_curve() ? ", beyond in comfort" : "");
    ASSERT_TRUE(r.has_gain_over_passive_curve()) << kind;
    EXPECT_DOUBLE_EQ(r.gain_over_passive_curve(),
                     std::min(r.comfort_improvement_at_equal_safety(), r.safety_improvement_at_equal_comfort()))
        << kind;
    EXPECT_EQ(r.safety_below_passive_curve(), r.safety_improvement_at_equal_comfort() < 0) << kind;
    EXPECT_EQ(r.comfort_below_passive_curve(), r.comfort_improvement_at_equal_safety() < 0) << kind;
  }
  const auto& skyhook = runs[0].second;
  const auto& hybrid = runs[3].second;
  const auto& lq = runs[4].second;
  // The old reading's wrong order, and the flag that says why.
  EXPECT_GT(skyhook.comfort_improvement_at_equal_safety(), lq.comfort_improvement_at_equal_safety());
  for (const auto* traded : {&skyhook, &hybrid}) {
    EXPECT_TRUE(traded->safety_below_passive_curve());
    EXPECT_LT(traded->safety_improvement_at_equal_comfort(), -0.2);
    EXPECT_LT(traded->gain_over_passive_curve(), lq.gain_over_passive_curve() - 0.2);
  }
  std::vector<std::pair<double, std::string>> ranked;
  ranked.reserve(runs.size());
  for (const auto& [kind, r] : runs) ranked.emplace_back(r.gain_over_passive_curve(), kind);
  std::sort(ranked.rbegin(), ranked.rend());
  const std::vector<std::string> top = {ranked[0].second, ranked[1].second};
  EXPECT_NE(std::find(top.begin(), top.end(), "LQ"), top.end());
  EXPECT_NE(std::find(top.begin(), top.end(), "ADAPTIVE_LQ"), top.end());
}

// A curve measured on a stiffer passive car (800-5000 Ns/m: every setting
// is at least as safe as the softest's 0.25) and the full-range SKYHOOK,
// 0.37 in safety, placed on it: no passive setting is as unsafe.
TEST(ConflictFlags, AControllerLessSafeThanEveryPassiveSettingIsFlagged) {
  const auto stiff = sedan(with({"controller.kind=PASSIVE"}, per_corner("damper_actuator.damping_min_nspm", "800")));
  const auto curve = sim::passive_conflict_curve(stiff, class_c(stiff));
  const auto skyhook = sedan({"controller.kind=SKYHOOK"});
  const auto r =
      sim::controlled_against(skyhook, class_c(skyhook), {curve.passive_curve().begin(), curve.passive_curve().end()});
  double least_safe = 0;
  for (const auto& p : curve.passive_curve()) least_safe = std::max(least_safe, p.safety());
  std::printf(
      "SKYHOOK safety %.4f against the stiff curve's least safe %.4f: %+.1f %% at equal safety, gain %+.1f %%\n",
      r.vehicle().safety(), least_safe, 100 * r.comfort_improvement_at_equal_safety(),
      100 * r.gain_over_passive_curve());
  ASSERT_GT(r.vehicle().safety(), least_safe);
  EXPECT_TRUE(r.less_safe_than_every_passive_setting());
  EXPECT_TRUE(r.safety_below_passive_curve());
  EXPECT_FALSE(r.safety_beyond_passive_curve());
  EXPECT_LT(r.gain_over_passive_curve(), 0.0);
}

// The flags on a curve drawn by hand: comfort falls and safety rises with
// damping, as on the stiff branch.
TEST(ConflictFlags, ReadEachSideOfAHandDrawnCurve) {
  std::vector<report::PassivePoint> curve(3);
  const double comfort[] = {0.10, 0.15, 0.20}, safety[] = {0.30, 0.25, 0.20};
  for (int k = 0; k < 3; ++k) {
    curve[static_cast<std::size_t>(k)].set_comfort(comfort[k]);
    curve[static_cast<std::size_t>(k)].set_safety(safety[k]);
  }
  const auto on = sim::compare_with_passive(curve, 0.15, 0.25);
  EXPECT_NEAR(on.gain(), 0.0, 1e-12);
  EXPECT_FALSE(on.less_safe_than_every_setting);
  const auto above = sim::compare_with_passive(curve, 0.12, 0.22);  // better in both
  EXPECT_GT(above.comfort_improvement, 0);
  EXPECT_GT(above.safety_improvement, 0);
  EXPECT_FALSE(above.safety_below_curve());
  const auto below = sim::compare_with_passive(curve, 0.18, 0.28);  // worse in both
  EXPECT_TRUE(below.safety_below_curve());
  EXPECT_TRUE(below.comfort_below_curve());
  const auto unsafe = sim::compare_with_passive(curve, 0.05, 0.40);  // beyond in comfort, bought with safety
  EXPECT_TRUE(unsafe.comfort_beyond_curve);
  EXPECT_TRUE(unsafe.less_safe_than_every_setting);
  EXPECT_GT(unsafe.comfort_improvement, 0.4);  // 1 - 0.05 / 0.10
  EXPECT_NEAR(unsafe.safety_improvement, 1 - 0.40 / 0.30, 1e-12);
  EXPECT_NEAR(unsafe.gain(), unsafe.safety_improvement, 1e-12);
}

TEST(ControlAdaptation, TracksTheBodyMassAndKeepsItsGain) {
  // +30 % body mass at 10 s, metrics from 20 s; each run is judged
  // against the passive curve of the car as it is after the change.
  const auto nominal_vehicle = sedan();
  const auto nominal = sim::controlled_conflict(nominal_vehicle, class_c(nominal_vehicle, "warmup_s: 20"));
  const auto loaded_vehicle = sedan();
  sim::Simulation probe(loaded_vehicle, class_c(loaded_vehicle, "", {"duration_s=0.01", "warmup_s=0"}));
  const auto masses = probe.car().static_sprung_masses_kg();
  std::string faults = "warmup_s: 20 ";
  for (std::size_t i = 0; i < kCorners.size(); ++i) {
    faults += "fault { corner: '" + kCorners[i] +
              "' type: BODY_MASS_CHANGE start_s: 10 magnitude: " + std::to_string(0.3 * masses[i]) + " } ";
  }
  const auto adaptive = sim::controlled_conflict(loaded_vehicle, class_c(loaded_vehicle, faults));
  std::printf("adaptive LQ: nominal %+.1f %%, +30 %% mass %+.1f %%\n",
              100 * nominal.comfort_improvement_at_equal_safety(),
              100 * adaptive.comfort_improvement_at_equal_safety());
  EXPECT_GT(adaptive.comfort_improvement_at_equal_safety(), 0.9 * nominal.comfort_improvement_at_equal_safety());
  for (int i = 0; i < adaptive.corners_size(); ++i) {
    const auto& c = adaptive.corners(i);
    EXPECT_GE(c.control().redesigns(), 1u) << c.id();
    EXPECT_NEAR(c.control().design_body_mass_kg(), 1.3 * masses[static_cast<std::size_t>(i)],
                0.03 * 1.3 * masses[static_cast<std::size_t>(i)])
        << c.id();
  }
}

TEST(ControlAdaptation, FadeCompensationHoldsTheOperatingPoint) {
  // -30 % damping on every corner at 10 s. The fixed LQ drifts to a softer
  // car (less safe); the parameter feedback restores the designed point.
  const std::string faded =
      "warmup_s: 20 fault { corner: 'FL' type: DAMPING_CHANGE start_s: 10 magnitude: 0.7 } "
      "fault { corner: 'FR' type: DAMPING_CHANGE start_s: 10 magnitude: 0.7 } "
      "fault { corner: 'RL' type: DAMPING_CHANGE start_s: 10 magnitude: 0.7 } "
      "fault { corner: 'RR' type: DAMPING_CHANGE start_s: 10 magnitude: 0.7 }";
  const auto adaptive_vehicle = sedan({"controller.kind=ADAPTIVE_LQ"});
  const auto fixed_vehicle = sedan({"controller.kind=LQ"});
  const auto nominal = sim::Simulation(adaptive_vehicle, class_c(adaptive_vehicle, "warmup_s: 20")).run();
  const auto adaptive = sim::Simulation(adaptive_vehicle, class_c(adaptive_vehicle, faded)).run();
  const auto fixed = sim::Simulation(fixed_vehicle, class_c(fixed_vehicle, faded)).run();
  std::printf("safety nominal %.4f, faded: adaptive %.4f, fixed %.4f\n", nominal.vehicle().safety(),
              adaptive.vehicle().safety(), fixed.vehicle().safety());
  // Every corner sees its fade (the estimate's scatter: about +-0.12 around
  // the true 0.7), none reads healthy.
  for (const auto& c : adaptive.corners()) {
    std::printf("  %s fade %.3f\n", c.id().c_str(), c.control().fade());
    EXPECT_GT(c.control().fade(), 0.55) << c.id();
    EXPECT_LT(c.control().fade(), 0.85) << c.id();
  }
  EXPECT_LT(adaptive.vehicle().safety(), 1.03 * nominal.vehicle().safety());
  EXPECT_GT(fixed.vehicle().safety(), 1.08 * nominal.vehicle().safety());
  EXPECT_NEAR(adaptive.vehicle().comfort(), nominal.vehicle().comfort(), 0.05 * nominal.vehicle().comfort());
}

// Roll and pitch coordination by the supervisor (feed-forward of the
// manoeuvre moments from VehicleMotion), against the same corners with the
// supervisor's coordination off. Active corners can hold the moment; a
// semi-active damper only while the body moves (it cannot push), which the
// second half shows and prints.
report::RunReport run_scenario(const std::string& scenario_file, const std::vector<std::string>& overrides) {
  const auto vehicle = sedan(overrides);
  auto scenario = config::load_scenario(kDeploy + "/scenarios/" + scenario_file, {}, &vehicle);
  EXPECT_TRUE(scenario.ok()) << config::to_string(scenario.errors);
  return sim::Simulation(vehicle, scenario.value).run();
}

TEST(Coordination, HoldsRollInALaneChangeAndPitchUnderBrakingWithoutCostingComfort) {
  const auto active = per_corner("active_actuator.fitted", "true");
  const auto off = with(active, {"supervisor.coordination=false"});
  const auto lane_on = run_scenario("lane_change.pb.txt", active);
  const auto lane_off = run_scenario("lane_change.pb.txt", off);
  const auto brake_on = run_scenario("braking.pb.txt", active);
  const auto brake_off = run_scenario("braking.pb.txt", off);
  const auto road_on = run_scenario("iso_c_20mps.pb.txt", active);
  const auto road_off = run_scenario("iso_c_20mps.pb.txt", off);
  auto cut = [](double with, double without) { return 1.0 - with / without; };
  const double roll_rms = cut(lane_on.vehicle().roll_rms_rad(), lane_off.vehicle().roll_rms_rad());
  const double roll_max = cut(lane_on.vehicle().roll_max_rad(), lane_off.vehicle().roll_max_rad());
  const double pitch_rms = cut(brake_on.vehicle().pitch_rms_rad(), brake_off.vehicle().pitch_rms_rad());
  const double pitch_max = cut(brake_on.vehicle().pitch_max_rad(), brake_off.vehicle().pitch_max_rad());
  std::printf(
      "active corners: lane change roll rms %.2f -> %.2f deg (-%.0f %%), peak %.2f -> %.2f deg (-%.0f %%); "
      "braking pitch rms -%.0f %%, peak -%.0f %%; class C comfort %.4f -> %.4f\n",
      lane_off.vehicle().roll_rms_rad() * 57.3, lane_on.vehicle().roll_rms_rad() * 57.3, 100 * roll_rms,
      lane_off.vehicle().roll_max_rad() * 57.3, lane_on.vehicle().roll_max_rad() * 57.3, 100 * roll_max,
      100 * pitch_rms, 100 * pitch_max, road_off.vehicle().comfort(), road_on.vehicle().comfort());
  EXPECT_GE(roll_rms, 0.30);
  EXPECT_GE(roll_max, 0.30);
  EXPECT_GE(pitch_rms, 0.30);
  EXPECT_GE(pitch_max, 0.30);
  EXPECT_LE(road_on.vehicle().comfort(), road_off.vehicle().comfort() * 1.001);

  // Semi-active corners: reported, bounded by what dissipation can do.
  const auto semi_on = run_scenario("lane_change.pb.txt", {});
  const auto semi_off = run_scenario("lane_change.pb.txt", {"supervisor.coordination=false"});
  const double semi_roll = cut(semi_on.vehicle().roll_max_rad(), semi_off.vehicle().roll_max_rad());
  // What dissipation can do at most here: every damper held at the top of
  // its range (5000 N s/m) through the whole manoeuvre. At the roll peak the
  // roll rate is zero and so is every damper force: the peak is quasi-static,
  // set by springs and bars, which is why 30 % is out of a damper's reach
  // (about 15000 N s/m held would be needed).
  const auto held_max =
      run_scenario("lane_change.pb.txt", {"controller.kind=PASSIVE", "controller.passive_damping_nspm=5000"});
  const double held_roll = cut(held_max.vehicle().roll_max_rad(), semi_off.vehicle().roll_max_rad());
  std::printf(
      "semi-active corners: lane change roll peak -%.0f %%, rms -%.0f %%; every damper held at 5000 N s/m: "
      "peak -%.0f %%\n",
      100 * semi_roll, 100 * cut(semi_on.vehicle().roll_rms_rad(), semi_off.vehicle().roll_rms_rad()), 100 * held_roll);
  // Measured: -10 % against -5 % held (with the car's lateral response lag,
  // handling {}; -16 % against -13 % when ay followed the steering at once).
  EXPECT_GT(semi_roll, 0.08);
  EXPECT_GE(semi_roll, held_roll) << "coordination does at least what the stiffest dampers would";
}

}  // namespace
}  // namespace suspension
