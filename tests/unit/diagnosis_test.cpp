// The diagnosis library's parts: the fault state machine's phases and
// times, the signal checks, the parity equation (6.3) on the model it is
// derived from (zero residual, and an accelerometer offset read back as
// itself whatever the damping), and the residual evaluator's two tests.

#include "diagnosis/fault_state.h"
#include "diagnosis/parity_residual.h"
#include "diagnosis/residual_evaluator.h"
#include "diagnosis/signal_checks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace suspension::diagnosis {
namespace {

TEST(FaultState, SuspectedConfirmedLatchedHealed) {
  FaultState f(config::BODY_ACCEL_OFFSET, 0.02, 1.0);
  double t = 0;
  for (; t < 0.0105; t += 0.001) f.update(true, t);
  EXPECT_EQ(f.phase(), FaultPhase::kSuspected);
  f.update(false, t);  // a blip is not a fault
  EXPECT_EQ(f.phase(), FaultPhase::kNone);
  for (; t < 0.1; t += 0.001) f.update(true, t);
  EXPECT_EQ(f.phase(), FaultPhase::kConfirmed);
  EXPECT_NEAR(f.confirmed_at_s() - f.suspected_at_s(), 0.02, 1.5e-3);
  EXPECT_TRUE(f.active());
  for (; t < 0.6; t += 0.001) f.update(false, t);
  EXPECT_EQ(f.phase(), FaultPhase::kLatched);  // gone, not yet healed
  EXPECT_TRUE(f.active());
  for (; t < 1.2; t += 0.001) f.update(false, t);
  EXPECT_EQ(f.phase(), FaultPhase::kHealed);
  EXPECT_FALSE(f.active());
  EXPECT_EQ(f.confirmations(), 1u);
  EXPECT_EQ(fault_code(2, config::BODY_ACCEL_OFFSET), 301u);
  EXPECT_EQ(reaction_of(config::SIGNAL_NAN), Reaction::kFailSafe);
  EXPECT_EQ(reaction_of(config::DAMPING_CHANGE), Reaction::kReport);
}

TEST(SignalChecks, NanRangeRateStuckAndOrder) {
  ChannelCheck c({20.0, 5.0, 5});
  EXPECT_FALSE(c.check(1.0, true).any());
  EXPECT_TRUE(c.check(std::nan(""), true).non_finite);
  EXPECT_TRUE(c.check(1.0, false).non_finite);
  EXPECT_TRUE(c.check(19.95, true).out_of_range);
  EXPECT_TRUE(c.check(1.0, true).rate);  // 18.95 in one sample
  bool repeating = false;
  for (int k = 0; k < 6; ++k) repeating = c.check(2.0, true).repeating;
  EXPECT_TRUE(repeating);
  EXPECT_EQ(c.repeats(), 5u);
  EXPECT_TRUE(c.stuck(false)) << "a dithered channel that repeats is stuck, witness or not";
  c.check(2.5, true);
  EXPECT_EQ(c.repeats(), 0u);
  EXPECT_FALSE(c.stuck(true));
  // Noise below half a step: stuck only after the longer hold, witnessed.
  ChannelLimits quiet{20.0, 5.0, 5};
  quiet.dithered = false;
  quiet.quiet_stuck_samples = 20;
  ChannelCheck q(quiet);
  for (int k = 0; k < 10; ++k) q.check(1.0, true);
  EXPECT_FALSE(q.stuck(true)) << "10 samples held";
  for (int k = 0; k < 10; ++k) q.check(1.0, true);
  EXPECT_FALSE(q.stuck(false)) << "20 held, no witness";
  EXPECT_TRUE(q.stuck(true)) << "20 held while the corner moved";
  // A sensor held at its full scale clips: out of range, not stuck.
  ChannelCheck clipped({0.12, 1.0, 5});
  ChannelSymptoms at_scale;
  for (int k = 0; k < 20; ++k) at_scale = clipped.check(0.12, true);
  EXPECT_TRUE(at_scale.out_of_range);
  EXPECT_FALSE(at_scale.repeating);
  EXPECT_FALSE(clipped.stuck(true));
  SampleTimingCheck order;
  EXPECT_EQ(order.check(10), SampleOrder::kFirst);
  EXPECT_EQ(order.check(11), SampleOrder::kNext);
  EXPECT_EQ(order.check(11), SampleOrder::kRepeated);
  EXPECT_EQ(order.check(9), SampleOrder::kOld);
  EXPECT_EQ(order.check(15), SampleOrder::kGap);
}

// The witness of a repeat: its own noise over a minute and a load creeping
// in move it less than the threshold; the body's 1.2 Hz mode at ten times
// the threshold's amplitude moves it past within 0.1 s, and a restart
// forgets what it saw.
TEST(SignalChecks, MotionWitnessSeesTheCornerMoveNotItsNoiseNorACreepingLoad) {
  const double dt = 0.001, sigma = 0.0002;
  const double threshold = 12 * MotionWitness::noise_gain(dt) * sigma;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, sigma);
  MotionWitness quiet(threshold, dt);
  bool moved = false;
  for (int k = 0; k < 60000; ++k) moved |= quiet.moved(0.01 + noise(rng), true, k == 0);
  EXPECT_FALSE(moved) << "a minute of noise";
  // 5 mm of load over 10 s: the body does not accelerate, nor may the band.
  MotionWitness creep(threshold, dt);
  for (int k = 0; k < 10000; ++k) moved |= creep.moved(0.005 * k / 10000.0, true, k == 0);
  EXPECT_FALSE(moved) << "a creeping load";
  MotionWitness body(threshold, dt);
  const double amplitude = 10 * threshold;
  int first_moved = -1;
  for (int k = 0; k < 1000 && first_moved < 0; ++k) {
    if (body.moved(amplitude * std::sin(2 * M_PI * 1.2 * k * dt) + noise(rng), true, k == 0)) first_moved = k;
  }
  EXPECT_GT(first_moved, 0);
  EXPECT_LT(first_moved, 100) << "the 1.2 Hz mode moves it within 0.1 s";
  EXPECT_FALSE(body.moved(0.0, true, true)) << "restarted";
  EXPECT_FALSE(body.moved(1.0, false, false)) << "an invalid witness witnesses nothing";
}

// The quarter-car body equation (4.1) with a linear damper, integrated
// finely: D follows zB'' as the first-order lag (6.1).
struct LinearCorner {
  double mb = 350, cb = 22000;
  double d = 0, ddot = 0;
  // Drive the body with acceleration a: D + T Ddot = K a.
  void step(double accel, double damping, double dt) {
    const int sub = 20;
    for (int k = 0; k < sub; ++k) {
      ddot = (mb * accel - cb * d) / damping;
      d += ddot * dt / sub;
    }
  }
};

TEST(ParityResidual, VanishesOnItsModelAndReadsAnOffsetAsItself) {
  for (double damping : {300.0, 1500.0, 4000.0}) {
    ParityResidual parity({350, 22000, 1e-3, 15.0});
    LinearCorner corner;
    std::mt19937 rng(1);
    std::normal_distribution<double> n(0, 1);
    double accel = 0, sum = 0, sum_offset = 0;
    int count = 0;
    for (int k = 0; k < 20000; ++k) {
      accel = 0.98 * accel + 0.5 * n(rng);  // a smooth body acceleration
      corner.step(accel, damping, 1e-3);
      const bool offset = k >= 10000;
      const double r = parity.step(corner.d, accel + (offset ? 0.6 : 0.0), damping);
      if (k > 2000 && k < 10000) {
        sum += r;
        ++count;
      }
      if (k > 12000) sum_offset += r;
    }
    EXPECT_NEAR(sum / count, 0.0, 0.02) << damping;
    EXPECT_NEAR(sum_offset / 8000 - sum / count, -0.6, 0.05) << damping;  // -a, any damping
  }
}

TEST(ResidualEvaluator, MeanAndVarianceTestsAgainstTheLearnedSpread) {
  EvaluatorParams p;
  p.learn_period_s = 5;
  ResidualEvaluator e(p);
  std::mt19937 rng(2);
  std::normal_distribution<double> n(0, 1);
  double t = 0;
  int mean_alarms = 0, variance_alarms = 0;
  for (; t < 30; t += 1e-3) {
    e.update(n(rng), 1.0, true);
    mean_alarms += e.mean_alarm();
    variance_alarms += e.variance_alarm();
  }
  ASSERT_TRUE(e.learned());
  EXPECT_EQ(mean_alarms, 0);
  EXPECT_EQ(variance_alarms, 0);
  // A rough road: twice the excitation, twice the residual: no alarm.
  for (double u = 0; u < 5; u += 1e-3) e.update(2 * n(rng), 2.0, false);
  EXPECT_FALSE(e.mean_alarm() || e.variance_alarm());
  // An offset of two sigma (nine spreads of the 10 ms mean): the mean test fires.
  for (double u = 0; u < 0.5; u += 1e-3) e.update(2.0 + n(rng), 1.0, false);
  EXPECT_TRUE(e.mean_alarm());
  // A gain of 1.5: the variance test fires, the mean test does not.
  for (double u = 0; u < 3; u += 1e-3) e.update(1.5 * n(rng), 1.0, false);
  EXPECT_TRUE(e.variance_alarm());
  EXPECT_FALSE(e.mean_alarm());
}

}  // namespace
}  // namespace suspension::diagnosis
