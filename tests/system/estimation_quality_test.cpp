// Estimation quality against the paper's experiments, in the simulator,
// with sensor noise and no truth signals inside the estimator:
//  - Fig. 7: quarter car on a PRBS rig, DSFI with forgetting 0.99, Coulomb
//    friction +100 N / -50 N: the six-segment and the nonlinear model both
//    reproduce the true characteristic over -1..1 m/s.
//  - Figs. 14/15: the full car over 2 cm boards at 30 km/h; damping from
//    (4.1) per corner, soft and medium within 5 % of truth from 2.5 s after
//    the first board, the three settings clearly apart.
//  - No wind-up: a minute standing after convergence leaves the estimates.
//  - A rig: the shipped prbs_rig (a standing car, every wheel moved from
//    below) is estimated, at the corners and at the vehicle level; a load
//    put into the standing car is not taken for excitation.

#include "config/scenario_config.h"
#include "config/vehicle_config.h"
#include "dynamics/quarter_car.h"
#include "dynamics/road.h"
#include "dynamics/sensor.h"
#include "estimation/corner_estimator.h"
#include "sim/simulation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace suspension {
namespace {

const std::string kDeploy = SUSPENSION_DEPLOY_DIR;

double fig7_rms_error(estimation::DamperModelKind model) {
  dynamics::QuarterCarParams p;
  p.body_mass_kg = 350;
  p.wheel_mass_kg = 40;
  p.spring_stiffness_npm = 20000;
  p.damper.semi_active = false;
  // (3.3) with Fgl1 = +100 N, Fgl2 = -50 N as the paper's Fig. 7.
  p.damper.passive = dynamics::NonlinearDamper{1000, 1300, 300, 400, 100, 50};
  dynamics::QuarterCar car(p, 0.001);
  dynamics::RigParams rig_params;
  rig_params.amplitude_m = 0.02;
  rig_params.bandwidth_hz = 30;
  rig_params.bit_time_s = 0.05;
  dynamics::RigExcitation rig(rig_params, 1);
  dynamics::Sensor accel({true, 50, 0.02, 0.005, 250}, 0.001, 11);
  dynamics::Sensor deflection({true, 0.2, 0.0002, 0.00005, 250}, 0.001, 12);

  estimation::CornerEstimatorParams ep;
  ep.settings.algorithm = estimation::EstimationAlgorithm::kDsfi;
  ep.settings.damper_model = model;
  ep.settings.forgetting_factor = 0.99;
  ep.settings.min_speed_mps = 0;  // a rig: the vehicle stands
  ep.settings.breakpoint_v13_mps = 0.15;
  ep.settings.breakpoint_v35_mps = 0.5;
  ep.settings.breakpoint_v24_mps = -0.15;
  ep.settings.breakpoint_v46_mps = -0.5;
  ep.spring_stiffness_npm = p.spring_stiffness_npm;
  ep.nominal_body_mass_kg = p.body_mass_kg;
  ep.corner_id = "Q";
  estimation::CornerEstimator estimator(ep);
  double vmin = 0, vmax = 0;
  for (int k = 0; k < 60000; ++k) {
    car.step([&](double t) { return dynamics::RoadInput{rig.height_m(t), rig.rate_mps(t)}; });
    vmin = std::min(vmin, car.state().deflection_velocity_mps);
    vmax = std::max(vmax, car.state().deflection_velocity_mps);
    estimator.step(accel.sample(car.state().body_accel_mps2), NAN, deflection.sample(car.state().deflection_m), NAN,
                   k * 0.001);
  }
  EXPECT_LT(vmin, -1.0);
  EXPECT_GT(vmax, 1.0);  // the data covers the range compared
  double squares = 0;
  int count = 0;
  for (double v = -1.0; v <= 1.0 + 1e-9; v += 0.01) {
    if (std::abs(v) < 0.02) continue;  // the stick band is not modelled by either
    const double error = estimator.damper_force(v) - p.damper.passive.force(v);
    squares += error * error;
    ++count;
  }
  EXPECT_NEAR(estimator.estimates().parameters.body_mass_kg, 350.0, 0.03 * 350.0);
  return std::sqrt(squares / count);
}

TEST(EstimationQuality, Fig7BothModelsReproduceTheCharacteristic) {
  const double piecewise = fig7_rms_error(estimation::DamperModelKind::kPiecewiseSix);
  const double nonlinear = fig7_rms_error(estimation::DamperModelKind::kNonlinear);
  std::printf("Fig. 7, -1..1 m/s: RMS force error six-segment %.1f N, nonlinear %.1f N (forces to ~1700 N)\n",
              piecewise, nonlinear);
  // Within 2 % of the largest force over the range.
  EXPECT_LT(piecewise, 34.0);
  EXPECT_LT(nonlinear, 34.0);
}

struct BoardRun {
  double worst_error = 0;           // relative, over corners and sides, at the end
  double latest_settle_s = 0;       // the estimator's own settling (settle_band), after the first board
  double within_truth_after_s = 0;  // from then on every estimate within 5 % of truth, after the first board
  double mean_estimate = 0;
};

BoardRun boards(double damping_nspm) {
  auto vehicle = config::load_vehicle_config(
      kDeploy + "/config/sedan.pb.txt",
      {"estimator.damper_model=LINEAR", "estimator.settle_band=0.05", "estimator.settle_time_s=2",
       "controller.kind=PASSIVE", "controller.passive_damping_nspm=" + std::to_string(damping_nspm)});
  EXPECT_TRUE(vehicle.ok()) << config::to_string(vehicle.errors);
  auto scenario = config::load_scenario(kDeploy + "/scenarios/boards_30kmh.pb.txt", {}, &vehicle.value);
  EXPECT_TRUE(scenario.ok()) << config::to_string(scenario.errors);
  sim::Simulation simulation(vehicle.value, scenario.value);
  // The first board is when the front wheels reach it (the scenario's
  // position is the centre of gravity's).
  double first_board_s = -1, last_outside_s = 0;
  while (simulation.step()) {
    const int corners = simulation.car().corner_count();
    if (first_board_s < 0) {
      for (int i = 0; i < corners; ++i) {
        if (simulation.car().corner(i).road_m > 0) first_board_s = simulation.time_s();
      }
    }
    for (int i = 0; i < corners; ++i) {
      const auto& p = simulation.corner_core(i).estimator().estimates().parameters;
      for (double estimate : {p.damping_compression_nspm, p.damping_rebound_nspm}) {
        if (!(std::abs(estimate / damping_nspm - 1.0) <= 0.05)) last_outside_s = simulation.time_s();
      }
    }
  }
  const auto report = simulation.report();
  BoardRun run;
  run.within_truth_after_s = last_outside_s - first_board_s;
  int n = 0;
  for (const auto& c : report.corners()) {
    for (const auto& [estimate, truth, settled] :
         {std::tuple{c.estimate().damping_compression_nspm(), c.truth().damping_compression_nspm(),
                     c.settled_at().damping_compression_s()},
          std::tuple{c.estimate().damping_rebound_nspm(), c.truth().damping_rebound_nspm(),
                     c.settled_at().damping_rebound_s()}}) {
      EXPECT_DOUBLE_EQ(truth, damping_nspm) << c.id();
      run.worst_error = std::max(run.worst_error, std::abs(estimate / truth - 1.0));
      run.latest_settle_s = std::max(run.latest_settle_s, settled - first_board_s);
      run.mean_estimate += estimate;
      ++n;
    }
    EXPECT_TRUE(c.settled_at().has_damping_compression_s()) << c.id();
  }
  run.mean_estimate /= n;
  std::printf(
      "boards 30 km/h, damping %.0f Ns/m: worst error %.1f %%, every estimate within 5 %% of truth from "
      "%.2f s after the first board, settled (own band) %.2f s after it, mean estimate %.0f Ns/m\n",
      damping_nspm, 100 * run.worst_error, run.within_truth_after_s, run.latest_settle_s, run.mean_estimate);
  return run;
}

// The paper's figure, read as strictly as it can be: from 2.5 s after the
// first board on, every corner's damping on both sides within 5 % of truth.
TEST(EstimationQuality, BoardsSoftDampingWithinFivePercentSettledWithinTwoPointFiveSeconds) {
  const auto soft = boards(600);
  EXPECT_LT(soft.worst_error, 0.05);
  EXPECT_LT(soft.within_truth_after_s, 2.5);
  EXPECT_LT(soft.latest_settle_s, 2.5);
}

TEST(EstimationQuality, BoardsMediumDampingWithinFivePercentFromTwoPointFiveSeconds) {
  const auto medium = boards(1500);
  EXPECT_LT(medium.worst_error, 0.05);
  EXPECT_LT(medium.within_truth_after_s, 2.5);
}

TEST(EstimationQuality, BoardsSoftMediumStiffClearlyApart) {
  const auto soft = boards(600), medium = boards(1500), stiff = boards(3000);
  // Each within 10 % of its setting, so the three do not overlap, and at
  // the end every corner of the stiff setting within 5 % (with the
  // errors-in-variables compensation; 5.8 % without). From 2.5 s after the
  // first board on the stiff one is not within 5 %: the rear corners read
  // up to 10 % low until about 12 s (docs/estimation.md).
  EXPECT_LT(medium.worst_error, 0.10);
  EXPECT_LT(stiff.worst_error, 0.05);
  EXPECT_GT(medium.mean_estimate, 1.5 * soft.mean_estimate);
  EXPECT_GT(stiff.mean_estimate, 1.5 * medium.mean_estimate);
}

TEST(EstimationQuality, NoWindUpStandingAMinuteAfterConvergence) {
  auto vehicle = config::load_vehicle_config(
      kDeploy + "/config/sedan.pb.txt",
      {"estimator.damper_model=LINEAR", "controller.kind=PASSIVE", "controller.passive_damping_nspm=1500"});
  ASSERT_TRUE(vehicle.ok());
  // 20 s of boards at 30 km/h, then the car stops and stands for 60 s on a
  // smooth road.
  auto scenario = config::parse_scenario(
      "name: \"windup\" duration_s: 85 speed_mps: 8.333\n"
      "speed_profile { time_s: 0 speed_mps: 8.333 } speed_profile { time_s: 22 speed_mps: 8.333 }\n"
      "speed_profile { time_s: 25 speed_mps: 0 } speed_profile { time_s: 85 speed_mps: 0 }\n"
      "road { obstacle { kind: BOARD position_m: 10 height_m: 0.02 length_m: 0.3 spacing_m: 8 count: 20 } }\n",
      "windup.pb.txt", {}, &vehicle.value);
  ASSERT_TRUE(scenario.ok()) << config::to_string(scenario.errors);
  sim::Simulation simulation(vehicle.value, scenario.value);
  estimation::PhysicalEstimate converged;
  double information_at_stop = 0;
  while (simulation.step()) {
    if (std::abs(simulation.time_s() - 25.0) < 0.5e-3) {
      converged = simulation.corner_core(0).estimator().estimates().parameters;
      information_at_stop = simulation.corner_core(0).estimator().estimator().min_information();
    }
  }
  const auto& final_estimate = simulation.corner_core(0).estimator().estimates();
  const double information_end = simulation.corner_core(0).estimator().estimator().min_information();
  EXPECT_NEAR(final_estimate.parameters.damping_compression_nspm / converged.damping_compression_nspm, 1.0, 0.01);
  EXPECT_NEAR(final_estimate.parameters.damping_rebound_nspm / converged.damping_rebound_nspm, 1.0, 0.01);
  EXPECT_NEAR(final_estimate.parameters.body_mass_kg / converged.body_mass_kg, 1.0, 0.01);
  // The information did not decay (the covariance did not blow up).
  EXPECT_GE(information_end, 0.99 * information_at_stop);
  EXPECT_NE(final_estimate.excitation, estimation::Excitation::kOk);
}

// The supervisor's vehicle-level estimator (all corners' signals in the three
// rigid-body equations) on the road where corner-local (4.1) is biased by
// the body's coupling.
TEST(EstimationQuality, VehicleLevelBodyMassWithinThreePercentOnClassCAt20mps) {
  // (4.1) and the vehicle-level equations hold for fixed damping: passive.
  auto vehicle = config::load_vehicle_config(kDeploy + "/config/sedan.pb.txt", {"controller.kind=PASSIVE"});
  ASSERT_TRUE(vehicle.ok());
  auto scenario = config::load_scenario(kDeploy + "/scenarios/iso_c_20mps.pb.txt", {}, &vehicle.value);
  ASSERT_TRUE(scenario.ok());
  const auto r = sim::Simulation(vehicle.value, scenario.value).run();
  const auto& v = r.vehicle();
  std::printf("class C 20 m/s, vehicle level: mass %.0f kg (truth %.0f), Iyy %.0f (%.0f), Ixx %.0f (%.0f)\n",
              v.body_mass_estimate_kg(), v.body_mass_truth_kg(), v.pitch_inertia_estimate_kgm2(),
              v.pitch_inertia_truth_kgm2(), v.roll_inertia_estimate_kgm2(), v.roll_inertia_truth_kgm2());
  EXPECT_NEAR(v.body_mass_estimate_kg() / v.body_mass_truth_kg(), 1.0, 0.03);
  EXPECT_NEAR(v.pitch_inertia_estimate_kgm2() / v.pitch_inertia_truth_kgm2(), 1.0, 0.10);
  EXPECT_NEAR(v.roll_inertia_estimate_kgm2() / v.roll_inertia_truth_kgm2(), 1.0, 0.10);
  for (const auto& c : r.corners()) {
    const auto& e = c.vehicle_estimate();
    std::printf("  %s: body mass %.1f kg (truth %.1f), damping %.0f/%.0f Ns/m (truth %.0f)\n", c.id().c_str(),
                e.body_mass_kg(), c.truth().body_mass_kg(), e.damping_compression_nspm(), e.damping_rebound_nspm(),
                c.truth().damping_compression_nspm());
    EXPECT_NEAR(e.body_mass_kg() / c.truth().body_mass_kg(), 1.0, 0.03) << c.id();
    EXPECT_NEAR(e.damping_compression_nspm() / c.truth().damping_compression_nspm(), 1.0, 0.05) << c.id();
    EXPECT_NEAR(e.damping_rebound_nspm() / c.truth().damping_rebound_nspm(), 1.0, 0.05) << c.id();
  }
}

TEST(EstimationQuality, VehicleLevelTracksAHundredKilogramLoadWithinTenSeconds) {
  // (4.1) and the vehicle-level equations hold for fixed damping: passive.
  auto vehicle = config::load_vehicle_config(kDeploy + "/config/sedan.pb.txt", {"controller.kind=PASSIVE"});
  ASSERT_TRUE(vehicle.ok());
  auto scenario = config::parse_scenario(
      "name: \"load\" duration_s: 25 speed_mps: 20 road { random { road_class: C } }\n"
      "fault { corner: \"RR\" type: BODY_MASS_CHANGE start_s: 15 magnitude: 100 }\n",
      "load.pb.txt", {}, &vehicle.value);
  ASSERT_TRUE(scenario.ok()) << config::to_string(scenario.errors);
  sim::Simulation simulation(vehicle.value, scenario.value);
  while (simulation.step()) {
  }
  const auto r = simulation.report();  // 10 s after the load
  const auto& v = r.vehicle();
  const auto& rr = r.corners(3);
  std::printf("+100 kg at RR, 10 s later: mass %.0f kg (truth %.0f), RR %.1f kg (truth %.1f)\n",
              v.body_mass_estimate_kg(), v.body_mass_truth_kg(), rr.vehicle_estimate().body_mass_kg(),
              rr.truth().body_mass_kg());
  EXPECT_NEAR(v.body_mass_truth_kg(), 1500.0, 1e-9);
  EXPECT_NEAR(v.body_mass_estimate_kg() / v.body_mass_truth_kg(), 1.0, 0.03);
  for (const auto& c : r.corners()) {
    std::printf("  %s: %.1f kg (truth %.1f)\n", c.id().c_str(), c.vehicle_estimate().body_mass_kg(),
                c.truth().body_mass_kg());
    EXPECT_NEAR(c.vehicle_estimate().body_mass_kg() / c.truth().body_mass_kg(), 1.0, 0.03) << c.id();
  }
}

// The shipped rig scenario, the valve held (the paper's rig experiments fix
// the current; while the valve moves the corner's (4.1) waits, docs/control.md).
// The speed gate no longer keeps a standing car out when its wheels are moved
// from below (standstill_excitation.h). Measured: corner damping within
// 3-9 %, masses within 3-5 %; vehicle level within 1 %, body mass 0.2 %.
TEST(EstimationQuality, ShippedRigIsEstimatedStanding) {
  auto vehicle = config::load_vehicle_config(kDeploy + "/config/sedan.pb.txt", {"controller.kind=PASSIVE"});
  ASSERT_TRUE(vehicle.ok());
  auto scenario = config::load_scenario(kDeploy + "/scenarios/prbs_rig.pb.txt", {}, &vehicle.value);
  ASSERT_TRUE(scenario.ok()) << config::to_string(scenario.errors);
  ASSERT_EQ(scenario.value.speed_mps(), 0.0);
  sim::Simulation simulation(vehicle.value, scenario.value);
  while (simulation.step()) {
  }
  for (int i = 0; i < 4; ++i) {
    const auto& standstill = simulation.corner_core(i).estimator().excitation().standstill();
    std::printf("  corner %d: wheel band %.2f mm of %.2f mm\n", i, 1000 * standstill.band_std_m(),
                1000 * standstill.all_std_m());
    EXPECT_TRUE(standstill.excited()) << i;
  }
  const auto r = simulation.report();
  const auto& v = r.vehicle();
  std::printf("prbs_rig, vehicle level: mass %.0f kg (truth %.0f), Iyy %.0f (%.0f)\n", v.body_mass_estimate_kg(),
              v.body_mass_truth_kg(), v.pitch_inertia_estimate_kgm2(), v.pitch_inertia_truth_kgm2());
  EXPECT_NEAR(v.body_mass_estimate_kg() / v.body_mass_truth_kg(), 1.0, 0.03);
  EXPECT_NEAR(v.pitch_inertia_estimate_kgm2() / v.pitch_inertia_truth_kgm2(), 1.0, 0.05);
  for (const auto& c : r.corners()) {
    const auto& e = c.estimate();
    const auto& t = c.truth();
    std::printf(
        "  %s: %.0f%% of samples updated; corner %.0f/%.0f Ns/m, %.1f kg; vehicle level %.0f/%.0f Ns/m, "
        "%.1f kg (truth %.0f Ns/m, %.1f kg)\n",
        c.id().c_str(), 100 * c.estimator_updates_share(), e.damping_compression_nspm(), e.damping_rebound_nspm(),
        e.body_mass_kg(), c.vehicle_estimate().damping_compression_nspm(), c.vehicle_estimate().damping_rebound_nspm(),
        c.vehicle_estimate().body_mass_kg(), t.damping_compression_nspm(), t.body_mass_kg());
    EXPECT_GT(c.estimator_updates_share(), 0.3) << c.id();
    EXPECT_NEAR(e.damping_compression_nspm() / t.damping_compression_nspm(), 1.0, 0.12) << c.id();
    EXPECT_NEAR(e.damping_rebound_nspm() / t.damping_rebound_nspm(), 1.0, 0.12) << c.id();
    EXPECT_NEAR(e.body_mass_kg() / t.body_mass_kg(), 1.0, 0.07) << c.id();
    EXPECT_NEAR(c.vehicle_estimate().damping_compression_nspm() / t.damping_compression_nspm(), 1.0, 0.03) << c.id();
    EXPECT_NEAR(c.vehicle_estimate().damping_rebound_nspm() / t.damping_rebound_nspm(), 1.0, 0.03) << c.id();
    EXPECT_NEAR(c.vehicle_estimate().body_mass_kg() / t.body_mass_kg(), 1.0, 0.03) << c.id();
  }
}

// People getting into a standing car: the body is pushed from above, which
// neither model holds. Over a few seconds (the realistic load) and at once
// (a step no real load makes, the hardest jolt), at one corner and at all:
// neither the corners nor the vehicle level update.
TEST(EstimationQuality, ALoadIntoAStandingCarIsNotTakenForARig) {
  auto vehicle = config::load_vehicle_config(kDeploy + "/config/sedan.pb.txt", {"controller.kind=PASSIVE"});
  ASSERT_TRUE(vehicle.ok());
  for (const char* ramp : {"2", "0.5", "0"}) {
    std::string text = "name: \"standing_load\" duration_s: 20 speed_mps: 0\n";
    for (const char* corner : {"FL", "FR", "RL", "RR"}) {
      text += std::string("fault { corner: \"") + corner +
              "\" type: BODY_MASS_CHANGE start_s: 5 magnitude: 80 ramp_s: " + ramp + " }\n";
    }
    text += "fault { corner: \"FL\" type: BODY_MASS_CHANGE start_s: 12 magnitude: 120 ramp_s: " + std::string(ramp) +
            " }\n";
    auto scenario = config::parse_scenario(text, "standing_load.pb.txt", {}, &vehicle.value);
    ASSERT_TRUE(scenario.ok()) << config::to_string(scenario.errors);
    sim::Simulation simulation(vehicle.value, scenario.value);
    double widest_band_m = 0, widest_share = 0;
    while (simulation.step()) {
      for (int i = 0; i < 4; ++i) {
        const auto& standstill = simulation.corner_core(i).estimator().excitation().standstill();
        widest_band_m = std::max(widest_band_m, standstill.band_std_m());
        if (standstill.all_std_m() > 0.001)
          widest_share = std::max(widest_share, standstill.band_std_m() / standstill.all_std_m());
      }
    }
    const auto r = simulation.report();
    std::printf("load over %s s into the standing car: widest wheel-band deviation %.2f mm, largest share %.2f\n", ramp,
                1000 * widest_band_m, widest_share);
    for (const auto& c : r.corners()) EXPECT_EQ(c.estimator_updates_share(), 0.0) << c.id() << ", ramp " << ramp;
    EXPECT_EQ(simulation.in_process().supervisor().vehicle_estimates().updates, 0u) << "ramp " << ramp;
  }
}

}  // namespace
}  // namespace suspension
