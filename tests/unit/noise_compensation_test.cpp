// The errors-in-variables compensation of the deflection noise: the noise
// moments it propagates against a Monte Carlo of the same chain, the noise
// variance measured from a sensor's own samples, and on a quarter car with
// stiff damping and a noisy deflection sensor, the damping bias it removes.

#include "dynamics/quarter_car.h"
#include "dynamics/road.h"
#include "dynamics/sensor.h"
#include "estimation/corner_estimator.h"
#include "estimation/regressor_noise.h"
#include "estimation/regressors.h"
#include "estimation/state_variable_filter.h"
#include "estimation/white_noise_variance.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace suspension::estimation {
namespace {

constexpr double kDt = 0.001;

// The side of the linear model's sample k: compression and rebound in
// stretches of 23 to 61 samples, as a body and wheel motion would give.
bool compression_at(int k) {
  return std::sin(0.11 * k) + 0.6 * std::sin(0.37 * k) > 0.0;
}

TEST(RegressorNoise, MomentsMatchAMonteCarloOfTheGatedChain) {
  constexpr int kSamples = 300;
  constexpr int kRuns = 4000;
  using Noise = RegressorNoise<LinearDamperModel::kParams>;
  constexpr int kChannels = Noise::kChannels;
  const StateVariableFilter fast_prototype(100.0, kDt), regression_prototype(15.0, kDt);
  const LinearDamperModel model{20000};

  // Predicted: the linear model's columns depend on D' on their side only,
  // the output on D.
  Noise predicted(fast_prototype.phi(), fast_prototype.gamma(), regression_prototype.phi(),
                  regression_prototype.gamma());
  for (int k = 0; k < kSamples; ++k) {
    Noise::Sensitivity a = Noise::Sensitivity::Zero();
    a(compression_at(k) ? 0 : 1, 1) = -1.0;
    a(kChannels - 1, 0) = 1.0;
    predicted.step(a);
  }
  const auto expected = predicted.value_covariance();

  // Monte Carlo: white noise of unit variance through the real filters and
  // the real regressor, the second moments over runs at the last sample.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Matrix<double, kChannels, kChannels> sum = Eigen::Matrix<double, kChannels, kChannels>::Zero();
  for (int run = 0; run < kRuns; ++run) {
    StateVariableFilter fast = fast_prototype;
    std::array<StateVariableFilter, kChannels> regression;
    regression.fill(regression_prototype);
    Eigen::Matrix<double, kChannels, 1> last;
    for (int k = 0; k < kSamples; ++k) {
      fast.step(normal(rng));
      RegressionSignals s;
      s.deflection_m = fast.value();
      s.deflection_velocity_mps = fast.derivative();
      s.side_velocity_mps = compression_at(k) ? 1.0 : -1.0;
      // Friction columns (-1 on a side) are not noise: only what the noise
      // adds to the channels is followed.
      RegressionSignals zero = s;
      zero.deflection_m = 0;
      zero.deflection_velocity_mps = 0;
      Eigen::Matrix<double, kChannels, 1> channels;
      channels.head<kChannels - 1>() = model.regressor(s) - model.regressor(zero);
      channels[kChannels - 1] = model.output(s);
      for (int j = 0; j < kChannels; ++j) {
        regression[static_cast<std::size_t>(j)].step(channels[j]);
        last[j] = regression[static_cast<std::size_t>(j)].value();
      }
    }
    sum += last * last.transpose();
  }
  const Eigen::Matrix<double, kChannels, kChannels> measured = sum / kRuns;
  // The channels the noise reaches: both damping columns and the output.
  for (int j : {0, 1, kChannels - 1}) {
    for (int l : {0, 1, kChannels - 1}) {
      const double scale = std::sqrt(measured(j, j) * measured(l, l));
      // 4000 runs: a second moment is known to about 2.2 % (1 sigma).
      EXPECT_NEAR(expected(j, l), measured(j, l), 0.08 * scale) << j << "," << l;
    }
  }
  EXPECT_GT(expected(0, 0), 0.0);
  EXPECT_GT(expected(1, 1), 0.0);
  // Friction and mass columns carry none of the deflection noise.
  for (int j : {2, 3, 4}) EXPECT_EQ(expected(j, j), 0.0) << j;
  std::printf(
      "noise moments per unit variance: compression %.3e (Monte Carlo %.3e), rebound %.3e (%.3e), "
      "cross with y %.3e (%.3e)\n",
      expected(0, 0), measured(0, 0), expected(1, 1), measured(1, 1), expected(0, kChannels - 1),
      measured(0, kChannels - 1));
}

TEST(WhiteNoiseVariance, MeasuresTheNoiseUnderMotionAndStepsFromItsSamples) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double sigma = 0.0002;
  WhiteNoiseVariance variance(5.0, kDt);
  for (int k = 0; k < 20000; ++k) {
    const double t = k * kDt;
    // 2 cm of body motion at 1.3 Hz, wheel hop at 12 Hz, and a 5 mm step
    // (a board's edge) every second.
    const double signal =
        0.02 * std::sin(2 * 3.14159 * 1.3 * t) + 0.003 * std::sin(2 * 3.14159 * 12 * t) + 0.005 * ((k / 1000) % 2);
    variance.update(signal + sigma * normal(rng));
    if (k == 1000) {
      EXPECT_NEAR(std::sqrt(variance.variance()), sigma, 0.1 * sigma);  // right within a second
    }
  }
  EXPECT_NEAR(std::sqrt(variance.variance()), sigma, 0.03 * sigma);
  variance.update(NAN);  // a dropped sample is skipped
  EXPECT_NEAR(std::sqrt(variance.variance()), sigma, 0.03 * sigma);
}

// A quarter car with 3000 N s/m on a rig, excited gently so that Ddot is
// small, and a deflection sensor with 0.4 mm of noise: plain least squares
// reads dB low, the compensated estimate much less so.
struct StiffRun {
  double compression_nspm = 0, rebound_nspm = 0;
  bool compensated = false;
  CornerEstimatorSnapshot snapshot;
};

CornerEstimatorParams stiff_params(bool compensation) {
  CornerEstimatorParams ep;
  ep.settings.damper_model = DamperModelKind::kLinear;
  ep.settings.min_speed_mps = 0;  // a rig
  ep.settings.noise_compensation = compensation;
  ep.corner_id = "Q";  // cB 20000 N/m, mB 350 kg: the defaults, as the car's
  return ep;
}

StiffRun stiff_quarter_car(bool compensation) {
  dynamics::QuarterCarParams p;  // the paper's quarter car: 350 / 40 kg, 20000 N/m
  p.damper.semi_active = false;
  p.damper.passive = dynamics::NonlinearDamper{3000, 3000, 0, 0, 40, 40};
  dynamics::QuarterCar car(p, kDt);
  dynamics::RigParams rig_params;
  // 6 mm: the body barely moves, Ddot is some centimetres a second. (With
  // the deflection noise at 0.01 mm this reads 3002/2998.)
  rig_params.amplitude_m = 0.006;
  rig_params.bandwidth_hz = 15;
  rig_params.bit_time_s = 0.05;
  dynamics::RigExcitation rig(rig_params, 2);
  dynamics::Sensor accel({true, 50, 0.02, 0.005, 250}, kDt, 21);
  dynamics::Sensor deflection({true, 0.2, 0.0004, 0.00005, 250}, kDt, 22);

  CornerEstimator estimator(stiff_params(compensation));
  for (int k = 0; k < 60000; ++k) {
    car.step([&](double t) { return dynamics::RoadInput{rig.height_m(t), rig.rate_mps(t)}; });
    estimator.step(accel.sample(car.state().body_accel_mps2), NAN, deflection.sample(car.state().deflection_m), NAN,
                   k * kDt);
  }
  const auto& e = estimator.estimates().parameters;
  return {e.damping_compression_nspm, e.damping_rebound_nspm, estimator.estimator().noise_compensated(),
          estimator.snapshot(60.0)};
}

TEST(NoiseCompensation, RemovesTheDampingBiasOfANoisyDeflectionAtStiffDamping) {
  const auto plain = stiff_quarter_car(false);
  const auto compensated = stiff_quarter_car(true);
  std::printf("quarter car, 3000 N s/m, 0.4 mm deflection noise: dB plain %.0f / %.0f, compensated %.0f / %.0f\n",
              plain.compression_nspm, plain.rebound_nspm, compensated.compression_nspm, compensated.rebound_nspm);
  EXPECT_FALSE(plain.compensated);
  EXPECT_TRUE(compensated.compensated);
  // The bias it is about: plain least squares clearly low on both sides;
  // compensated, within 2.5 % and at most a third of it left. (What is
  // left comes from what the compensation does not model: the side and the
  // stick test decided on the same noisy D.)
  for (const auto& [with, without] : {std::pair{compensated.compression_nspm, plain.compression_nspm},
                                      std::pair{compensated.rebound_nspm, plain.rebound_nspm}}) {
    EXPECT_LT(without, 0.96 * 3000);
    EXPECT_NEAR(with, 3000, 0.025 * 3000);
    EXPECT_LT(std::abs(with - 3000), std::abs(without - 3000) / 3.0);
  }
  // A restarted corner continues compensated: the noise moments are in
  // its snapshot.
  CornerEstimator restarted(stiff_params(true));
  std::string why;
  ASSERT_TRUE(restarted.restore(compensated.snapshot, why)) << why;
  EXPECT_TRUE(restarted.estimator().noise_compensated());
  EXPECT_DOUBLE_EQ(restarted.estimates().parameters.damping_compression_nspm, compensated.compression_nspm);
  EXPECT_DOUBLE_EQ(restarted.estimates().parameters.damping_rebound_nspm, compensated.rebound_nspm);
}

}  // namespace
}  // namespace suspension::estimation
