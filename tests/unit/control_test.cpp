// The control library: the Riccati solver against cases with known
// solutions, the design model and its LQ, the observer on a quarter car,
// the realisations (5.3)/(5.4) with their guards and the passivity limit,
// the predictive realisation over the valve's lag,
// and the adaptation level's bumpless redesign.

#include "control/controller_config.h"
#include "control/corner_controller.h"
#include "control/matrix_exponential.h"
#include "control/predictive_realisation.h"
#include "control/quarter_car_design.h"
#include "control/realisation.h"
#include "control/riccati.h"
#include "control/suspension_observer.h"
#include "dynamics/lag.h"
#include "estimation/state_variable_filter.h"
#include "every_field_read.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

namespace suspension::control {
namespace {

TEST(MatrixExponential, RotationIsExact) {
  Eigen::Matrix2d a;
  const double w = 7.3, t = 0.9;
  a << 0, -w, w, 0;
  const Eigen::Matrix2d e = matrix_exponential<2>(a * t);
  EXPECT_NEAR(e(0, 0), std::cos(w * t), 1e-13);
  EXPECT_NEAR(e(1, 0), std::sin(w * t), 1e-13);
  EXPECT_NEAR(e(0, 1), -std::sin(w * t), 1e-13);
}

TEST(MatrixExponential, ZeroOrderHoldOfAnIntegrator) {
  // x' = u: A = 0, B = 1 -> Ad = 1, Bd = dt; x'' = u: Bd = [dt^2/2, dt].
  Eigen::Matrix2d a;
  a << 0, 1, 0, 0;
  const Eigen::Vector2d b(0, 1);
  const auto d = discretize_zoh<2, 1>(a, b, 0.1);
  EXPECT_NEAR(d.a(0, 1), 0.1, 1e-15);
  EXPECT_NEAR(d.b[0], 0.005, 1e-15);
  EXPECT_NEAR(d.b[1], 0.1, 1e-15);
}

// Scalar DARE p = a^2 p - a^2 b^2 p^2 / (r + b^2 p) + q, in closed form:
// b^2 p^2 + (r - a^2 r - q b^2) p - q r = 0.
double scalar_dare(double a, double b, double q, double r) {
  const double c1 = r - a * a * r - q * b * b;
  return (-c1 + std::sqrt(c1 * c1 + 4 * b * b * q * r)) / (2 * b * b);
}

TEST(Riccati, ScalarCasesMatchTheClosedForm) {
  for (const auto& [a, b, q, r] : std::vector<std::array<double, 4>>{
           {1.2, 1.0, 1.0, 1.0}, {0.5, 2.0, 3.0, 0.1}, {0.999, 0.001, 1e-3, 1e-8}, {-1.5, 0.3, 10, 100}}) {
    const auto s = solve_dare<1, 1>(Eigen::Matrix<double, 1, 1>(a), Eigen::Matrix<double, 1, 1>(b),
                                    Eigen::Matrix<double, 1, 1>(q), Eigen::Matrix<double, 1, 1>(r));
    ASSERT_TRUE(s.converged) << a << " " << b;
    const double p = scalar_dare(a, b, q, r);
    EXPECT_NEAR(s.p(0, 0), p, 1e-9 * p) << a << " " << b << " " << q << " " << r;
    EXPECT_NEAR(s.gain(0, 0), a * b * p / (r + b * b * p), 1e-9 * std::abs(a * b * p / (r + b * b * p)));
  }
}

TEST(Riccati, DecoupledSystemSolvesEachAxis) {
  // A = B = I: p_i = (q_i + sqrt(q_i^2 + 4 q_i r_i)) / 2 on each axis.
  const Eigen::Matrix2d i2 = Eigen::Matrix2d::Identity();
  const Eigen::Matrix2d q = Eigen::Vector2d(2.0, 0.01).asDiagonal();
  const Eigen::Matrix2d r = Eigen::Vector2d(0.5, 30.0).asDiagonal();
  const auto s = solve_dare<2, 2>(i2, i2, q, r);
  ASSERT_TRUE(s.converged);
  for (int k = 0; k < 2; ++k) {
    const double expected = (q(k, k) + std::sqrt(q(k, k) * q(k, k) + 4 * q(k, k) * r(k, k))) / 2;
    EXPECT_NEAR(s.p(k, k), expected, 1e-10 * expected);
  }
  EXPECT_NEAR(s.p(0, 1), 0.0, 1e-12);
}

TEST(Riccati, SampledDoubleIntegratorApproachesTheContinuousGain) {
  // x'' = u, J = integral(x^2 + u^2): the continuous LQ gain is [1, sqrt 2].
  Eigen::Matrix2d a;
  a << 0, 1, 0, 0;
  const Eigen::Vector2d b(0, 1);
  const double dt = 1e-4;
  const auto d = discretize_zoh<2, 1>(a, b, dt);
  const Eigen::Matrix2d q = Eigen::Vector2d(1.0, 0.0).asDiagonal() * dt;
  const auto s = solve_dare<2, 1>(d.a, d.b, q, Eigen::Matrix<double, 1, 1>(dt));
  ASSERT_TRUE(s.converged);
  EXPECT_NEAR(s.gain(0, 0), 1.0, 2e-3);
  EXPECT_NEAR(s.gain(0, 1), std::sqrt(2.0), 2e-3);
  EXPECT_LT(s.iterations, 40);  // doubling: a few dozen, not 1/dt
}

TEST(Riccati, CrossTermEqualsTheTransformedProblem) {
  // S in the criterion is the same as A - B R^-1 S', Q - S R^-1 S' without it
  // (the gain then differs by R^-1 S').
  Eigen::Matrix2d a;
  a << 1.0, 0.01, -0.2, 0.98;
  const Eigen::Vector2d b(0.0, 0.01);
  const Eigen::Matrix2d q = Eigen::Vector2d(1.0, 0.5).asDiagonal();
  const Eigen::Matrix<double, 1, 1> r(0.3);
  const Eigen::Vector2d s(0.1, 0.05);
  const auto with = solve_dare<2, 1>(a, b, q, r, s);
  const auto without = solve_dare<2, 1>(a - b * r.inverse() * s.transpose(), b, q - s * r.inverse() * s.transpose(), r);
  ASSERT_TRUE(with.converged && without.converged);
  EXPECT_LT((with.p - without.p).cwiseAbs().maxCoeff(), 1e-9 * with.p.cwiseAbs().maxCoeff());
  EXPECT_LT((with.gain - (without.gain + r.inverse() * s.transpose())).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(QuarterCarDesign, ModelHasTheBodyAndWheelModes) {
  QuarterCarDesignParams p;
  const auto m = quarter_car_model(p);
  const Eigen::VectorXcd poles = Eigen::EigenSolver<DesignMatrix>(m.a).eigenvalues();
  std::vector<double> hz;
  hz.reserve(4);
  for (int k = 0; k < 4; ++k) hz.push_back(std::abs(poles[k]) / (2 * M_PI));
  std::sort(hz.begin(), hz.end());
  // Body sqrt(cB/mB) ~ 1.3 Hz, wheel sqrt((cB + cW)/mW) ~ 12 Hz (docs/equations.md section 2).
  EXPECT_NEAR(hz[0], std::sqrt(p.spring_npm / p.body_mass_kg) / (2 * M_PI), 0.15);
  EXPECT_NEAR(hz[3], std::sqrt((p.spring_npm + p.tyre_npm) / p.wheel_mass_kg) / (2 * M_PI), 1.0);
}

TEST(QuarterCarDesign, LqStabilisesAndTradesComfortForForce) {
  QuarterCarDesignParams p;
  LqWeights cheap{1, 1e-7, 100, 1e-9}, dear{1, 1e-7, 100, 1e-5};
  const auto a = design_lq(p, cheap, 1e-3), b = design_lq(p, dear, 1e-3);
  ASSERT_TRUE(a.ok && b.ok);
  EXPECT_LT(a.closed_loop_spectral_radius, 1.0);
  EXPECT_LT(a.residual, 1e-8);
  // A dearer force gives a smaller gain.
  EXPECT_GT(a.gain.norm(), b.gain.norm());
  // The body-velocity gain is a sky damper: force against zB'.
  EXPECT_GT(a.gain(0, 1), 0.0);
}

TEST(SuspensionObserver, TracksTheQuarterCarsStatesFromItsSensors) {
  // A linear quarter car on a white road velocity, with sensor noise.
  QuarterCarDesignParams p;
  const auto m = quarter_car_model(p);
  const double dt = 1e-3;
  ObserverParams op;
  op.body_mass_kg = p.body_mass_kg;
  op.wheel_mass_kg = p.wheel_mass_kg;
  op.spring_npm = p.spring_npm;
  op.tyre_npm = p.tyre_npm;
  SuspensionObserver observer(op);
  ASSERT_TRUE(observer.ok());
  std::mt19937 rng(3);
  std::normal_distribution<double> road(0.0, std::sqrt(op.road_velocity_intensity_m2ps / dt));
  std::normal_distribution<double> noise(0.0, 1.0);
  // The plain alternative: differentiate D with the corner's fast
  // state-variable filter (100 Hz).
  estimation::StateVariableFilter differentiator(100.0, dt);
  DesignState x = DesignState::Zero();
  double err_vb = 0, err_ddot = 0, err_svf = 0, sq_vb = 0, sq_ddot = 0;
  for (int k = 0; k < 60000; ++k) {
    const double rdot = road(rng);
    const DesignState dx = m.a * x + m.g * rdot;
    x += dx * dt;  // fine enough at 1 kHz for this check
    const double accel = (m.c.row(0) * x)(0, 0);
    const double measured_deflection = -x[0] + 2e-4 * noise(rng);
    observer.step(measured_deflection, accel + 0.02 * noise(rng));
    differentiator.step(measured_deflection);
    if (k < 5000) continue;
    const auto s = observer.states();
    err_vb += std::pow(s.body_velocity_mps - x[1], 2);
    sq_vb += x[1] * x[1];
    err_ddot += std::pow(s.deflection_velocity_mps - (x[3] - x[1]), 2);
    sq_ddot += std::pow(x[3] - x[1], 2);
    err_svf += std::pow(differentiator.derivative() - (x[3] - x[1]), 2);
  }
  EXPECT_LT(std::sqrt(err_vb / sq_vb), 0.1);
  // White road velocity moves Ddot afresh every sample, and only D shows
  // it (one integration later, under 0.2 mm noise): about 19 % is the
  // floor here. The observer still beats differentiating the deflection
  // sensor (about 26 %).
  EXPECT_LT(std::sqrt(err_ddot / sq_ddot), 0.85 * std::sqrt(err_svf / sq_ddot));
  EXPECT_LT(std::sqrt(err_ddot / sq_ddot), 0.25);
}

TEST(SemiActiveRealisation, RealisesClipsHoldsAndStaysPassive) {
  SemiActiveRealisation r({100, 5000, 0.005}, 1500);
  EXPECT_DOUBLE_EQ(r.damping_for_force(200.0, 0.1), 2000.0);   // (5.4)
  EXPECT_DOUBLE_EQ(r.damping_for_force(2000.0, 0.1), 5000.0);  // clipped to dB_max
  EXPECT_DOUBLE_EQ(r.damping_for_force(-200.0, 0.1), 100.0);   // against Ddot: a damper cannot push
  EXPECT_DOUBLE_EQ(r.damping_for_force(300.0, 0.2), 1500.0);
  EXPECT_DOUBLE_EQ(r.damping_for_force(-50.0, 0.001), 1500.0);     // guard: last value held
  EXPECT_DOUBLE_EQ(r.damping_for_force(100.0, 0.1, 0.5), 2000.0);  // fade 0.5: command twice
}

// A quarter car in motion: the wheel rising into the body.
ObservedStates moving_corner() {
  ObservedStates s;
  s.deflection_m = 0.01;
  s.body_velocity_mps = 0.05;
  s.wheel_velocity_mps = 0.35;
  s.deflection_velocity_mps = 0.30;
  s.tyre_deflection_m = -0.002;
  s.suspension_force_n = 1500 * 0.30;  // a 1500 N s/m damper, nothing else
  return s;
}

TEST(PredictiveRealisation, AskedForTheDampingItRealisesItHoldsIt) {
  const PredictiveRealisation r({0.01, 0.5, 0.008, 0.002, 0.001});
  ASSERT_TRUE(r.enabled());
  const auto law = [](const ObservedStates& s) { return 1500 * s.deflection_velocity_mps; };
  EXPECT_NEAR(r.damping(ObserverParams{}, moving_corner(), 1500, 1500, law), 1500, 1e-9);
}

TEST(PredictiveRealisation, LeadsTheValvesLagAndTheRateWeightHoldsItBack) {
  // The valve realises 500 N s/m and was last asked for 500; the law now
  // wants 3000. Without a rate weight the command overshoots 3000 so that
  // the lagging valve's damping over the horizon averages to it, and the
  // valve, driven by it, passes 3000 within the horizon.
  const ObservedStates now = moving_corner();
  const auto law = [](const ObservedStates& s) { return 3000 * s.deflection_velocity_mps; };
  const double free =
      PredictiveRealisation({0.01, 0.0, 0.008, 0.002, 0.001}).damping(ObserverParams{}, now, 500, 500, law);
  EXPECT_GT(free, 3000);
  dynamics::DeadTime dead(0.002, 0.001, 500);
  dynamics::FirstOrderLag lag(0.008, 0.001, 500);
  for (int j = 0; j < 10; ++j) lag.step(dead.step(free));
  EXPECT_GT(lag.value(), 3000);
  // The rate weight prices moving the valve: the heavier, the closer to
  // the last command.
  const double light =
      PredictiveRealisation({0.01, 0.5, 0.008, 0.002, 0.001}).damping(ObserverParams{}, now, 500, 500, law);
  const double heavy =
      PredictiveRealisation({0.01, 50, 0.008, 0.002, 0.001}).damping(ObserverParams{}, now, 500, 500, law);
  EXPECT_LT(light, free);
  EXPECT_GT(light, 500);
  EXPECT_LT(heavy - 500, 0.1 * (light - 500));
}

TEST(PredictiveRealisation, HoldsTheLastCommandWhileNothingMovesAndIsOffWithinTheDeadTime) {
  const auto law = [](const ObservedStates&) { return 100.0; };
  // Nothing moves: no velocity to divide by, the last command stands.
  EXPECT_DOUBLE_EQ(PredictiveRealisation({0.01, 0.0, 0.008, 0.002, 0.001}).damping(ObserverParams{}, {}, 800, 900, law),
                   900);
  EXPECT_DOUBLE_EQ(PredictiveRealisation({0.01, 0.5, 0.008, 0.002, 0.001}).damping(ObserverParams{}, {}, 800, 900, law),
                   900);
  // A horizon inside the dead time sees no effect of the command: off.
  EXPECT_FALSE(PredictiveRealisation({0.002, 0.5, 0.008, 0.002, 0.001}).enabled());
  EXPECT_FALSE(PredictiveRealisation({0.0, 0.5, 0.008, 0.002, 0.001}).enabled());
}

TEST(SpringRealisation, RealisesClipsAndHolds) {
  SpringRealisation s({22000, 15000, 35000, 0.002});
  EXPECT_DOUBLE_EQ(s.stiffness_for_force(50.0, 0.01), 27000.0);  // (5.3)
  EXPECT_DOUBLE_EQ(s.stiffness_for_force(500.0, 0.01), 35000.0);
  EXPECT_DOUBLE_EQ(s.stiffness_for_force(-500.0, 0.001), 35000.0);  // guard: held
  EXPECT_DOUBLE_EQ(s.stiffness_for_gain(-10000.0), 15000.0);
}

CornerControllerParams adaptive_params() {
  CornerControllerParams p;
  p.settings.kind = ControllerKind::kAdaptiveLq;
  p.settings.adaptation_blend_s = 0.5;
  p.settings.adaptation_period_s = 0.1;
  p.settings.adaptation_threshold = 0.05;
  p.design.damping_nspm = p.settings.passive_damping_nspm;
  return p;
}

// The plain settings' defaults are the schema's (written in both places:
// this holds them equal), the conversion reads every field, and each kind
// is the schema's of the same name.
TEST(ControllerSettings, DefaultsAreTheSchemasAndEveryFieldIsRead) {
  EXPECT_EQ(controller_settings(config::ControllerConfig{}), ControllerSettings{});
  test_support::expect_every_field_read<config::ControllerConfig>(controller_settings);
  const auto* kinds = config::ControllerConfig::Kind_descriptor();
  for (int i = 0; i < kinds->value_count(); ++i) {
    config::ControllerConfig c;
    c.set_kind(static_cast<config::ControllerConfig::Kind>(kinds->value(i)->number()));
    EXPECT_EQ(std::string(controller_kind_name(controller_settings(c).kind)), kinds->value(i)->name());
  }
}

TEST(CornerController, AdaptationRedesignsOnceAndBlendsTheGain) {
  CornerController controller(adaptive_params());
  ASSERT_TRUE(controller.design().ok);
  ControlInputs in;
  in.body_mass_estimate_kg = 350 * 1.02;  // within the threshold
  double t = 0;
  for (int k = 0; k < 500; ++k, t += 1e-3) controller.step(in, t);
  EXPECT_EQ(controller.adaptation().redesigns, 0u);
  const Eigen::RowVector4d before = controller.gain(t);
  in.body_mass_estimate_kg = 350 * 1.3;
  for (int k = 0; k < 200; ++k, t += 1e-3) controller.step(in, t);
  ASSERT_EQ(controller.adaptation().redesigns, 1u);
  EXPECT_NEAR(controller.adaptation().design_body_mass_kg, 455.0, 1e-9);
  const double at = controller.adaptation().last_redesign_s;
  // Bumpless: the gain starts where it was and reaches the new design
  // after the blend time, passing through the middle.
  EXPECT_LT((controller.gain(at) - before).norm(), 1e-12 * before.norm());
  const Eigen::RowVector4d after = controller.design().gain;
  EXPECT_GT((after - before).norm(), 0.05 * before.norm());
  EXPECT_LT((controller.gain(at + 0.25) - 0.5 * (before + after)).norm(), 1e-9 * before.norm());
  EXPECT_LT((controller.gain(at + 0.6) - after).norm(), 1e-12 * after.norm());
  for (int k = 0; k < 2000; ++k, t += 1e-3) controller.step(in, t);
  EXPECT_EQ(controller.adaptation().redesigns, 1u);  // settled: no more redesigns
}

TEST(CornerController, FailSafeAndSupervisorFloorAreHonoured) {
  CornerControllerParams p;
  p.settings.kind = ControllerKind::kSkyhook;
  CornerController controller(p);
  ControlInputs in;
  in.fail_safe = true;
  in.fail_safe_damping_nspm = 2500;
  EXPECT_DOUBLE_EQ(controller.step(in, 0).damping_nspm, 2500);
  in.fail_safe = false;
  in.supervisor_damping_nspm = 3000;  // a floor: never softer than asked
  double t = 1e-3;
  for (int k = 0; k < 100; ++k, t += 1e-3) {
    in.deflection_m = 0.01 * std::sin(2 * M_PI * 10 * t);
    EXPECT_GE(controller.step(in, t).damping_nspm, 3000 - 1e-9);
  }
}

}  // namespace
}  // namespace suspension::control
