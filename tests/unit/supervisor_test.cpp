// The supervisor's pieces without DDS: the rigid-body geometry
// (control/body_modes.h) and the supervisor core's coordination,
// degraded strategies, accelerometer consistency and health aggregation.

#include "config/vehicle_config.h"
#include "control/body_modes.h"
#include "corner/core/corner_core.h"
#include "dynamics/drive_profile.h"
#include "supervisor/core/manoeuvre_preview.h"
#include "supervisor/core/supervisor_core.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <vector>

namespace suspension {
namespace {

const std::vector<control::CornerPosition> kSedan = {{1.2, 0.775}, {1.2, -0.775}, {-1.5, 0.775}, {-1.5, -0.775}};

// Corner values of a rigid motion q = [heave, pitch, roll].
std::vector<double> rigid(const Eigen::Vector3d& q, const std::vector<control::CornerPosition>& corners) {
  std::vector<double> u;
  u.reserve(corners.size());
  for (const auto& c : corners) u.push_back(q[0] - c.x_m * q[1] + c.y_m * q[2]);
  return u;
}

TEST(BodyModes, RecoversARigidMotionAndSeesNothingRedundantInIt) {
  control::BodyModes modes(kSedan);
  const Eigen::Vector3d q(0.3, -0.02, 0.05);
  const auto u = rigid(q, kSedan);
  EXPECT_LT((modes.modal(u.data()) - q).norm(), 1e-12);
  ASSERT_EQ(modes.redundant_count(), 1);
  double r = 1;
  modes.redundant(u.data(), &r);
  EXPECT_NEAR(r, 0.0, 1e-12);
}

TEST(BodyModes, AnOffsetAtOneCornerShowsInTheRedundantCombination) {
  control::BodyModes modes(kSedan);
  auto u = rigid({0.1, 0.01, -0.02}, kSedan);
  u[2] += 1.5;  // RL's accelerometer reads 1.5 m/s^2 too much
  double r = 0;
  modes.redundant(u.data(), &r);
  // For a rectangle the warp combination weighs each corner by 1/2.
  EXPECT_NEAR(std::abs(r), 0.75, 1e-9);
}

TEST(BodyModes, TheRedundantPartInCornerCoordinatesHasTheCombinationsNorm) {
  control::BodyModes modes(kSedan);
  auto u = rigid({0.1, 0.01, -0.02}, kSedan);
  u[2] += 1.5;
  double r = 0;
  modes.redundant(u.data(), &r);
  std::array<double, 4> part{};
  modes.redundant_part(u.data(), part.data());
  double norm_sq = 0;
  for (double p : part) norm_sq += p * p;
  EXPECT_NEAR(std::sqrt(norm_sq), std::abs(r), 1e-12);
  // Each corner of a rectangle carries a quarter of the one combination.
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(modes.redundant_share(i), 0.25, 1e-12);
  EXPECT_NEAR(part[2] / std::sqrt(modes.redundant_share(2)), 0.75, 1e-9);  // RL's error times its weight
}

TEST(BodyModes, AllocationMakesTheWrenchWithTheLeastForceAndWithoutALostCorner) {
  control::BodyModes modes(kSedan);
  const Eigen::Vector3d wrench(200, 1500, -3000);  // N, N m (pitch), N m (roll)
  auto check = [&](const double* f, const std::string& what) {
    Eigen::Vector3d made = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < kSedan.size(); ++i) {
      made += Eigen::Vector3d(1, -kSedan[i].x_m, kSedan[i].y_m) * f[i];
    }
    EXPECT_LT((made - wrench).norm(), 1e-9) << what;
  };
  double f[4];
  modes.allocate(wrench, f);
  check(f, "all corners");
  // Minimum norm: adding a null-space (warp) force pattern only adds norm.
  const double norm = std::hypot(std::hypot(f[0], f[1]), std::hypot(f[2], f[3]));
  // The warp pattern (+, -, -, +) makes no heave, pitch or roll on a rectangle.
  double g[4] = {f[0] + 10, f[1] - 10, f[2] - 10, f[3] + 10};
  check(g, "a warp added");
  EXPECT_LT(norm, std::hypot(std::hypot(g[0], g[1]), std::hypot(g[2], g[3])));
  // FR lost: three corners still make the wrench, FR gets nothing.
  ASSERT_TRUE(modes.set_usable({true, false, true, true}));
  modes.allocate(wrench, f);
  EXPECT_NEAR(f[1], 0.0, 1e-9);
  check(f, "FR lost");
  EXPECT_EQ(modes.redundant_count(), 0);
  // Two lost: the modes are no longer determined.
  EXPECT_FALSE(modes.set_usable({true, false, false, true}));
}

// ---------------------------------------------------------------------------

config::VehicleConfig sedan(const std::vector<std::string>& overrides = {}) {
  auto loaded = config::load_vehicle_config(std::string(SUSPENSION_DEPLOY_DIR) + "/config/sedan.pb.txt", overrides);
  EXPECT_TRUE(loaded.ok());
  return loaded.value;
}

// Drives a supervisor core with a body at rest and every corner reporting.
struct Harness {
  config::VehicleConfig vehicle;
  supervisor::SupervisorCore core;
  std::vector<double> accel = std::vector<double>(4, 0.0), deflection = std::vector<double>(4, 0.0);
  double t_s = 0;
  std::uint64_t sequence = 0;
  std::vector<bool> reporting = std::vector<bool>(4, true);
  std::array<bool, 4> lost{};  // a corner's sample did not arrive (its values NaN)
  std::vector<diagnosis::CornerFaultReport> reports = std::vector<diagnosis::CornerFaultReport>(4);

  explicit Harness(config::VehicleConfig v) : vehicle(std::move(v)), core(vehicle) {}

  // Runs for `seconds` at 1 kHz: samples every ms, reports every 20 ms,
  // ticks every 10 ms; returns the last demands.
  std::vector<supervisor::CornerDemandOut> run(double seconds, const supervisor::VehicleMotionIn& motion = {}) {
    std::vector<supervisor::CornerDemandOut> out;
    const int n = static_cast<int>(std::lround(seconds * 1000));
    for (int k = 0; k < n; ++k) {
      ++sequence;
      t_s = static_cast<double>(sequence - 1) * 1e-3;
      if (motion.valid) {
        auto m = motion;
        m.sample_time_ns = static_cast<std::int64_t>(sequence - 1) * 1'000'000;
        core.observe_motion(m);
      }
      core.observe_samples(accel.data(), deflection.data(), lost.data(), t_s);
      if (sequence % 20 == 0) {
        for (int i = 0; i < 4; ++i) {
          if (!reporting[static_cast<std::size_t>(i)]) continue;
          supervisor::CornerReportIn r;
          r.sequence = sequence;
          r.t_s = t_s;
          r.faults = reports[static_cast<std::size_t>(i)];
          r.fail_safe = r.faults.health == diagnosis::Health::kFailSafe;
          core.observe_corner_report(i, r);
        }
      }
      if ((sequence - 1) % 10 == 0) out = core.step(t_s);
    }
    return out;
  }
};

TEST(SupervisorCore, HoldsTheRollMomentOfALaneChangeAndThePitchMomentOfBraking) {
  // Active corners: the allocation is not cut by the semi-active limit.
  Harness h(sedan({"corner[FL].active_actuator.fitted=true", "corner[FR].active_actuator.fitted=true",
                   "corner[RL].active_actuator.fitted=true", "corner[RR].active_actuator.fitted=true"}));
  supervisor::VehicleMotionIn motion;
  motion.valid = true;
  motion.speed_mps = 20;
  motion.lateral_accel_mps2 = 4;  // to the left: the body rolls left side up
  // Steered for it (neutral steer), so the preview sees a steady state.
  motion.steering_angle_rad = config::wheelbase_m(h.vehicle) * 4 / (20 * 20);
  auto d = h.run(0.5, motion);
  ASSERT_EQ(h.core.health().health, diagnosis::Health::kOk);
  const double m = 1400, height = 0.55;
  double roll = 0, pitch = 0, heave = 0;
  for (int i = 0; i < 4; ++i) {
    const auto& c = h.vehicle.corner(i);
    heave += d[static_cast<std::size_t>(i)].force_demand_n;
    pitch += -c.x_m() * d[static_cast<std::size_t>(i)].force_demand_n;
    roll += c.y_m() * d[static_cast<std::size_t>(i)].force_demand_n;
  }
  EXPECT_NEAR(roll, -m * height * 4, 1e-6);  // against m h ay (full_car.cpp), feed-forward gain 1
  EXPECT_NEAR(pitch, 0, 1e-6);
  EXPECT_NEAR(heave, 0, 1e-6);
  motion.lateral_accel_mps2 = 0;
  motion.steering_angle_rad = 0;
  motion.longitudinal_accel_mps2 = -5;  // braking: nose down
  motion.brake_pressure_pa = 5 / (h.vehicle.handling().deceleration_per_brake_pressure_mps2pmpa() * 1e-6);
  d = h.run(0.1, motion);
  pitch = 0;
  for (int i = 0; i < 4; ++i) pitch += -h.vehicle.corner(i).x_m() * d[static_cast<std::size_t>(i)].force_demand_n;
  EXPECT_NEAR(pitch, m * height * -5, 1e-6);
  // The front corners pull the nose up (push up), the rear ones down.
  EXPECT_GT(d[0].force_demand_n, 0);
  EXPECT_LT(d[2].force_demand_n, 0);
}

TEST(ManoeuvrePreview, LeadsByThePreviewAndKeepsTheMeasuredSteadyState) {
  supervisor::ManoeuvrePreviewParams p;
  p.preview_s = 0.025;
  p.wheelbase_m = 2.7;
  p.lateral_time_constant_s = 0.1;
  p.longitudinal_time_constant_s = 0.05;
  p.deceleration_per_brake_pressure_mps2ppa = 1e-6;
  supervisor::VehicleMotionIn m;
  m.valid = true;
  m.speed_mps = 20;
  // Steered for 4 m/s^2, the car at 1 so far: a quarter of the way on.
  m.steering_angle_rad = 2.7 * 4.0 / 400.0;
  m.lateral_accel_mps2 = 1.0;
  EXPECT_NEAR(supervisor::preview_manoeuvre(p, m).lateral_mps2, 1.0 + 0.25 * 3.0, 1e-12);
  m.lateral_accel_mps2 = 4.0;  // there: the measured value stands
  EXPECT_NEAR(supervisor::preview_manoeuvre(p, m).lateral_mps2, 4.0, 1e-12);
  // Braking at 6 MPa with -2 m/s^2 so far: half of the way to -6 (T/tau 0.5).
  m.brake_pressure_pa = 6e6;
  m.longitudinal_accel_mps2 = -2.0;
  EXPECT_NEAR(supervisor::preview_manoeuvre(p, m).longitudinal_mps2, -4.0, 1e-12);
  // Released with the car still slowing: towards 0.
  m.brake_pressure_pa = 0;
  EXPECT_NEAR(supervisor::preview_manoeuvre(p, m).longitudinal_mps2, -1.0, 1e-12);
  // Accelerating (no brake): as measured.
  m.longitudinal_accel_mps2 = 2.0;
  EXPECT_DOUBLE_EQ(supervisor::preview_manoeuvre(p, m).longitudinal_mps2, 2.0);
  // A steering or brake value the node dropped (NaN), no speed, or no
  // preview: the measured accelerations.
  m.lateral_accel_mps2 = 1.0;
  m.brake_pressure_pa = std::nan("");
  m.longitudinal_accel_mps2 = -2.0;
  m.steering_angle_rad = std::nan("");
  EXPECT_DOUBLE_EQ(supervisor::preview_manoeuvre(p, m).lateral_mps2, 1.0);
  EXPECT_DOUBLE_EQ(supervisor::preview_manoeuvre(p, m).longitudinal_mps2, -2.0);
  m.steering_angle_rad = 0.04;
  m.speed_mps = std::nan("");
  EXPECT_DOUBLE_EQ(supervisor::preview_manoeuvre(p, m).lateral_mps2, 1.0);
  m.speed_mps = 20;
  p.preview_s = 0;
  EXPECT_DOUBLE_EQ(supervisor::preview_manoeuvre(p, m).lateral_mps2, 1.0);
}

// Against the car it anticipates (the simulator's DriveProfile with the
// same response): over a lane change and a braking, the preview is nearer
// the acceleration the car has a preview later than the measurement is.
TEST(ManoeuvrePreview, IsNearerTheComingAccelerationThanTheMeasurementOverALaneChangeAndBraking) {
  const double dt = 0.001, preview = 0.025;
  const dynamics::DriveResponse response{0.12, 0.08, 1e-6};
  dynamics::DriveProfile drive(20.0, {},
                               {{dynamics::ManoeuvreParams::Kind::kLaneChange, 0.5, 2.5, 6.0, 0.5},
                                {dynamics::ManoeuvreParams::Kind::kBraking, 3.5, 2.0, 6.0, 0.3}},
                               2.7, response);
  supervisor::ManoeuvrePreviewParams p{preview, 2.7, response.lateral_time_constant_s,
                                       response.longitudinal_time_constant_s,
                                       response.deceleration_per_brake_pressure_mps2ppa};
  std::vector<supervisor::VehicleMotionIn> motions;
  std::vector<double> ay, ax;
  while (drive.state().time_s < 6.5) {
    drive.step(dt);
    const auto& s = drive.state();
    supervisor::VehicleMotionIn m;
    m.valid = true;
    m.speed_mps = s.speed_mps;
    m.lateral_accel_mps2 = s.lateral_accel_mps2;
    m.longitudinal_accel_mps2 = s.longitudinal_accel_mps2;
    m.steering_angle_rad = s.steering_angle_rad;
    m.brake_pressure_pa = s.brake_pressure_pa;
    motions.push_back(m);
    ay.push_back(s.lateral_accel_mps2);
    ax.push_back(s.longitudinal_accel_mps2);
  }
  const auto steps = static_cast<std::size_t>(std::lround(preview / dt));
  double lat_measured = 0, lat_preview = 0, lon_measured = 0, lon_preview = 0;
  for (std::size_t k = 0; k + steps < motions.size(); ++k) {
    const auto ahead = supervisor::preview_manoeuvre(p, motions[k]);
    lat_measured += std::pow(ay[k + steps] - ay[k], 2);
    lat_preview += std::pow(ay[k + steps] - ahead.lateral_mps2, 2);
    lon_measured += std::pow(ax[k + steps] - ax[k], 2);
    lon_preview += std::pow(ax[k + steps] - ahead.longitudinal_mps2, 2);
  }
  std::printf(
      "squared error of the acceleration %.0f ms ahead: lateral %.4g by the preview, %.4g as measured; "
      "longitudinal %.4g, %.4g\n",
      1000 * preview, lat_preview, lat_measured, lon_preview, lon_measured);
  EXPECT_LT(lat_preview, 0.02 * lat_measured) << lat_preview << " vs " << lat_measured;
  EXPECT_LT(lon_preview, 0.02 * lon_measured) << lon_preview << " vs " << lon_measured;
}

TEST(SupervisorCore, SemiActiveDemandsStayWithinTheirLimitAndKeepTheirDirection) {
  Harness h(sedan());
  supervisor::VehicleMotionIn motion;
  motion.valid = true;
  motion.lateral_accel_mps2 = 8;
  const auto d = h.run(0.3, motion);
  double largest = 0, roll = 0;
  for (int i = 0; i < 4; ++i) {
    largest = std::max(largest, std::abs(d[static_cast<std::size_t>(i)].force_demand_n));
    roll += h.vehicle.corner(i).y_m() * d[static_cast<std::size_t>(i)].force_demand_n;
  }
  EXPECT_NEAR(largest, h.vehicle.supervisor().semi_active_force_limit_n(), 1e-6);
  EXPECT_LT(roll, 0);
}

TEST(SupervisorCore, ALostCornerLeavesTheAllocationItsPartnerHoldsTheFailSafeFloorTwoMakeTheVehicleFailSafe) {
  Harness h(sedan({"corner[FL].active_actuator.fitted=true", "corner[FR].active_actuator.fitted=true",
                   "corner[RL].active_actuator.fitted=true", "corner[RR].active_actuator.fitted=true"}));
  supervisor::VehicleMotionIn motion;
  motion.valid = true;
  motion.lateral_accel_mps2 = 4;
  h.run(0.5, motion);
  h.reporting[1] = false;  // FR goes quiet, for longer than corner_timeout_s
  auto d = h.run(h.vehicle.supervisor().corner_timeout_s() + 0.05, motion);
  const auto& health = h.core.health();
  EXPECT_FALSE(health.corners[1].alive);
  EXPECT_EQ(health.corners[1].health, diagnosis::Health::kLost);
  EXPECT_EQ(health.health, diagnosis::Health::kDegraded);
  EXPECT_EQ(d[1].force_demand_n, 0.0);
  EXPECT_FALSE(std::isfinite(d[2].damping_demand_nspm));
  EXPECT_EQ(d[0].damping_demand_nspm,
            h.vehicle.corner(1).damper_actuator().fail_safe_damping_nspm());  // FL, FR's partner
  double roll = 0;
  for (int i = 0; i < 4; ++i) roll += h.vehicle.corner(i).y_m() * d[static_cast<std::size_t>(i)].force_demand_n;
  EXPECT_NEAR(roll, -1400 * 0.55 * 4, 1e-6);  // the other three still hold it
  for (const auto& x : d) EXPECT_FALSE(x.fail_safe);
  // RL reports fail-safe as well: two corners without control.
  h.reports[2].health = diagnosis::Health::kFailSafe;
  d = h.run(0.1, motion);
  EXPECT_EQ(h.core.health().health, diagnosis::Health::kFailSafe);
  for (const auto& x : d) EXPECT_TRUE(x.fail_safe);
  // Both back: healthy again.
  h.reporting[1] = true;
  h.reports[2].health = diagnosis::Health::kOk;
  d = h.run(0.1, motion);
  EXPECT_EQ(h.core.health().health, diagnosis::Health::kOk);
  for (const auto& x : d) EXPECT_FALSE(x.fail_safe);
}

// Fault codes go by the corner's place on the vehicle, not by the order the
// configuration lists the corners in (issue 27): the same corner has the
// same codes at its corner service and at the supervisor, in any order.
TEST(FaultCodes, FollowTheCornersPlaceNotTheConfigurationsOrder) {
  const auto car = sedan();
  EXPECT_EQ(diagnosis::code_positions(car), (std::vector<int>{0, 1, 2, 3}));  // FL FR RL RR
  auto van = config::load_vehicle_config(std::string(SUSPENSION_DEPLOY_DIR) + "/config/van6.pb.txt", {});
  ASSERT_TRUE(van.ok());
  EXPECT_EQ(diagnosis::code_positions(van.value), (std::vector<int>{0, 1, 2, 3, 4, 5}));  // FL FR ML MR RL RR
  // The sedan listed RR, RL, FR, FL.
  config::VehicleConfig reversed = car;
  std::reverse(reversed.mutable_corner()->begin(), reversed.mutable_corner()->end());
  ASSERT_EQ(reversed.corner(0).id(), "RR");
  const supervisor::SupervisorCore listed(car), reordered(reversed);
  for (int i = 0; i < car.corner_size(); ++i) {
    int j = 0;
    while (reversed.corner(j).id() != car.corner(i).id()) ++j;
    SCOPED_TRACE(car.corner(i).id());
    EXPECT_EQ(diagnosis::code_position(car, i), diagnosis::code_position(reversed, j));
    const std::uint32_t stuck = diagnosis::fault_code(diagnosis::code_position(car, i), config::SENSOR_STUCK);
    const std::uint32_t worn = diagnosis::fault_code(diagnosis::code_position(car, i), config::DAMPING_CHANGE);
    EXPECT_EQ(stuck, static_cast<std::uint32_t>(100 * (i + 1) + config::SENSOR_STUCK));
    EXPECT_TRUE(corner::CornerCore(car, i).fault_memory().supports(stuck));
    EXPECT_TRUE(corner::CornerCore(reversed, j).fault_memory().supports(stuck));
    EXPECT_TRUE(listed.fault_memory().supports(worn));
    EXPECT_TRUE(reordered.fault_memory().supports(worn));
  }
  // A corner a little behind its partner is still on its axle; a missing
  // index has no place.
  config::VehicleConfig skewed = car;
  skewed.mutable_corner(1)->set_x_m(car.corner(1).x_m() - 0.05);
  EXPECT_EQ(diagnosis::code_positions(skewed), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(diagnosis::code_position(car, 7), -1);
}

// A vehicle that stops sends no sample to tick on (issue 27): the node's
// marks are applied at once, as the next tick would apply them.
TEST(SupervisorCore, CornersMarkedLostAreLostWithoutATickAndTheNextTickAgrees) {
  Harness h(sedan());
  h.run(0.501);  // the last reports (at 0.5 s) applied by the tick after them
  ASSERT_EQ(h.core.health().health, diagnosis::Health::kOk);
  EXPECT_FALSE(h.core.apply_losses()) << "nothing marked: nothing changes";
  h.core.mark_corner_lost(1);
  ASSERT_TRUE(h.core.apply_losses());
  EXPECT_TRUE(h.core.health_changed());
  EXPECT_FALSE(h.core.health().corners[1].alive);
  EXPECT_EQ(h.core.health().corners[1].health, diagnosis::Health::kLost);
  EXPECT_EQ(h.core.health().health, diagnosis::Health::kDegraded);
  EXPECT_FALSE(h.core.apply_losses()) << "applied once";
  for (int i : {0, 2, 3}) h.core.mark_corner_lost(i);
  ASSERT_TRUE(h.core.apply_losses());
  for (const auto& c : h.core.health().corners) EXPECT_EQ(c.health, diagnosis::Health::kLost);
  EXPECT_EQ(h.core.health().health, diagnosis::Health::kFailSafe);
  // Ticks again without reports: the same. Reports again: alive.
  h.reporting.assign(4, false);
  h.run(0.05);
  EXPECT_EQ(h.core.health().health, diagnosis::Health::kFailSafe);
  for (const auto& c : h.core.health().corners) EXPECT_FALSE(c.alive);
  h.reporting.assign(4, true);
  h.run(0.1);
  EXPECT_EQ(h.core.health().health, diagnosis::Health::kOk);
  for (const auto& c : h.core.health().corners) EXPECT_TRUE(c.alive);
}

// A sample lost on the way holds the corner's last value for five samples
// (the force balance's filters keep their time axis: skipped, at 10 % loss
// they read the dampers a quarter weak); one the sensor calls invalid is
// never held, nor is anything across it.
TEST(SupervisorCore, ALostSampleHoldsTheCornersLastValueForFiveSamplesAnInvalidOneNever) {
  Harness h(sedan());
  h.accel.assign(4, 0.1);
  h.deflection.assign(4, 0.002);
  h.run(0.01);
  ASSERT_EQ(h.core.held_samples(), 0U);
  auto lose = [&](int corner, bool lost, double seconds) {
    const auto k = static_cast<std::size_t>(corner);
    h.lost[k] = lost;
    h.accel[k] = h.deflection[k] = std::nan("");
    h.run(seconds);
    h.lost[k] = false;
    h.accel[k] = 0.1;
    h.deflection[k] = 0.002;
  };
  lose(2, true, 0.008);  // eight lost in a row: five held, then none
  EXPECT_EQ(h.core.held_samples(), 5U);
  h.run(0.001);  // one arrives: the count starts again
  lose(2, true, 0.003);
  EXPECT_EQ(h.core.held_samples(), 8U);
  h.run(0.001);
  lose(1, false, 0.004);  // invalid: not held
  EXPECT_EQ(h.core.held_samples(), 8U);
  lose(1, true, 0.002);  // lost right after the invalid ones: nothing to hold
  EXPECT_EQ(h.core.held_samples(), 8U);
  h.run(0.001);
  lose(0, true, 0.001);  // and after a valid one again, held
  EXPECT_EQ(h.core.held_samples(), 9U);
}

TEST(SupervisorCore, AnInconsistentAccelerometerIsAVehicleFaultIsolatedWithTheCornersResidual) {
  Harness h(sedan());
  h.run(1.0);
  // RL's accelerometer has an offset; RL's own parity check suspects it.
  h.accel[2] = 1.5;
  diagnosis::FaultEntry parity;
  parity.type = config::PARITY_RESIDUAL;
  parity.phase = diagnosis::FaultPhase::kSuspected;
  h.reports[2].faults.push_back(parity);
  const auto demands = h.run(1.0);
  EXPECT_NEAR(std::abs(h.core.body_motion().accel_consistency_residual_mps2), 0.75, 0.01);
  // Isolated by its mean: RL is told to fail-safe, and its reading left the
  // modal estimate (the body is still: heave 0, not 1.5 / 4).
  EXPECT_EQ(h.core.accel_consistency().corner(), 2);
  EXPECT_EQ(h.core.accel_consistency().kind(), config::BODY_ACCEL_OFFSET);
  EXPECT_TRUE(demands[2].fail_safe);
  EXPECT_FALSE(demands[0].fail_safe);
  EXPECT_NEAR(h.core.body_motion().heave_accel_mps2, 0.0, 1e-9);
  bool found = false;
  for (const auto& f : h.core.health().faults) {
    if (f.fault.type == config::ACCEL_CONSISTENCY) {
      found = true;
      EXPECT_EQ(f.corner, 2);
      EXPECT_EQ(f.fault.phase, diagnosis::FaultPhase::kConfirmed);
    }
  }
  EXPECT_TRUE(found);
  EXPECT_EQ(h.core.health().health, diagnosis::Health::kDegraded);
}

}  // namespace
}  // namespace suspension

// ---------------------------------------------------------------------------
// The vehicle-level accelerometer check on its own, over four accelerometers
// on a rigid plate (FL, FR, RL, RR at x = +-1.3 m, y = +-0.75 m), where
// 0.5 (a_FL - a_FR - a_RL + a_RR) is the redundant combination.

namespace suspension::accel_check {

struct Plate {
  std::mt19937 noise_source{7};
  std::normal_distribution<double> noise{0.0, 0.02};
  double offset[4] = {0, 0, 0, 0}, gain[4] = {1, 1, 1, 1};

  // Readings at time t (heave, pitch and roll accelerations of a body on a
  // rough road, plus sensor noise and the faults set).
  std::array<double, 4> read(double t) {
    const double pi2 = 2 * M_PI;
    const double heave = 0.8 * std::sin(pi2 * 1.3 * t) + 0.3 * std::sin(pi2 * 7.0 * t);
    const double pitch = 0.5 * std::sin(pi2 * 1.7 * t + 1.0), roll = 0.6 * std::sin(pi2 * 2.1 * t + 2.0);
    const double x[4] = {1.3, 1.3, -1.3, -1.3}, y[4] = {0.75, -0.75, 0.75, -0.75};
    std::array<double, 4> a{};
    for (int i = 0; i < 4; ++i) a[i] = gain[i] * (heave + x[i] * pitch + y[i] * roll) + offset[i] + noise(noise_source);
    return a;
  }
};

struct CheckRun {
  supervisor::AccelConsistencyCheck check;
  Plate plate;
  double t = 0;
  explicit CheckRun(double learn_s) : check(params(learn_s), 4) {}
  static supervisor::AccelConsistencyParams params(double learn_s) {
    supervisor::AccelConsistencyParams p;
    p.learn_period_s = learn_s;
    p.redundant_share.assign(4, 0.25);  // the combination's weights, 0.5 each, squared
    return p;
  }
  // Runs `seconds`; returns the first time `done` held at a tick (NaN: never).
  double run(double seconds, const std::function<bool(const supervisor::AccelConsistencyCheck&)>& done = {}) {
    double first = std::nan("");
    const int n = static_cast<int>(std::lround(seconds * 1000));
    for (int k = 0; k < n; ++k) {
      t += 1e-3;
      const auto a = plate.read(t);
      // The redundant part per corner: the combination r times its weights
      // (0.5, -0.5, -0.5, 0.5).
      const double r = 0.5 * (a[0] - a[1] - a[2] + a[3]);
      const std::array<double, 4> part{0.5 * r, -0.5 * r, -0.5 * r, 0.5 * r};
      check.observe(part.data(), a.data(), t);
      if (k % 10 == 0) {
        check.evaluate(t, -1);
        if (done && std::isnan(first) && done(check)) first = t;
      }
    }
    return first;
  }
};

bool detected(const supervisor::AccelConsistencyCheck& c) {
  return c.fault().active();
}

TEST(AccelConsistency, QuietOnAMovingRigidBody) {
  CheckRun r(5.0);
  const double alarm = r.run(120.0, [](const auto& c) { return c.fault().phase() != diagnosis::FaultPhase::kNone; });
  EXPECT_TRUE(std::isnan(alarm)) << "suspected at " << alarm << " s";
  EXPECT_TRUE(r.check.learned());
  EXPECT_DOUBLE_EQ(r.check.threshold_mps2(), 0.05) << "noise 0.02 m/s^2 per sensor stays under the floor";
}

TEST(AccelConsistency, AnOffsetIsFoundWithin50msAndIsolatedToItsCorner) {
  CheckRun r(5.0);
  r.run(10.0);
  r.plate.offset[2] = 0.6;  // RL, 3 % of a 20 m/s^2 full scale
  const double t0 = r.t;
  const double found = r.run(0.1, detected);
  ASSERT_FALSE(std::isnan(found));
  EXPECT_LE(found - t0, 0.05);
  const double isolated = r.run(2.0, [](const auto& c) { return c.kind() != config::FAULT_NONE; });
  ASSERT_FALSE(std::isnan(isolated));
  EXPECT_EQ(r.check.corner(), 2);
  EXPECT_EQ(r.check.kind(), config::BODY_ACCEL_OFFSET);
  std::printf("offset 0.6 m/s^2 at RL: detected after %.0f ms, isolated after %.2f s\n", 1e3 * (found - t0),
              isolated - t0);
}

TEST(AccelConsistency, AGainErrorIsFoundWithin3sAndIsolatedToItsCorner) {
  CheckRun r(5.0);
  r.run(10.0);
  r.plate.gain[1] = 1.2;  // FR +20 %
  const double t0 = r.t;
  const double found = r.run(3.0, detected);
  ASSERT_FALSE(std::isnan(found));
  EXPECT_LE(found - t0, 3.0);
  r.run(3.0);
  EXPECT_EQ(r.check.corner(), 1);
  EXPECT_EQ(r.check.kind(), config::BODY_ACCEL_GAIN);
  std::printf("gain +20 %% at FR: detected after %.0f ms\n", 1e3 * (found - t0));
}

TEST(AccelConsistency, AFaultDuringLearningIsNotLearnedAsNormal) {
  CheckRun r(5.0);
  r.run(1.0);
  r.plate.offset[0] = 0.6;  // FL, while still learning
  r.run(8.0);
  EXPECT_TRUE(r.check.learned());
  EXPECT_LT(r.check.threshold_mps2(), 0.1);
  EXPECT_TRUE(r.check.fault().active());
  EXPECT_EQ(r.check.corner(), 0);
  EXPECT_EQ(r.check.kind(), config::BODY_ACCEL_OFFSET);
}

// From the first sample, the filtered combination rises through every
// threshold it could learn: learning may raise the threshold only to the
// configured budget (max_threshold_mps2, 0.1), so a sensor faulty at the
// start is found, not learned (unbounded, the threshold followed the rise
// to 0.5-1.8 m/s^2 in the simulator and the fault was never found).
TEST(AccelConsistency, AnOffsetPresentFromTheStartIsFoundAndIsolated) {
  CheckRun r(5.0);
  r.plate.offset[2] = 0.6;  // RL
  const double found = r.run(1.0, detected);
  ASSERT_FALSE(std::isnan(found));
  EXPECT_LE(found, 0.05);
  r.run(9.0);
  EXPECT_TRUE(r.check.learned());
  EXPECT_LE(r.check.threshold_mps2(), 0.1);
  EXPECT_EQ(r.check.corner(), 2);
  EXPECT_EQ(r.check.kind(), config::BODY_ACCEL_OFFSET);
}

TEST(AccelConsistency, AGainErrorPresentFromTheStartIsFoundAndIsolated) {
  CheckRun r(5.0);
  r.plate.gain[1] = 1.2;  // FR +20 %
  const double found = r.run(3.0, detected);
  ASSERT_FALSE(std::isnan(found));
  r.run(7.0);
  EXPECT_LE(r.check.threshold_mps2(), 0.1);
  EXPECT_EQ(r.check.corner(), 1);
  EXPECT_EQ(r.check.kind(), config::BODY_ACCEL_GAIN);
}

TEST(AccelConsistency, ARestoredThresholdBeyondTheBudgetIsRefused) {
  supervisor::AccelConsistencyCheck check(CheckRun::params(5.0), 4);
  supervisor::AccelConsistencyReferences saved;
  saved.set_sample_period_s(1e-3);
  saved.set_threshold_mps2(1.8);  // what an unbounded learning made of an offset
  std::string why;
  EXPECT_FALSE(check.restore_references(saved, why));
  EXPECT_NE(why.find("outside the configured"), std::string::npos) << why;
  saved.set_threshold_mps2(0.08);
  EXPECT_TRUE(check.restore_references(saved, why)) << why;
  EXPECT_DOUBLE_EQ(check.threshold_mps2(), 0.08);
}

// Six accelerometers on a plate of three axles (a six-wheeler: x = 1.8,
// 0, -1.6 m): three redundant combinations. The check reads them all, so
// a middle-axle sensor is seen and named like any other (with the first
// combination alone, ML's offset and gain on the shipped van6 went
// unnoticed).
struct SixCornerRun {
  std::vector<control::CornerPosition> positions{{1.8, 0.9}, {1.8, -0.9}, {0, 0.9},
                                                 {0, -0.9},  {-1.6, 0.9}, {-1.6, -0.9}};
  control::BodyModes modes{positions};
  supervisor::AccelConsistencyCheck check{params(modes), 6};
  std::mt19937 noise_source{11};
  std::normal_distribution<double> noise{0.0, 0.02};
  double offset[6] = {}, gain[6] = {1, 1, 1, 1, 1, 1};
  double t = 0;

  static supervisor::AccelConsistencyParams params(const control::BodyModes& m) {
    supervisor::AccelConsistencyParams p;
    p.learn_period_s = 5;
    for (int i = 0; i < m.corner_count(); ++i) p.redundant_share.push_back(m.redundant_share(i));
    return p;
  }
  void run(double seconds) {
    std::array<double, 6> a{}, part{};
    for (int k = 0; k < static_cast<int>(std::lround(seconds * 1000)); ++k) {
      t += 1e-3;
      const double pi2 = 2 * M_PI;
      const double heave = 0.8 * std::sin(pi2 * 1.3 * t) + 0.3 * std::sin(pi2 * 7.0 * t);
      const double pitch = 0.5 * std::sin(pi2 * 1.7 * t + 1.0), roll = 0.6 * std::sin(pi2 * 2.1 * t + 2.0);
      for (std::size_t i = 0; i < 6; ++i) {
        const auto& c = positions[i];
        a[i] = gain[i] * (heave - c.x_m * pitch + c.y_m * roll) + offset[i] + noise(noise_source);
      }
      modes.redundant_part(a.data(), part.data());
      check.observe(part.data(), a.data(), t);
      if (k % 10 == 0) check.evaluate(t, -1);
    }
  }
};

TEST(AccelConsistency, EveryCombinationCountsOnSixCorners) {
  for (int corner : {2, 3, 5}) {
    SixCornerRun offset_run;
    offset_run.run(10.0);
    EXPECT_FALSE(offset_run.check.fault().active());
    offset_run.offset[corner] = 0.6;
    offset_run.run(2.0);
    EXPECT_TRUE(offset_run.check.fault().active()) << corner;
    EXPECT_EQ(offset_run.check.corner(), corner);
    EXPECT_EQ(offset_run.check.kind(), config::BODY_ACCEL_OFFSET);

    SixCornerRun gain_run;
    gain_run.run(10.0);
    gain_run.gain[corner] = 1.2;
    gain_run.run(3.0);
    EXPECT_TRUE(gain_run.check.fault().active()) << corner;
    EXPECT_EQ(gain_run.check.corner(), corner);
    EXPECT_EQ(gain_run.check.kind(), config::BODY_ACCEL_GAIN);
  }
}

TEST(AccelConsistency, RemovedFaultHeals) {
  CheckRun r(5.0);
  r.run(10.0);
  r.plate.offset[3] = -0.6;
  r.run(2.0);
  ASSERT_EQ(r.check.kind(), config::BODY_ACCEL_OFFSET);
  r.plate.offset[3] = 0;
  r.run(7.0);  // heal time 5 s
  EXPECT_EQ(r.check.fault().phase(), diagnosis::FaultPhase::kHealed);
  EXPECT_EQ(r.check.corner(), -1);
}

}  // namespace suspension::accel_check
