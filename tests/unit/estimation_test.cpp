// Estimation building blocks: RLS and DSFI against batch least squares,
// the ill-conditioned case, every regressor recovering exact parameters,
// the state-variable filter, excitation gating, body velocity, snapshots.

#include "estimation/body_velocity.h"
#include "estimation/corner_estimator.h"
#include "estimation/delay_line.h"
#include "estimation/dsfi.h"
#include "estimation/estimator_config.h"
#include "estimation/excitation.h"
#include "estimation/regressors.h"
#include "estimation/rls.h"
#include "estimation/standstill_excitation.h"
#include "estimation/state_variable_filter.h"
#include "every_field_read.h"

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace suspension::estimation {
namespace {

// Batch least squares of the same problem RLS/DSFI solve with P0 = p0 I:
// minimise sum (y - psi^T theta)^2 + |theta|^2 / p0 (the prior is a row
// block sqrt(1/p0) I with zero outputs).
template <int N>
Eigen::Matrix<double, N, 1> batch_least_squares(const std::vector<Eigen::Matrix<double, N, 1>>& psi,
                                                const std::vector<double>& y, double p0) {
  const auto rows = static_cast<Eigen::Index>(psi.size()) + N;
  Eigen::MatrixXd a(rows, N);
  Eigen::VectorXd b(rows);
  for (std::size_t k = 0; k < psi.size(); ++k) {
    a.row(static_cast<Eigen::Index>(k)) = psi[k].transpose();
    b[static_cast<Eigen::Index>(k)] = y[k];
  }
  a.bottomRows(N) = Eigen::MatrixXd::Identity(N, N) / std::sqrt(p0);
  b.tail(N).setZero();
  return a.colPivHouseholderQr().solve(b);
}

template <int N>
void expect_agreement_with_batch(unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Matrix<double, N, 1> truth;
  for (int i = 0; i < N; ++i) truth[i] = normal(rng);
  std::vector<Eigen::Matrix<double, N, 1>> psi;
  std::vector<double> y;
  const double p0 = 1e4;
  Rls<N> rls(1.0, p0);
  Dsfi<N> dsfi(1.0, p0);
  for (int k = 0; k < 3000; ++k) {
    Eigen::Matrix<double, N, 1> row;
    for (int i = 0; i < N; ++i) row[i] = normal(rng) * (1.0 + i);
    psi.push_back(row);
    y.push_back(row.dot(truth) + 0.1 * normal(rng));
    rls.update(row, y.back());
    dsfi.update(row, y.back());
  }
  const auto batch = batch_least_squares<N>(psi, y, p0);
  const double rls_error = (rls.estimate() - batch).norm() / batch.norm();
  const double dsfi_error = (dsfi.estimate() - batch).norm() / batch.norm();
  std::printf("N=%d, forgetting 1: relative difference to batch LS: RLS %.2e, DSFI %.2e\n", N, rls_error, dsfi_error);
  EXPECT_LT(rls_error, 1e-9);
  EXPECT_LT(dsfi_error, 1e-9);
  // The information matrix of DSFI is the batch normal matrix.
  Eigen::Matrix<double, N, N> normal_matrix = Eigen::Matrix<double, N, N>::Identity() / p0;
  for (const auto& row : psi) normal_matrix += row * row.transpose();
  EXPECT_LT((dsfi.information() - normal_matrix).norm() / normal_matrix.norm(), 1e-12);
  // The O(1) last diagonal of the covariance is the full one's.
  EXPECT_NEAR(dsfi.last_parameter_covariance() / dsfi.covariance()(N - 1, N - 1), 1.0, 1e-9);
}

TEST(Algorithms, RlsAndDsfiAgreeWithBatchLeastSquaresWithoutForgetting) {
  expect_agreement_with_batch<7>(1);
  expect_agreement_with_batch<9>(2);
}

TEST(Algorithms, OnIllConditionedDataWithForgettingDsfiStaysDefiniteWhereRlsDegrades) {
  // Two regressors nearly collinear (1e-4 apart): the information matrix has
  // condition ~4e8, and forgetting 0.95 keeps only ~20 samples of memory.
  std::mt19937_64 rng(1);
  std::normal_distribution<double> normal(0.0, 1.0);
  const Eigen::Vector3d truth(1.0, 2.0, -0.5);
  Rls<3> rls(0.95, 1e6);
  Dsfi<3> dsfi(0.95, 1e6);
  int rls_lost_definiteness_at = -1;
  double dsfi_min_eigenvalue = INFINITY;
  for (int k = 0; k < 20000; ++k) {
    const double u1 = normal(rng), u2 = normal(rng), u3 = normal(rng);
    const Eigen::Vector3d psi(u1, u1 + 1e-4 * u2, u3);
    const double y = psi.dot(truth) + 1e-9 * normal(rng);
    rls.update(psi, y);
    dsfi.update(psi, y);
    if (rls_lost_definiteness_at < 0 && !(rls.covariance_eigenvalues()[0] > 0)) rls_lost_definiteness_at = k;
    dsfi_min_eigenvalue = std::min(dsfi_min_eigenvalue, dsfi.information_eigenvalues()[0]);
  }
  const double dsfi_error = (dsfi.estimate() - truth).norm() / truth.norm();
  std::printf(
      "ill-conditioned, forgetting 0.95: RLS covariance indefinite from sample %d, final estimate %s; "
      "DSFI relative error %.2e, smallest information eigenvalue %.2e, condition %.2e\n",
      rls_lost_definiteness_at, rls.estimate().allFinite() ? "finite" : "not finite", dsfi_error, dsfi_min_eigenvalue,
      dsfi.condition());
  EXPECT_GE(rls_lost_definiteness_at, 0) << "plain RLS was expected to lose definiteness here";
  EXPECT_FALSE(rls.estimate().allFinite() && (rls.estimate() - truth).norm() < 1e-3);
  EXPECT_GT(dsfi_min_eigenvalue, 0.0);
  EXPECT_LT(dsfi_error, 1e-5);
}

// --- regressors: exact data gives exact parameters -----------------------------

// Signals that satisfy (3.1) without dFu exactly, mB zB'' = cB D + FD(Ddot),
// for random Ddot in -1..1 m/s and zB'' in -5..5 m/s^2.
template <typename Force>
std::vector<RegressionSignals> exact_samples(Force force, double cb, double mb, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> velocity(-1.0, 1.0), accel(-5.0, 5.0);
  std::vector<RegressionSignals> samples(2000);
  for (auto& s : samples) {
    s.deflection_velocity_mps = velocity(rng);
    s.body_accel_mps2 = accel(rng);
    s.deflection_m = (mb * s.body_accel_mps2 - force(s.deflection_velocity_mps)) / cb;
  }
  return samples;
}

template <typename Model>
Eigen::Matrix<double, Model::kParams, 1> fit(const Model& model, const std::vector<RegressionSignals>& samples) {
  Dsfi<Model::kParams> dsfi(1.0, 1e8);
  for (const auto& s : samples) dsfi.update(model.regressor(s), model.output(s));
  return dsfi.estimate();
}

TEST(Regressors, SixSegmentModelRecoversItsSegments) {
  const double cb = 20000, mb = 350;
  PiecewiseDamperModel model{cb};
  const std::array<double, 6> slopes{2000, 3000, 1200, 1800, 700, 1000};
  auto force = [&](double v) {
    // (3.4) with the same breakpoints and Fgl1 = +100, Fgl2 = -50.
    if (v >= 0) {
      return 100 + slopes[0] * std::min(v, 0.1) + slopes[2] * std::clamp(v - 0.1, 0.0, 0.2) +
             slopes[4] * std::max(v - 0.3, 0.0);
    }
    return -50 + slopes[1] * std::max(v, -0.1) + slopes[3] * std::clamp(v + 0.1, -0.2, 0.0) +
           slopes[5] * std::min(v + 0.3, 0.0);
  };
  const auto p = model.physical(fit(model, exact_samples(force, cb, mb, 5)));
  EXPECT_NEAR(p.body_mass_kg, mb, 1e-3);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(p.segment_damping_nspm[i], slopes[i], 1e-3 * slopes[i]) << i;
  EXPECT_NEAR(p.friction_compression_n, 100, 0.1);
  EXPECT_NEAR(p.friction_rebound_n, 50, 0.1);
}

TEST(Regressors, NonlinearModelRecoversLinearAndRootTerms) {
  const double cb = 22000, mb = 410;
  NonlinearDamperModel model{cb};
  auto force = [](double v) {
    return v >= 0 ? 1200 * v + 150 * std::sqrt(v) + 100 : 1500 * v - 200 * std::sqrt(-v) - 50;
  };
  const auto theta = fit(model, exact_samples(force, cb, mb, 6));
  const auto p = model.physical(theta);
  EXPECT_NEAR(p.damping_compression_nspm, 1200, 1e-3);
  EXPECT_NEAR(p.sqrt_compression, 150, 1e-3);
  EXPECT_NEAR(p.damping_rebound_nspm, 1500, 1e-3);
  EXPECT_NEAR(p.sqrt_rebound, 200, 1e-3);
  EXPECT_NEAR(p.friction_compression_n, 100, 1e-3);
  EXPECT_NEAR(p.friction_rebound_n, 50, 1e-3);
  EXPECT_NEAR(p.body_mass_kg, mb, 1e-4);
  for (double v : {-0.8, -0.2, 0.05, 0.6}) EXPECT_NEAR(model.damper_force(theta, v), force(v), 1e-3);
}

TEST(Regressors, LinearAndDiagnosisFormsRecoverTheirParameters) {
  const double cb = 20000, mb = 380;
  auto force = [](double v) { return v >= 0 ? 1400 * v + 80 : 1900 * v - 60; };
  const auto samples = exact_samples(force, cb, mb, 7);
  LinearDamperModel linear{cb};
  DiagnosisModel diagnosis{mb};
  for (const auto& p : {linear.physical(fit(linear, samples)), diagnosis.physical(fit(diagnosis, samples))}) {
    EXPECT_NEAR(p.damping_compression_nspm, 1400, 1e-3);
    EXPECT_NEAR(p.damping_rebound_nspm, 1900, 1e-3);
    EXPECT_NEAR(p.friction_compression_n, 80, 1e-3);
    EXPECT_NEAR(p.friction_rebound_n, 60, 1e-3);
    EXPECT_NEAR(p.body_mass_kg, mb, 1e-4);
    EXPECT_NEAR(p.spring_stiffness_npm, cb, 1e-3);
  }
}

TEST(Regressors, SideVelocityDecidesTheSideAndTheRootStaysFinite) {
  RegressionSignals s;
  s.deflection_velocity_mps = -0.004;  // the fast Ddot, noisy, just below 0
  s.body_accel_mps2 = 1.0;
  EXPECT_FALSE(s.compression());
  s.side_velocity_mps = 0.05;  // the centred slope says compression
  EXPECT_TRUE(s.compression());
  const auto linear = LinearDamperModel{20000}.regressor(s);
  EXPECT_DOUBLE_EQ(linear[0], 0.004);  // compression column, Ddot's own value
  EXPECT_DOUBLE_EQ(linear[2], -1.0);   // Fgl1, the compression friction
  EXPECT_DOUBLE_EQ(linear[1], 0.0);
  const auto nonlinear = NonlinearDamperModel{20000}.regressor(s);
  EXPECT_TRUE(nonlinear.allFinite());
  EXPECT_DOUBLE_EQ(nonlinear[1], 0.0);  // sqrt of a velocity on the other side: 0, not NaN
}

TEST(Filters, DelayLineAddressesByAgeAndSaysWhenFull) {
  DelayLine<int> line(2, -1);
  EXPECT_EQ(line.oldest(), -1);
  line.push(10);
  line.push(11);
  EXPECT_FALSE(line.full());
  EXPECT_EQ(line.oldest(), -1);  // not yet pushed: the initial value
  line.push(12);
  EXPECT_TRUE(line.full());
  EXPECT_EQ(line.at_age(0), 12);
  EXPECT_EQ(line.at_age(1), 11);
  EXPECT_EQ(line.oldest(), 10);
  line.push(13);
  EXPECT_EQ(line.oldest(), 11);
  DelayLine<int> none(0);
  none.push(5);
  EXPECT_TRUE(none.full());
  EXPECT_EQ(none.oldest(), 5);
}

TEST(Regressors, DelayLineUpdatesWithTheSampleFilteredThatLongAgo) {
  // Without a regression filter the line passes samples through unchanged:
  // the update after the k-th filter() must use sample k - 3, and the
  // first three (the line not yet filled) are not usable.
  const double cb = 20000, mb = 380;
  auto force = [](double v) { return v >= 0 ? 1400 * v + 80 : 1900 * v - 60; };
  const auto samples = exact_samples(force, cb, mb, 8);
  LinearDamperModel model{cb};
  ModelEstimator<LinearDamperModel, true> delayed(model, 1e8, 0.0, 0.001, 3);
  Dsfi<LinearDamperModel::kParams> reference(1.0, 1e8);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    // Samples 10..19 are flagged unusable when filtered; the line keeps the
    // flag with the sample.
    delayed.filter(samples[k], k < 10 || k >= 20);
    if (k < 3) {
      EXPECT_FALSE(delayed.usable()) << k;
      continue;
    }
    const std::size_t used = k - 3;
    EXPECT_EQ(delayed.usable(), used < 10 || used >= 20) << k;
    if (!delayed.usable()) continue;
    delayed.update(1.0);
    reference.update(model.regressor(samples[used]), model.output(samples[used]), 1.0);
  }
  const auto p = delayed.physical();
  const auto q = model.physical(reference.estimate());
  EXPECT_NEAR(p.damping_compression_nspm, q.damping_compression_nspm, 1e-9 * q.damping_compression_nspm);
  EXPECT_NEAR(p.damping_rebound_nspm, 1900, 1e-3);
  EXPECT_NEAR(p.body_mass_kg, mb, 1e-4);
}

// --- signal conditioning --------------------------------------------------------

TEST(Filters, StateVariableFilterGivesConsistentDerivatives) {
  const double dt = 0.001, f = 1.0, w = 2 * std::numbers::pi * f;
  StateVariableFilter svf(25.0, dt);
  double max_d = 0, max_dd = 0, max_y = 0;
  for (int k = 0; k < 10000; ++k) {
    svf.step(std::sin(w * k * dt));
    if (k > 5000) {
      max_y = std::max(max_y, std::abs(svf.value()));
      max_d = std::max(max_d, std::abs(svf.derivative()));
      max_dd = std::max(max_dd, std::abs(svf.second_derivative()));
    }
  }
  // Far below the 25 Hz corner: unit gain; derivatives scale by w and w^2.
  EXPECT_NEAR(max_y, 1.0, 0.005);
  EXPECT_NEAR(max_d / w, 1.0, 0.005);
  EXPECT_NEAR(max_dd / (w * w), 1.0, 0.01);
}

TEST(Filters, BodyVelocityIntegratesWithoutDrift) {
  const double dt = 0.001, w = 2 * std::numbers::pi * 1.2;
  BodyVelocityEstimator estimator(1.0, dt);
  double peak = 0;
  for (int k = 0; k < 20000; ++k) {
    // Acceleration of a 1.2 Hz body motion with a 0.3 m/s^2 accelerometer offset.
    const double v = estimator.update(w * std::cos(w * k * dt) + 0.3);
    if (k > 15000) peak = std::max(peak, std::abs(v));
  }
  // Velocity amplitude 1 m/s; the offset adds only 0.3 * T = 0.3 m/s, not a ramp.
  EXPECT_NEAR(peak, 1.0 + 0.3, 0.05);
}

TEST(Excitation, GatesOnQuietSignalsAndLowSpeed) {
  ExcitationIndicator indicator({2.0, 0.5, 0.1, 0.001, {}}, 0.001);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int k = 0; k < 2000; ++k) indicator.update(0.001 * normal(rng), 1e-5 * normal(rng), 20.0);
  EXPECT_EQ(indicator.state(), Excitation::kLow);
  for (int k = 0; k < 2000; ++k) indicator.update(1.0 * normal(rng), 0.01 * normal(rng), 20.0);
  EXPECT_EQ(indicator.state(), Excitation::kOk);
  EXPECT_NEAR(indicator.body_accel_std(), 1.0, 0.15);
  EXPECT_EQ(indicator.update(1.0, 0.01, 1.0), Excitation::kBlocked);
  EXPECT_EQ(indicator.update(1.0 * normal(rng), 0.01 * normal(rng), NAN), Excitation::kOk);  // speed unknown
  EXPECT_EQ(indicator.update(1.0, 0.01, 20.0, true), Excitation::kBlocked);
}

// A standing car moved from below at 10 Hz (a rig's wheel band) is let
// through after the settle time; the same motion while driving slowly, a
// load settling into the car (a ramp and the body mode ringing) and a gate
// turned off are not.
TEST(StandstillExcitation, LetsARigThroughAndKeepsLoadsAndSlowDrivingOut) {
  const double dt = 0.001;
  auto rig = [](double t) { return 0.004 * std::sin(2 * M_PI * 10 * t) + 0.002 * std::sin(2 * M_PI * 1.2 * t); };
  StandstillExcitation standing({}, dt);
  bool early = false;
  for (int k = 0; k < 900; ++k) early |= standing.update(0.0, rig(k * dt));
  EXPECT_FALSE(early);  // within settle_s of stopping
  for (int k = 900; k < 3000; ++k) standing.update(0.0, rig(k * dt));
  EXPECT_TRUE(standing.excited());
  EXPECT_GT(standing.band_std_m(), 0.5 * standing.all_std_m());
  EXPECT_FALSE(standing.update(0.5, rig(3000 * dt)));  // it drives off

  StandstillExcitation creeping({}, dt);
  bool slow = false;
  for (int k = 0; k < 3000; ++k) slow |= creeping.update(1.0, rig(k * dt));
  EXPECT_FALSE(slow);

  StandstillExcitation loaded({}, dt);
  bool load = false;
  for (int k = 0; k < 8000; ++k) {
    const double t = k * dt, since = std::max(0.0, t - 3.0);
    const double level = 0.04 * std::min(1.0, since / 0.5);  // 40 mm over 0.5 s
    const double ring = since > 0 ? 0.01 * std::exp(-since / 0.4) * std::sin(2 * M_PI * 1.2 * since) : 0.0;
    load |= loaded.update(0.0, level + ring);
  }
  EXPECT_FALSE(load);
  EXPECT_LT(loaded.band_std_m(), 0.001);

  StandstillExcitationParams off;
  off.standstill_speed_mps = 0;
  StandstillExcitation never(off, dt);
  bool opened = false;
  for (int k = 0; k < 3000; ++k) opened |= never.update(0.0, rig(k * dt));
  EXPECT_FALSE(opened);
}

// --- settings from the configuration ----------------------------------------------

// The plain settings' defaults are the schema's (written in both places:
// this holds them equal), and the conversion reads every field of the
// schema that the estimators use.
TEST(EstimatorSettings, DefaultsAreTheSchemasAndEveryFieldIsRead) {
  EXPECT_EQ(estimator_settings(config::EstimatorConfig{}), EstimatorSettings{});
  // Not the estimators' business: the node's snapshot file and period, the
  // supervisor's vehicle-level forgetting.
  test_support::expect_every_field_read<config::EstimatorConfig>(
      estimator_settings, {"snapshot_dir", "snapshot_period_s", "vehicle_forgetting_factor"});
}

// --- snapshots ---------------------------------------------------------------------

CornerEstimatorParams params(const std::string& corner) {
  CornerEstimatorParams p;
  p.settings.damper_model = DamperModelKind::kLinear;
  p.settings.min_speed_mps = 0;
  p.spring_stiffness_npm = 20000;
  p.nominal_body_mass_kg = 350;
  p.corner_id = corner;
  return p;
}

TEST(Snapshot, RestoredEstimatorContinuesWhereItStopped) {
  CornerEstimator trained(params("FL"));
  std::mt19937_64 rng(9);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int k = 0; k < 5000; ++k) trained.step(2.0 * normal(rng), NAN, 0.01 * normal(rng), 10.0, k * 0.001);
  const auto snapshot = trained.snapshot(5.0);
  CornerEstimator restored(params("FL"));
  std::string why;
  ASSERT_TRUE(restored.restore(snapshot, why)) << why;
  EXPECT_EQ(restored.estimates().updates, trained.estimates().updates);
  EXPECT_DOUBLE_EQ(restored.estimates().parameters.body_mass_kg, trained.estimates().parameters.body_mass_kg);
  EXPECT_DOUBLE_EQ(restored.estimates().parameters.damping_rebound_nspm,
                   trained.estimates().parameters.damping_rebound_nspm);
  // The noise moments travel with the information they were accumulated
  // beside (the compensated estimate above depends on them).
  EXPECT_EQ(snapshot.estimator.noise_matrix.size(),
            static_cast<std::size_t>(LinearDamperModel::kParams * LinearDamperModel::kParams));
  EXPECT_EQ(snapshot.estimator.noise_rhs.size(), static_cast<std::size_t>(LinearDamperModel::kParams));
  EXPECT_EQ(restored.estimator().noise_compensated(), trained.estimator().noise_compensated());
  // Saved with compensation off, it restores into a compensating estimator
  // with no moments yet: the least-squares estimate, compensated from there.
  auto plain_params = params("FL");
  plain_params.settings.noise_compensation = false;
  CornerEstimator plain(plain_params);
  for (int k = 0; k < 5000; ++k) plain.step(2.0 * normal(rng), NAN, 0.01 * normal(rng), 10.0, k * 0.001);
  const auto plain_snapshot = plain.snapshot(5.0);
  EXPECT_TRUE(plain_snapshot.estimator.noise_matrix.empty());
  CornerEstimator compensating(params("FL"));
  ASSERT_TRUE(compensating.restore(plain_snapshot, why)) << why;
  EXPECT_DOUBLE_EQ(compensating.estimates().parameters.damping_rebound_nspm,
                   plain.estimates().parameters.damping_rebound_nspm);
}

TEST(Snapshot, MismatchedOrCorruptSnapshotsAreRefusedWithAReason) {
  CornerEstimator trained(params("FL"));
  auto snapshot = trained.snapshot(0.0);
  std::string why;
  CornerEstimator other_corner(params("RR"));
  EXPECT_FALSE(other_corner.restore(snapshot, why));
  EXPECT_NE(why.find("corner 'FL'"), std::string::npos) << why;

  auto nonlinear = params("FL");
  nonlinear.settings.damper_model = DamperModelKind::kNonlinear;
  CornerEstimator other_model(nonlinear);
  EXPECT_FALSE(other_model.restore(snapshot, why));
  EXPECT_NE(why.find("model LINEAR"), std::string::npos) << why;

  auto corrupt = snapshot;
  corrupt.estimator.matrix[3] = NAN;
  CornerEstimator target(params("FL"));
  EXPECT_FALSE(target.restore(corrupt, why));
  EXPECT_NE(why.find("not finite"), std::string::npos) << why;

  auto corrupt_noise = snapshot;
  corrupt_noise.estimator.noise_matrix[0] = NAN;
  EXPECT_FALSE(target.restore(corrupt_noise, why));
  EXPECT_NE(why.find("noise moments are not finite"), std::string::npos) << why;

  auto truncated = snapshot;
  truncated.estimator.theta.pop_back();
  EXPECT_FALSE(target.restore(truncated, why));
  EXPECT_NE(why.find("parameters"), std::string::npos) << why;
}

}  // namespace
}  // namespace suspension::estimation
