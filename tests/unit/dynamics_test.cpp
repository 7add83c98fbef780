// The plant against analytic results: quarter-car transfer functions,
// static equilibrium, steady-state roll and pitch, the ISO 8608 PSD, and
// the building blocks (dampers, lag, dead time, current map, PRBS).

#include "config/vehicle_config.h"
#include "dynamics/current_map.h"
#include "dynamics/damper.h"
#include "dynamics/drive_profile.h"
#include "dynamics/full_car.h"
#include "dynamics/lag.h"
#include "dynamics/quarter_car.h"
#include "dynamics/road.h"
#include "sim/plant_builder.h"

#include <gtest/gtest.h>
#include <Eigen/Dense>
#include <unsupported/Eigen/FFT>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <set>

namespace suspension::dynamics {
namespace {

constexpr double kPi = std::numbers::pi;
const std::string kDeploy = SUSPENSION_DEPLOY_DIR;

config::VehicleConfig sedan(const std::vector<std::string>& overrides = {}) {
  auto loaded = config::load_vehicle_config(kDeploy + "/config/sedan.pb.txt", overrides);
  EXPECT_TRUE(loaded.ok()) << config::to_string(loaded.errors);
  return loaded.value;
}

// --- building blocks ------------------------------------------------------

TEST(Damper, NonlinearCharacteristicIsEq33PerSide) {
  NonlinearDamper d{1200, 1500, 150, 200, 40, 60};
  // Compression at 0.25 m/s: 1200*0.25 + 150*0.5 + 40*tanh(250).
  EXPECT_NEAR(d.force(0.25), 300 + 75 + 40, 1e-9);
  // Rebound at -0.25 m/s: -(1500*0.25 + 200*0.5 + 60).
  EXPECT_NEAR(d.force(-0.25), -(375 + 100 + 60), 1e-9);
  EXPECT_NEAR(d.force(0.0), 0.0, 1e-12);
}

TEST(Damper, PiecewiseLinearIsContinuousAtEveryBreakpoint) {
  PiecewiseLinearDamper d;
  d.slope_nspm = {2000, 1200, 800, 3000, 1800, 1000};
  d.friction_compression_n = 100;
  d.friction_rebound_n = 50;
  for (double v : {d.v13_mps, d.v35_mps, d.v24_mps, d.v46_mps}) {
    EXPECT_NEAR(d.force(v - 1e-9), d.force(v + 1e-9), 1e-4) << "at " << v;
  }
  // Slopes on each segment, (3.4).
  EXPECT_NEAR((d.force(0.2) - d.force(0.15)) / 0.05, 1200, 1e-6);
  EXPECT_NEAR((d.force(-0.5) - d.force(-0.6)) / 0.1, 1000, 1e-6);
  EXPECT_NEAR(d.force(0.05), 100 + 2000 * 0.05, 1e-6);
  EXPECT_NEAR(d.force(-0.05), -50 - 3000 * 0.05, 1e-6);
}

TEST(Actuator, DeadTimeDelaysByWholeSteps) {
  DeadTime delay(0.003, 0.001, 0.0);
  EXPECT_EQ(delay.steps(), 3u);
  std::vector<double> out;
  for (int k = 1; k <= 6; ++k) out.push_back(delay.step(k));
  EXPECT_EQ(out, (std::vector<double>{0, 0, 0, 1, 2, 3}));
}

TEST(Actuator, LagReachesSixtyThreePercentAtItsTimeConstant) {
  FirstOrderLag lag(0.010, 0.001, 0.0);
  double y = 0;
  for (int k = 0; k < 10; ++k) y = lag.step(1.0);
  EXPECT_NEAR(y, 1.0 - std::exp(-1.0), 1e-12);
}

TEST(Actuator, SemiActiveDamperFollowsDemandThroughDeadTimeAndLagWithinRange) {
  SemiActiveDamperParams p;
  p.damping_min_nspm = 100;
  p.damping_max_nspm = 5000;
  p.time_constant_s = 0.008;
  p.dead_time_s = 0.002;
  p.initial_damping_nspm = 1000;
  SemiActiveDamper damper(p, 0.001);
  damper.demand_damping(9000);  // above the range: clipped
  std::vector<double> realised;
  for (int k = 0; k < 100; ++k) {
    damper.step();
    realised.push_back(damper.realised_damping_nspm());
  }
  EXPECT_DOUBLE_EQ(realised[0], 1000.0);  // dead time: nothing yet
  EXPECT_DOUBLE_EQ(realised[1], 1000.0);
  EXPECT_GT(realised[2], 1000.0);
  EXPECT_LE(*std::max_element(realised.begin(), realised.end()), 5000.0);
  EXPECT_DOUBLE_EQ(realised.back(), 5000.0);
}

// The valve moves through a step, not at its start: its damping within the
// step runs from the step's first value to its last (the plant's integrator
// stages see the valve where it is; an output sampled at the step's end sees
// the same damping as the next step's start).
TEST(Actuator, SemiActiveDamperMovesThroughTheStepFromItsStartToItsEnd) {
  SemiActiveDamperParams p;
  p.dead_time_s = 0.0;
  p.time_constant_s = 0.004;
  p.initial_damping_nspm = 1000;
  SemiActiveDamper damper(p, 0.001);
  damper.demand_damping(4000);
  damper.step();
  const double end_nspm = damper.realised_damping_nspm();
  ASSERT_GT(end_nspm, 1500.0);
  EXPECT_DOUBLE_EQ(damper.force(0.1, 0.0), 1000.0 * 0.1);
  EXPECT_DOUBLE_EQ(damper.force(0.1, 0.5), 0.5 * (1000.0 + end_nspm) * 0.1);
  EXPECT_DOUBLE_EQ(damper.force(0.1), end_nspm * 0.1);
  damper.step();
  EXPECT_DOUBLE_EQ(damper.force(0.1, 0.0), end_nspm * 0.1);  // continuous across the sample
  damper.set_stuck(true);
  damper.step();
  EXPECT_DOUBLE_EQ(damper.force(0.1, 0.0), damper.force(0.1, 1.0));  // a stuck valve does not move in the step
}

TEST(Actuator, ValveCurrentSetsDampingThroughTheMap) {
  SemiActiveDamperParams p;
  p.dead_time_s = 0;
  p.time_constant_s = 0;
  p.current_map = {{0.2, 4000}, {0.7, 1000}, {1.2, 200}};
  p.damping_min_nspm = 200;
  p.damping_max_nspm = 4000;
  SemiActiveDamper damper(p, 0.001);
  damper.demand_current(0.45);  // half way down the first segment
  damper.step();
  EXPECT_DOUBLE_EQ(damper.realised_damping_nspm(), 2500.0);
  damper.demand_current(damper.current_map().current_for_damping(600.0));
  damper.step();
  EXPECT_NEAR(damper.realised_damping_nspm(), 600.0, 1e-9);
}

TEST(Actuator, ActiveForceIsLimitedAndPowerSigned) {
  ActiveActuator active(1000, 1000, 0.001);
  active.demand_force(5000);
  for (int k = 0; k < 100; ++k) active.step();
  EXPECT_DOUBLE_EQ(active.force_n(), 1000.0);
  // Pushing the body up while the suspension extends (Ddot < 0) is work done.
  EXPECT_DOUBLE_EQ(active.power_w(-0.1), 100.0);
  EXPECT_DOUBLE_EQ(active.power_w(0.1), -100.0);
}

TEST(Actuator, VariableSpringFollowsSlowlyWithinItsRange) {
  VariableSpring spring(20000, 15000, 35000, 0.3, 0.001);  // (2.1): hundreds of ms
  spring.demand_stiffness(30000);
  for (int k = 0; k < 300; ++k) spring.step();
  EXPECT_NEAR(spring.stiffness_npm(), 20000 + 10000 * (1 - std::exp(-1.0)), 1.0);  // one time constant
  spring.demand_stiffness(90000);                                                  // beyond the range
  double highest = 0;
  for (int k = 0; k < 5000; ++k) {
    spring.step();
    highest = std::max(highest, spring.stiffness_npm());
  }
  EXPECT_LE(highest, 35000.0);  // never beyond the range
  EXPECT_NEAR(spring.stiffness_npm(), 35000.0, 0.01);
}

TEST(DriveProfile, ManoeuvresGiveTheirAccelerationsAndSpeed) {
  const double dt = 0.001;
  DriveProfile drive(20.0, {},
                     {{ManoeuvreParams::Kind::kLaneChange, 1.0, 2.0, 6.0, 0.5},
                      {ManoeuvreParams::Kind::kSteadyCornering, 4.0, 3.0, 4.0, 0.5},
                      {ManoeuvreParams::Kind::kBraking, 8.0, 2.0, 5.0, 0.5}},
                     2.7);
  double ay_max = 0, ay_min = 0, ay_hold = 0, speed_before = 0;
  while (drive.state().time_s < 11.0 - 1e-9) {
    drive.step(dt);
    const auto& s = drive.state();
    ay_max = std::max(ay_max, s.lateral_accel_mps2);
    ay_min = std::min(ay_min, s.lateral_accel_mps2);
    if (std::abs(s.time_s - 5.5) < 0.5 * dt) ay_hold = s.lateral_accel_mps2;
    if (std::abs(s.time_s - 8.0) < 0.5 * dt) speed_before = s.speed_mps;
    if (std::abs(s.time_s - 5.5) < 0.5 * dt) {
      EXPECT_NEAR(s.yaw_rate_radps, 4.0 / 20.0, 1e-9);  // ay / v
      EXPECT_NEAR(s.steering_angle_rad, 2.7 * 4.0 / 400.0, 1e-9);
    }
  }
  // Lane change: one full sine of +-6 m/s^2; cornering holds 4 m/s^2.
  EXPECT_NEAR(ay_max, 6.0, 1e-3);
  EXPECT_NEAR(ay_min, -6.0, 1e-3);
  EXPECT_NEAR(ay_hold, 4.0, 1e-12);
  // Braking: a 2 s trapezoid of 5 m/s^2 with 0.5 s ramps takes 7.5 m/s off.
  EXPECT_NEAR(speed_before - drive.state().speed_mps, 7.5, 0.01);
  EXPECT_NEAR(drive.state().distance_m, 20.0 * 8.0 + (20.0 + 12.5) / 2 * 2.0 + 12.5 * 1.0, 0.2);
}

// The car answers the driver with a lag (Handling): the steering and the
// brake pressure say what comes, the accelerations follow.
TEST(DriveProfile, TheCarAnswersSteeringAndBrakeWithItsResponseLag) {
  const double dt = 0.001, tau_y = 0.12, tau_x = 0.08, k = 1e-6;  // 1 m/s^2 per MPa
  DriveProfile drive(20.0, {},
                     {{ManoeuvreParams::Kind::kSteadyCornering, 1.0, 3.0, 4.0, 0.0},
                      {ManoeuvreParams::Kind::kBraking, 5.0, 2.0, 5.0, 0.0}},
                     2.7, {tau_y, tau_x, k});
  // The step is in from the sample at its start: n samples of it by then.
  auto share = [&](double start_s, double tau) { return 1 - std::exp(-(drive.state().time_s - start_s + dt) / tau); };
  while (drive.state().time_s < 1.0 + tau_y - 1e-9) drive.step(dt);
  // One time constant into a step of 4 m/s^2: 63 % of it; the steering
  // asks for all of it from the start.
  EXPECT_NEAR(share(1.0, tau_y), 1 - std::exp(-1.0), 0.01);
  EXPECT_NEAR(drive.state().lateral_accel_mps2, 4.0 * share(1.0, tau_y), 1e-9);
  EXPECT_NEAR(drive.state().steering_angle_rad, 2.7 * 4.0 / 400.0, 1e-9);
  while (drive.state().time_s < 3.5 - 1e-9) drive.step(dt);
  EXPECT_NEAR(drive.state().lateral_accel_mps2, 4.0, 1e-6);  // steady state
  EXPECT_DOUBLE_EQ(drive.state().brake_pressure_pa, 0.0);
  while (drive.state().time_s < 5.0 + tau_x - 1e-9) drive.step(dt);
  EXPECT_NEAR(drive.state().brake_pressure_pa, 5.0e6, 1e-3);  // 5 m/s^2 at 1 m/s^2 per MPa
  EXPECT_NEAR(drive.state().longitudinal_accel_mps2, -5.0 * share(5.0, tau_x), 1e-9);
  EXPECT_TRUE(drive.state().braking);
  while (drive.state().time_s < 7.0 + tau_x - 1e-9) drive.step(dt);
  EXPECT_DOUBLE_EQ(drive.state().brake_pressure_pa, 0.0);  // released
  EXPECT_LT(drive.state().longitudinal_accel_mps2, -1.0);  // the car still slowing
}

TEST(DriveProfile, SpeedProfileIsPiecewiseLinear) {
  DriveProfile drive(0.0, {{0.0, 10.0}, {2.0, 20.0}, {4.0, 20.0}}, {}, 2.7);
  for (int k = 0; k < 1000; ++k) drive.step(0.001);
  EXPECT_NEAR(drive.state().speed_mps, 15.0, 1e-9);
  EXPECT_NEAR(drive.state().longitudinal_accel_mps2, 5.0, 1e-6);
  for (int k = 0; k < 2000; ++k) drive.step(0.001);
  EXPECT_NEAR(drive.state().speed_mps, 20.0, 1e-9);
}

TEST(Road, SineSweepRisesInFrequencyAndItsRateIsTheDerivative) {
  RigParams p;
  p.kind = RigParams::Kind::kSineSweep;
  p.amplitude_m = 0.005;
  p.start_hz = 1;
  p.end_hz = 20;
  p.sweep_time_s = 10;
  RigExcitation rig(p, 1);
  auto crossings = [&](double from, double to) {
    int n = 0;
    double last = rig.height_m(from);
    for (double t = from + 1e-4; t < to; t += 1e-4) {
      const double h = rig.height_m(t);
      if ((h > 0) != (last > 0)) ++n;
      last = h;
    }
    return n;
  };
  // Logarithmic sweep: frequency 1 Hz * 20^(t/10); about 2 crossings per cycle.
  EXPECT_NEAR(crossings(0.0, 1.0) / 2.0, (std::pow(20.0, 0.1) - 1) / (std::log(20.0) / 10), 1.0);
  EXPECT_GT(crossings(9.0, 10.0), 5 * crossings(0.0, 1.0));
  for (double t : {0.3, 4.1, 9.7}) {
    const double numeric = (rig.height_m(t + 1e-6) - rig.height_m(t - 1e-6)) / 2e-6;
    EXPECT_NEAR(rig.rate_mps(t), numeric, 1e-6);
    EXPECT_LE(std::abs(rig.height_m(t)), 0.005);
  }
}

TEST(CurrentMap, InverseRoundTripsAndDefaultSpansRange) {
  CurrentMap map({}, 100, 5000);
  EXPECT_DOUBLE_EQ(map.damping_for_current(0.2), 5000);
  EXPECT_DOUBLE_EQ(map.damping_for_current(1.2), 100);
  for (double d : {150.0, 800.0, 2500.0, 4900.0}) {
    EXPECT_NEAR(map.damping_for_current(map.current_for_damping(d)), d, 1e-9);
  }
  CurrentMap custom({{0.2, 4000}, {0.6, 1500}, {1.0, 1500}, {1.4, 300}}, 300, 4000);
  EXPECT_NEAR(custom.current_for_damping(2750), 0.4, 1e-12);
  EXPECT_DOUBLE_EQ(custom.current_for_damping(1500), 0.6);  // flat part: the lowest current
  EXPECT_DOUBLE_EQ(custom.current_for_damping(10), 1.4);
}

TEST(Road, PrbsIsMaximalLength) {
  RigParams p;
  p.register_bits = 7;
  p.bit_time_s = 1.0;
  p.bandwidth_hz = 1000;  // edges practically sharp
  RigExcitation rig(p, 3);
  std::vector<int> bits;
  bits.reserve(254);
  for (int k = 0; k < 254; ++k) bits.push_back(rig.height_m(k + 0.5) > 0 ? 1 : 0);
  // Period 2^7 - 1 = 127, and no shorter one.
  for (int k = 0; k < 127; ++k) ASSERT_EQ(bits[static_cast<std::size_t>(k)], bits[static_cast<std::size_t>(k + 127)]);
  for (int period = 1; period < 127; ++period) {
    bool repeats = true;
    for (int k = 0; k + period < 254 && repeats; ++k) {
      repeats =
          bits[static_cast<std::size_t>(k)] == bits[static_cast<std::size_t>(k) + static_cast<std::size_t>(period)];
    }
    EXPECT_FALSE(repeats) << "period " << period;
  }
}

TEST(Road, ObstaclesHaveTheirHeightAndLength) {
  Obstacles obstacles({{ObstacleParams::Kind::kBoard, 10, 0.02, 0.3, ObstacleParams::Where::kBoth, 5, 3},
                       {ObstacleParams::Kind::kPothole, 50, 0.05, 1.0, ObstacleParams::Where::kLeft, 0, 1}});
  EXPECT_DOUBLE_EQ(obstacles.height_m(Track::kLeft, 10.15), 0.02);
  EXPECT_DOUBLE_EQ(obstacles.height_m(Track::kRight, 20.15), 0.02);  // third board
  EXPECT_DOUBLE_EQ(obstacles.height_m(Track::kLeft, 25.15), 0.0);    // only three
  EXPECT_DOUBLE_EQ(obstacles.height_m(Track::kLeft, 9.9), 0.0);
  EXPECT_NEAR(obstacles.height_m(Track::kLeft, 50.5), -0.05, 1e-12);
  EXPECT_DOUBLE_EQ(obstacles.height_m(Track::kRight, 50.5), 0.0);
}

// --- ISO 8608 -------------------------------------------------------------

// Welch PSD (Hann, 50 % overlap), one-sided, of samples spaced dx.
std::vector<double> welch_psd(const std::vector<double>& x, double dx, std::size_t segment) {
  std::vector<double> window(segment);
  double u = 0;
  for (std::size_t i = 0; i < segment; ++i) {
    window[i] = 0.5 - 0.5 * std::cos(2 * kPi * static_cast<double>(i) / static_cast<double>(segment));
    u += window[i] * window[i];
  }
  std::vector<double> psd(segment / 2, 0.0);
  Eigen::FFT<double> fft;
  int segments = 0;
  for (std::size_t start = 0; start + segment <= x.size(); start += segment / 2) {
    std::vector<double> chunk(segment);
    for (std::size_t i = 0; i < segment; ++i) chunk[i] = x[start + i] * window[i];
    std::vector<std::complex<double>> spectrum;
    fft.fwd(spectrum, chunk);
    for (std::size_t j = 1; j < segment / 2; ++j) psd[j] += 2.0 * std::norm(spectrum[j]) * dx / u;
    ++segments;
  }
  for (double& p : psd) p /= segments;
  return psd;
}

TEST(Road, Iso8608PsdFollowsTheClassLineWithinFifteenPercentPerOctave) {
  double worst = 0;
  for (int road_class : {0, 2, 4}) {
    Iso8608Params p;
    p.road_class = road_class;
    const RandomRoad road(p, 5000.0, 42);
    const double dx = road.spacing_m();
    const std::size_t segment = 8192;
    for (Track track : {Track::kLeft, Track::kRight}) {
      const auto psd = welch_psd(road.samples(track), dx, segment);
      const double dn = 1.0 / (static_cast<double>(segment) * dx);
      // Octave bands from 0.05 to 6.4 cycles/m: mean of estimate / class line.
      for (double lo = 0.05; lo < 5.0; lo *= 2.0) {
        double ratio = 0;
        int bins = 0;
        for (std::size_t j = 1; j < psd.size(); ++j) {
          const double n = static_cast<double>(j) * dn;
          if (n < lo || n >= 2 * lo) continue;
          ratio += psd[j] / iso8608_psd(road_class, 2.0, n);
          ++bins;
        }
        ASSERT_GT(bins, 0);
        ratio /= bins;
        worst = std::max(worst, std::abs(ratio - 1.0));
        EXPECT_NEAR(ratio, 1.0, 0.15) << "class " << road_class << " track " << static_cast<int>(track) << " band "
                                      << lo << "-" << 2 * lo << " cycles/m";
      }
    }
  }
  std::printf("ISO 8608 classes A, C, E, both tracks, octaves 0.05-6.4 cycles/m: largest deviation %.1f %%\n",
              100 * worst);
}

TEST(Road, RandomRoadIsReproducibleFromItsSeed) {
  Iso8608Params p;
  const RandomRoad a(p, 500.0, 7), b(p, 500.0, 7), c(p, 500.0, 8);
  EXPECT_EQ(a.samples(Track::kLeft), b.samples(Track::kLeft));
  EXPECT_NE(a.samples(Track::kLeft), c.samples(Track::kLeft));
}

// --- quarter car ----------------------------------------------------------

struct Amplitudes {
  double body_accel, tyre_load;
};

// Steady-state amplitudes of zB'' and Fz_dyn for r = A sin(w t).
Amplitudes simulate_sine(const QuarterCarParams& p, double frequency_hz, double amplitude_m) {
  const double dt = 0.001;
  QuarterCar car(p, dt);
  const double w = 2 * kPi * frequency_hz;
  auto road = [&](double t) { return RoadInput{amplitude_m * std::sin(w * t), amplitude_m * w * std::cos(w * t)}; };
  const double settle_s = 10.0;
  const double periods = std::ceil(4.0 * frequency_hz);  // at least 4 s of whole periods
  const auto settle_steps = static_cast<int>(std::round(settle_s / dt));
  const auto fit_steps = static_cast<int>(std::round(periods / frequency_hz / dt));
  for (int k = 0; k < settle_steps; ++k) car.step(road);
  double as = 0, ac = 0, fs = 0, fc = 0;
  for (int k = 0; k < fit_steps; ++k) {
    car.step(road);
    const double t = car.time_s();
    as += car.state().body_accel_mps2 * std::sin(w * t);
    ac += car.state().body_accel_mps2 * std::cos(w * t);
    fs += car.state().tyre_dynamic_n * std::sin(w * t);
    fc += car.state().tyre_dynamic_n * std::cos(w * t);
  }
  const double scale = 2.0 / fit_steps;
  return {scale * std::hypot(as, ac), scale * std::hypot(fs, fc)};
}

TEST(QuarterCar, SineResponseMatchesAnalyticTransferFunctionsWithinOnePercent) {
  QuarterCarParams p;
  p.body_mass_kg = 350;
  p.wheel_mass_kg = 40;
  p.spring_stiffness_npm = 20000;
  p.tyre.stiffness_npm = 200000;
  p.damper.semi_active = true;
  p.damper.initial_damping_nspm = 1500;  // held: a linear damper
  p.damper.friction_compression_n = p.damper.friction_rebound_n = 0;
  const double amplitude = 0.001;
  double worst = 0;
  for (double f : {0.5, 1.0, 1.5, 2.0, 4.0, 8.0, 10.0, 12.0, 15.0, 20.0, 25.0}) {
    const std::complex<double> s(0.0, 2 * kPi * f);
    const std::complex<double> k = p.spring_stiffness_npm + 1500.0 * s;
    const double cw = p.tyre.stiffness_npm;
    const std::complex<double> det = (p.body_mass_kg * s * s + k) * (p.wheel_mass_kg * s * s + cw + k) - k * k;
    const std::complex<double> zb = k * cw / det;
    const std::complex<double> zw = cw * (p.body_mass_kg * s * s + k) / det;
    const double body_accel = std::abs(s * s * zb) * amplitude;
    const double tyre_load = std::abs(cw * (1.0 - zw)) * amplitude;
    const auto sim = simulate_sine(p, f, amplitude);
    EXPECT_NEAR(sim.body_accel / body_accel, 1.0, 0.01) << f << " Hz body acceleration";
    EXPECT_NEAR(sim.tyre_load / tyre_load, 1.0, 0.01) << f << " Hz dynamic tyre load";
    worst = std::max({worst, std::abs(sim.body_accel / body_accel - 1.0), std::abs(sim.tyre_load / tyre_load - 1.0)});
  }
  std::printf("quarter car 0.5-25 Hz: largest magnitude error %.4f %%\n", 100 * worst);
}

// --- full car -------------------------------------------------------------

TEST(FullCar, StaticEquilibriumHoldsWithoutInput) {
  for (const char* file : {"sedan.pb.txt", "van6.pb.txt"}) {
    auto loaded = config::load_vehicle_config(kDeploy + "/config/" + file);
    ASSERT_TRUE(loaded.ok());
    FullCar car(sim::full_car_params(loaded.value), 0.001);
    for (int k = 0; k < 10000; ++k) car.step([](double, int) { return RoadInput{}; }, BodyLoads{});
    EXPECT_LT(car.state().cwiseAbs().maxCoeff(), 1e-12) << file;
    // Static loads carry the whole vehicle.
    double total = 0, unsprung = 0;
    for (int i = 0; i < car.corner_count(); ++i) {
      total += car.static_load_n(i);
      unsprung += loaded.value.corner(i).unsprung_mass_kg();
      EXPECT_GT(car.static_load_n(i), 0.0);
    }
    EXPECT_NEAR(total, (loaded.value.body().mass_kg() + unsprung) * 9.81, 1e-6) << file;
  }
}

TEST(FullCar, SedanStaticLoadsFollowTheCentreOfGravity) {
  const auto vehicle = sedan();
  FullCar car(sim::full_car_params(vehicle), 0.001);
  // Body 1400 kg, CoG 1.2 m behind the front axle of a 2.7 m wheelbase:
  // 1.5/2.7 of it on the front axle, plus the wheels' own weight.
  EXPECT_NEAR(car.static_load_n(0), (1400 * 1.5 / 2.7 / 2 + 45) * 9.81, 1e-6);
  EXPECT_NEAR(car.static_load_n(2), (1400 * 1.2 / 2.7 / 2 + 40) * 9.81, 1e-6);
}

// Settles the sedan under a held manoeuvre load and returns the body state.
BodyTruth settle(const config::VehicleConfig& vehicle, const BodyLoads& loads) {
  FullCar car(sim::full_car_params(vehicle), 0.001);
  for (int k = 0; k < 15000; ++k) car.step([](double, int) { return RoadInput{}; }, loads);
  return car.body();
}

// Coulomb friction would hold the body off its equilibrium: remove it.
config::VehicleConfig sedan_without_friction() {
  std::vector<std::string> no_friction;
  for (const char* id : {"FL", "FR", "RL", "RR"}) {
    no_friction.push_back(std::string("corner[") + id + "].damper.friction_compression_n=0");
    no_friction.push_back(std::string("corner[") + id + "].damper.friction_rebound_n=0");
  }
  return sedan(no_friction);
}

// Effective stiffness of a suspension spring in series with the tyre.
double series(double a, double b) {
  return a * b / (a + b);
}

TEST(FullCar, SteadyCorneringGivesTheAnalyticRollAngleWithinTwoPercent) {
  const auto vehicle = sedan_without_friction();
  const double ay = 4.0;
  const auto body = settle(vehicle, BodyLoads{0.0, ay});
  // Per axle: spring plus twice the bar (it acts on the deflection
  // difference) in series with the tyre, at half-track t: K = 2 k t^2.
  double roll_stiffness = 0;
  const struct {
    int left;
    double bar;
  } axles[] = {{0, 15000}, {2, 8000}};
  for (const auto& axle : axles) {
    const auto& c = vehicle.corner(axle.left);
    const double k = series(c.spring_stiffness_npm() + 2 * axle.bar, c.tyre().stiffness_npm());
    roll_stiffness += 2 * k * c.y_m() * c.y_m();
  }
  const double m = vehicle.body().mass_kg(), h = vehicle.body().cog_height_m();
  const double expected = m * h * ay / (roll_stiffness - m * 9.81 * h);
  std::printf("steady cornering %.1f m/s^2: roll %.5f rad, analytic %.5f rad\n", ay, body.roll_rad, expected);
  EXPECT_NEAR(body.roll_rad / expected, 1.0, 0.02) << "roll " << body.roll_rad << " rad, analytic " << expected;
  EXPECT_GT(body.roll_rad, 0.0);  // turning left rolls the left side up
  EXPECT_NEAR(body.pitch_rad, 0.0, 1e-9);
}

// A load leans into a curve with the body: 140 kg spread over the four
// corners rolls the sedan as a 1540 kg body would (before, the manoeuvre
// moment took the configured 1400 kg: 0.0413 rad, 10 % too little).
TEST(FullCar, ALoadAddsItsOwnManoeuvreMoment) {
  const auto vehicle = sedan_without_friction();
  const double ay = 4.0, load_kg = 140.0;
  FullCar car(sim::full_car_params(vehicle), 0.001);
  for (int i = 0; i < 4; ++i) car.add_mass(i, load_kg / 4);
  for (int k = 0; k < 15000; ++k) car.step([](double, int) { return RoadInput{}; }, BodyLoads{0.0, ay});
  const auto nominal = settle(vehicle, BodyLoads{0.0, ay});
  const double m = vehicle.body().mass_kg(), h = vehicle.body().cog_height_m();
  // Roll stiffness from the nominal car's own answer (as analytic above):
  // phi = m h ay / (K - m g h).
  const double roll_stiffness = m * h * ay / nominal.roll_rad + m * 9.81 * h;
  const double loaded = m + load_kg;
  const double expected = loaded * h * ay / (roll_stiffness - loaded * 9.81 * h);
  std::printf("loaded +%.0f kg at %.1f m/s^2: roll %.5f rad, expected %.5f, nominal %.5f\n", load_kg, ay,
              car.body().roll_rad, expected, nominal.roll_rad);
  EXPECT_NEAR(car.body().roll_rad / expected, 1.0, 0.005);
}

// The body accelerations the car outputs (what its accelerometers measure)
// are the derivative of its body motion: over every sample, the change of
// the body's rates is what the accelerations at its two ends give
// (trapezoid). A fast valve switched while the suspension moves is where a
// valve held as a staircase broke this: the sample saw the acceleration
// before the valve's jump, the step integrated the one after: 0.53 rad/s^2
// of roll in a sample here (0.010 with the valve moving through the step),
// and through a steady corner with the LQ controller a drift of
// 0.014 rad/s^2 that the supervisor's body angle integrated. Without friction, whose smoothed switching near
// zero deflection velocity is faster than the sample and aliases on its own.
TEST(FullCar, SampledBodyAccelerationsAreTheDerivativeOfItsRatesUnderASwitchingValve) {
  std::vector<std::string> fast_valves;
  for (const char* id : {"FL", "FR", "RL", "RR"}) {
    for (const char* field : {"damper.friction_compression_n=0", "damper.friction_rebound_n=0",
                              "damper_actuator.time_constant_s=0.001", "damper_actuator.dead_time_s=0"}) {
      fast_valves.push_back(std::string("corner[") + id + "]." + field);
    }
  }
  const auto vehicle = sedan(fast_valves);
  FullCar car(sim::full_car_params(vehicle), 0.001);
  const auto road = [](double t, int i) {
    const double f_hz = 1.3 + 0.7 * i, w = 2 * kPi * f_hz, a = 0.004;
    return RoadInput{a * std::sin(w * t + i), a * w * std::cos(w * t + i)};
  };
  const BodyLoads cornering{0.0, 4.0};
  for (int k = 0; k < 3000; ++k) car.step(road, cornering);  // into the corner
  double worst_roll_radps2 = 0, worst_pitch_radps2 = 0, largest_roll_accel_radps2 = 0;
  for (int k = 0; k < 5000; ++k) {
    const BodyTruth before = car.body();
    for (int i = 0; i < car.corner_count(); ++i) {
      // Hard or soft every 5 ms, each corner on its own pattern.
      car.damper(i).demand_damping(((k / 5) * (i + 3)) % 7 < 3 ? 4500 : 300);
    }
    car.step(road, cornering);
    const BodyTruth& after = car.body();
    const double roll = (after.roll_rate_radps - before.roll_rate_radps) / 0.001 -
                        0.5 * (before.roll_accel_radps2 + after.roll_accel_radps2);
    const double pitch = (after.pitch_rate_radps - before.pitch_rate_radps) / 0.001 -
                         0.5 * (before.pitch_accel_radps2 + after.pitch_accel_radps2);
    worst_roll_radps2 = std::max(worst_roll_radps2, std::abs(roll));
    worst_pitch_radps2 = std::max(worst_pitch_radps2, std::abs(pitch));
    largest_roll_accel_radps2 = std::max(largest_roll_accel_radps2, std::abs(after.roll_accel_radps2));
  }
  std::printf(
      "switching valve in a corner: per-sample rate change against its accelerations, worst roll %.4f, "
      "pitch %.4f rad/s^2 (roll accelerations up to %.2f)\n",
      worst_roll_radps2, worst_pitch_radps2, largest_roll_accel_radps2);
  EXPECT_GT(largest_roll_accel_radps2, 1.0);  // the valve does move the body
  EXPECT_LT(worst_roll_radps2, 0.05);
  EXPECT_LT(worst_pitch_radps2, 0.05);
}

// The same for the manoeuvre: a lateral and longitudinal acceleration
// that changes every sample (a slalom with braking), given as the value at
// each step's end. Held over the step instead, the sample's acceleration
// was under the last step's value while VehicleMotion reported the new
// one (the force balance's roll residual in a lane change on the van: 46
// against 36 N m rms).
TEST(FullCar, SampledBodyAccelerationsAreTheDerivativeOfItsRatesThroughAManoeuvre) {
  FullCar car(sim::full_car_params(sedan_without_friction()), 0.001);
  const auto loads_at = [](double t) {
    return BodyLoads{-3.0 * std::sin(2 * kPi * 0.3 * t), 5.0 * std::sin(2 * kPi * 0.5 * t)};
  };
  double worst_roll_radps2 = 0, worst_pitch_radps2 = 0;
  for (int k = 1; k <= 4000; ++k) {
    const BodyTruth before = car.body();
    car.step([](double, int) { return RoadInput{}; }, loads_at(0.001 * k));
    const BodyTruth& after = car.body();
    if (k == 1) continue;  // from rest, the first step starts from no manoeuvre
    worst_roll_radps2 =
        std::max(worst_roll_radps2, std::abs((after.roll_rate_radps - before.roll_rate_radps) / 0.001 -
                                             0.5 * (before.roll_accel_radps2 + after.roll_accel_radps2)));
    worst_pitch_radps2 =
        std::max(worst_pitch_radps2, std::abs((after.pitch_rate_radps - before.pitch_rate_radps) / 0.001 -
                                              0.5 * (before.pitch_accel_radps2 + after.pitch_accel_radps2)));
  }
  std::printf(
      "slalom with braking: per-sample rate change against its accelerations, worst roll %.5f, pitch %.5f "
      "rad/s^2\n",
      worst_roll_radps2, worst_pitch_radps2);
  EXPECT_LT(worst_roll_radps2, 0.001);
  EXPECT_LT(worst_pitch_radps2, 0.001);
}

TEST(FullCar, BrakingGivesTheAnalyticPitchWithinTwoPercent) {
  const auto vehicle = sedan_without_friction();
  const double ax = -6.0;
  const auto body = settle(vehicle, BodyLoads{ax, 0.0});
  // Heave and pitch equilibrium with corner springs k_i in series with the
  // tyres: [sum k, -sum kx; sum kx, -sum kx^2 + m g h] [zc; theta] = [0; m h ax].
  double k0 = 0, k1 = 0, k2 = 0;
  for (const auto& c : vehicle.corner()) {
    const double k = series(c.spring_stiffness_npm(), c.tyre().stiffness_npm());
    k0 += k;
    k1 += k * c.x_m();
    k2 += k * c.x_m() * c.x_m();
  }
  const double m = vehicle.body().mass_kg(), h = vehicle.body().cog_height_m();
  Eigen::Matrix2d a;
  a << k0, -k1, k1, -k2 + m * 9.81 * h;
  const Eigen::Vector2d solution = a.lu().solve(Eigen::Vector2d(0.0, m * h * ax));
  std::printf("braking %.1f m/s^2: pitch %.5f rad, analytic %.5f rad\n", ax, body.pitch_rad, solution[1]);
  EXPECT_NEAR(body.pitch_rad / solution[1], 1.0, 0.02) << "pitch " << body.pitch_rad << ", analytic " << solution[1];
  EXPECT_GT(body.pitch_rad, 0.0);  // braking dives the nose
  EXPECT_NEAR(body.heave_m / solution[0], 1.0, 0.02);
}

}  // namespace
}  // namespace suspension::dynamics
