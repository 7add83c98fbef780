// The vehicle-level force balance (services/supervisor/core/vehicle_parity.h)
// on a rigid body whose motion is made exactly by its four corners' forces:
// quiet without a fault, and each fault found at its corner as what it is.
// (On the full car in the simulator: tests/system/diagnosis_quality_test.cpp
// and tools/diagnosis-sweeps.)

#include "supervisor/core/vehicle_parity.h"
#include "estimation/vehicle_estimator.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

namespace suspension::supervisor {
namespace {

constexpr double kDt = 0.001;
constexpr double kPi = std::numbers::pi;

VehicleParityParams sedan_params() {
  VehicleParityParams p;
  p.model.corners = {{1.2, 0.775, 20000}, {1.2, -0.775, 20000}, {-1.5, 0.775, 17000}, {-1.5, -0.775, 17000}};
  p.model.bars = {{0, 1, 15000}, {2, 3, 8000}};
  p.model.cog_height_m = 0.55;
  p.model.dt_s = kDt;
  p.model.min_speed_mps = 2;
  p.valves.assign(4, VehicleParityParams::Valve{100, 5000, 0.008, 0.002, 1500});
  p.nominal_friction_n.assign(4, 0.0);  // the rigid body's dampers have none
  p.nominal_body_mass_kg = 1400;
  p.learn_period_s = 20;
  return p;
}

// A body of 1400 kg (Iyy 2100, Ixx 500) moved only by its corners' spring,
// bar and damper forces (full_car.cpp's equations, no manoeuvre, level
// road). The deflections are chosen (sums of sines, 0.7-13 Hz, distinct per
// corner) and the accelerations follow from them.
struct RigidBody {
  double damping_scale[4] = {1, 1, 1, 1};
  double friction_n[4] = {0, 0, 0, 0};
  double spring_scale[4] = {1, 1, 1, 1};
  double deflection_offset_m[4] = {0, 0, 0, 0};
  double deflection_gain[4] = {1, 1, 1, 1};
  double accel_offset_mps2[4] = {0, 0, 0, 0};
  double damping_nspm = 1500;
  double extra_heave_n = 0;  // an outside force no corner makes (3 Hz)

  void sample(double t, std::array<double, 4>& accel, std::array<double, 4>& measured) const {
    const auto p = sedan_params();
    std::array<double, 4> d{}, v{};
    for (int i = 0; i < 4; ++i) {
      d[static_cast<std::size_t>(i)] = 0;
      v[static_cast<std::size_t>(i)] = 0;
      for (int k = 0; k < 3; ++k) {
        const double f = (0.7 + 1.9 * i + 4.1 * k) * (1.0 + 0.13 * k);
        const double a = 0.01 / (1.0 + k);
        const double phase = 0.7 * i + 1.3 * k;
        d[static_cast<std::size_t>(i)] += a * std::sin(2 * kPi * f * t + phase);
        v[static_cast<std::size_t>(i)] += a * 2 * kPi * f * std::cos(2 * kPi * f * t + phase);
      }
    }
    std::array<double, 4> force{};
    for (std::size_t i = 0; i < 4; ++i) {
      force[i] = spring_scale[i] * p.model.corners[i].spring_stiffness_npm * d[i] +
                 damping_scale[i] * damping_nspm * v[i] + friction_n[i] * std::tanh(v[i] / 1e-3);
    }
    for (const auto& bar : p.model.bars) {
      const double f =
          bar.stiffness_npm * (d[static_cast<std::size_t>(bar.left)] - d[static_cast<std::size_t>(bar.right)]);
      force[static_cast<std::size_t>(bar.left)] += f;
      force[static_cast<std::size_t>(bar.right)] -= f;
    }
    double heave = 0, pitch = 0, roll = 0;
    for (std::size_t i = 0; i < 4; ++i) {
      heave += force[i];
      pitch += -p.model.corners[i].x_m * force[i];
      roll += p.model.corners[i].y_m * force[i];
    }
    heave += extra_heave_n * std::sin(2 * kPi * 3.0 * t);
    const double zc = heave / 1400, th = pitch / 2100, ph = roll / 500;
    for (std::size_t i = 0; i < 4; ++i) {
      accel[i] = zc - p.model.corners[i].x_m * th + p.model.corners[i].y_m * ph + accel_offset_mps2[i];
      measured[i] = deflection_gain[i] * d[i] + deflection_offset_m[i];
    }
  }
};

struct Outcome {
  bool symptom_before = false;
  bool detected = false;  // VEHICLE_PARITY confirmed after the fault
  bool unknown = false;   // UNKNOWN_FAULT listed
  int corner = -1;
  config::FaultType kind = config::FAULT_NONE;
  double confirmed_at_s = -1;
  int second_corner = -1;  // a second fault isolated while the first stands
  config::FaultType second_kind = config::FAULT_NONE;
  std::vector<VehicleParity::Refusal> refusals, taken_at_edge;
  Eigen::VectorXd reference, reference_sd;
};

// 20 s learning (refined to 30 s), the fault at 30 s unless said, 30 s
// more; the supervisor ticks at 100 Hz.
template <typename Inject>
// `faulty_accel_corner`: the accelerometer check's isolation, 0.5 s after
// the injection (as it isolates an offset on the full car).
Outcome run(Inject inject, VehicleParityParams params = sedan_params(), int inject_at_sample = 30000,
            int faulty_accel_corner = -1) {
  params.model.cog_height_m = 0.0;  // the rigid body here has no manoeuvre and no gravity moment
  VehicleParity parity(params);
  RigidBody body;
  std::array<double, 4> accel{}, deflection{}, demand{};
  demand.fill(1500);
  Outcome out;
  std::vector<std::pair<int, diagnosis::FaultEntry>> entries;
  // The default sensors' noise (0.02 m/s^2, 0.2 mm), from a fixed seed.
  std::mt19937 rng(7);
  std::normal_distribution<double> accel_noise(0.0, 0.02), deflection_noise(0.0, 0.0002);
  for (int k = 0; k < 60000; ++k) {
    const double t = k * kDt;
    if (k == inject_at_sample) inject(body);
    if (k == inject_at_sample + 500) parity.set_faulty_accelerometer(faulty_accel_corner);
    body.sample(t, accel, deflection);
    for (std::size_t i = 0; i < 4; ++i) {
      accel[i] += accel_noise(rng);
      deflection[i] += deflection_noise(rng);
    }
    // Until the accelerometer check isolates, the supervisor holds the balance.
    const bool suspect = faulty_accel_corner >= 0 && k >= inject_at_sample && k < inject_at_sample + 500;
    parity.observe(accel.data(), deflection.data(), demand.data(), 0, 0, 20, suspect, t);
    if (k % 10 == 0) {
      parity.evaluate(t);
      if (t < 30 && parity.fault().phase() != diagnosis::FaultPhase::kNone) out.symptom_before = true;
      if (t >= 30 && parity.fault().active()) out.detected = true;
      entries.clear();
      parity.append_entries(entries);
      for (const auto& [corner, e] : entries) {
        if (e.type == config::UNKNOWN_FAULT && corner < 0 && e.phase == diagnosis::FaultPhase::kConfirmed)
          out.unknown = true;
      }
      if (out.corner < 0 && parity.corner() >= 0) {
        out.corner = parity.corner();
        out.kind = parity.kind();
        out.confirmed_at_s = t;
      }
      if (out.second_corner < 0 && parity.second_corner() >= 0) {
        out.second_corner = parity.second_corner();
        out.second_kind = parity.second_kind();
      }
    }
  }
  EXPECT_TRUE(parity.learned());
  out.refusals = parity.refusals();
  out.taken_at_edge = parity.taken_at_edge();
  out.reference = parity.reference();
  out.reference_sd = parity.reference_standard_deviation();
  return out;
}

TEST(VehicleParity, IdentifiesTheBodyAndStaysQuietWithoutAFault) {
  const auto out = run([](RigidBody&) {});
  EXPECT_FALSE(out.symptom_before);
  EXPECT_EQ(out.corner, -1) << config::FaultType_Name(out.kind);
}

TEST(VehicleParity, AWornDamperIsFoundAtItsCorner) {
  const auto out = run([](RigidBody& b) { b.damping_scale[1] = 0.7; });
  EXPECT_FALSE(out.symptom_before);
  EXPECT_EQ(out.corner, 1);
  EXPECT_EQ(out.kind, config::DAMPING_CHANGE);
  EXPECT_LT(out.confirmed_at_s, 50.0);
  EXPECT_EQ(out.second_corner, -1) << "one fault, one isolation: " << config::FaultType_Name(out.second_kind);
}

// Two faults at once, at two corners: the first isolated as before, the
// second fitted together with it (alone, its pattern is partly the
// first's, and the two competed until neither won).
TEST(VehicleParity, TwoFaultsAtOnceAreEachFoundAtTheirCorner) {
  const auto out = run([](RigidBody& b) {
    b.damping_scale[0] = 0.7;
    b.friction_n[3] = 100;
  });
  EXPECT_FALSE(out.symptom_before);
  ASSERT_GE(out.corner, 0);
  ASSERT_GE(out.second_corner, 0);
  const bool damper_first = out.corner == 0;
  EXPECT_EQ(damper_first ? out.kind : out.second_kind, config::DAMPING_CHANGE);
  EXPECT_EQ(damper_first ? out.second_kind : out.kind, config::FRICTION_INCREASE);
  EXPECT_EQ(damper_first ? out.second_corner : out.corner, 3);
}

// An accelerometer the vehicle's own check has isolated leaves the body's
// accelerations to the other three: the force balance goes on and finds a
// worn damper elsewhere, with nothing unknown (held instead, it never did).
TEST(VehicleParity, WithoutAFaultyAccelerometerAWornDamperIsStillFound) {
  const auto out = run(
      [](RigidBody& b) {
        b.accel_offset_mps2[0] = 0.6;
        b.damping_scale[2] = 0.7;
      },
      sedan_params(), 30000, 0);
  EXPECT_EQ(out.corner, 2);
  EXPECT_EQ(out.kind, config::DAMPING_CHANGE);
  EXPECT_EQ(out.second_corner, -1);
  EXPECT_FALSE(out.unknown);
  // The offset alone, once left out: nothing at all.
  const auto alone = run([](RigidBody& b) { b.accel_offset_mps2[0] = 0.6; }, sedan_params(), 30000, 0);
  EXPECT_EQ(alone.corner, -1) << config::FaultType_Name(alone.kind);
  EXPECT_FALSE(alone.unknown);
}

TEST(VehicleParity, TwoWornDampersPresentFromTheStartAreBothFound) {
  const auto out = run(
      [](RigidBody& b) {
        b.damping_scale[1] = 0.7;
        b.damping_scale[2] = 0.7;
      },
      sedan_params(), 0);
  EXPECT_EQ(out.kind, config::DAMPING_CHANGE);
  EXPECT_EQ(out.second_kind, config::DAMPING_CHANGE);
  EXPECT_EQ(out.corner + out.second_corner, 3) << out.corner << " and " << out.second_corner;
}

// The configuration is the nominal model: a part outside its tolerance
// from the first sample is not learned as the car but found against the
// configured value, once the first learning period (20 s here) is over.
TEST(VehicleParity, AWornDamperPresentFromTheStartIsFoundAgainstTheConfiguration) {
  const auto out = run([](RigidBody& b) { b.damping_scale[1] = 0.7; }, sedan_params(), 0);
  EXPECT_EQ(out.corner, 1);
  EXPECT_EQ(out.kind, config::DAMPING_CHANGE);
  EXPECT_GT(out.confirmed_at_s, 20.0);
  EXPECT_LT(out.confirmed_at_s, 25.0);
  ASSERT_EQ(out.refusals.size(), 1u);
  EXPECT_EQ(out.refusals[0].corner, 1);
  EXPECT_EQ(out.refusals[0].kind, ParityKind::kDamping);
  EXPECT_NEAR(out.refusals[0].fitted, 0.7, 0.02);
  EXPECT_EQ(out.reference[6 + 2 * 1], 1.0);  // the nominal scale stays the reference
}

TEST(VehicleParity, FrictionPresentFromTheStartIsFoundAgainstTheConfiguration) {
  const auto out = run([](RigidBody& b) { b.friction_n[3] = 100; }, sedan_params(), 0);
  EXPECT_EQ(out.corner, 3);
  EXPECT_EQ(out.kind, config::FRICTION_INCREASE);
  ASSERT_EQ(out.refusals.size(), 1u);
  EXPECT_EQ(out.refusals[0].kind, ParityKind::kFriction);
  EXPECT_NEAR(out.refusals[0].fitted, 100, 10);
}

// A damper 14 % strong, 2 % beyond the default 12 % tolerance, is fitted
// (here 1.124, standard deviation 0.0034) outside it by less than
// admission_sigmas of its deviations: the learning cannot tell it from a
// part at the tolerance's edge, which is taken as the car, neither refused
// nor reported. One 25 % strong is outside by far more: refused, found.
TEST(VehicleParity, APartFittedJustOutsideItsToleranceIsTakenAtItsEdge) {
  const auto edge = run([](RigidBody& b) { b.damping_scale[1] = 1.14; }, sedan_params(), 0);
  EXPECT_TRUE(edge.refusals.empty()) << "fitted " << edge.refusals[0].fitted;
  EXPECT_DOUBLE_EQ(edge.reference[6 + 2 * 1], 1.12);
  EXPECT_GT(edge.reference_sd[6 + 2 * 1], 0.0);
  ASSERT_EQ(edge.taken_at_edge.size(), 1u);  // what the supervisor logs
  EXPECT_EQ(edge.taken_at_edge[0].corner, 1);
  EXPECT_GT(edge.taken_at_edge[0].fitted, 1.12);
  EXPECT_LE(edge.taken_at_edge[0].fitted - 1.12, 2 * edge.taken_at_edge[0].standard_deviation);
  EXPECT_FALSE(edge.symptom_before);
  EXPECT_FALSE(edge.detected);
  const auto outside = run([](RigidBody& b) { b.damping_scale[1] = 1.25; }, sedan_params(), 0);
  ASSERT_EQ(outside.refusals.size(), 1u);
  EXPECT_TRUE(outside.taken_at_edge.empty());
  EXPECT_EQ(outside.refusals[0].corner, 1);
  EXPECT_GT(outside.refusals[0].fitted - 1.12, 2 * outside.reference_sd[6 + 2 * 1]);
  EXPECT_EQ(outside.reference[6 + 2 * 1], 1.0);
  EXPECT_EQ(outside.corner, 1);
  EXPECT_EQ(outside.kind, config::DAMPING_CHANGE);
}

TEST(VehicleParity, APartWithinItsToleranceIsLearnedAsTheCar) {
  // 6 % less damping at FR and 25 N of friction at RR from the start:
  // within the default tolerance (12 %, 40 N), so the car, not a fault.
  const auto out = run(
      [](RigidBody& b) {
        b.damping_scale[1] = 0.94;
        b.friction_n[3] = 25;
      },
      sedan_params(), 0);
  EXPECT_FALSE(out.symptom_before);
  EXPECT_FALSE(out.detected);
  EXPECT_EQ(out.corner, -1) << config::FaultType_Name(out.kind);
  EXPECT_TRUE(out.refusals.empty());
  EXPECT_NEAR(out.reference[6 + 2 * 1], 0.94, 0.02);  // the sign model of the tanh friction costs ~1 %
  EXPECT_NEAR(out.reference[6 + 2 * 3 + 1], 25, 3);
}

// 21 s of the sound rigid body (learned after 20 s): what a restart
// restores from.
VehicleParity learned_on_the_sound_car(const VehicleParityParams& p) {
  VehicleParity source(p);
  const RigidBody body;
  std::array<double, 4> accel{}, deflection{}, demand{};
  demand.fill(1500);
  for (int k = 0; k < 21000; ++k) {
    body.sample(k * kDt, accel, deflection);
    source.observe(accel.data(), deflection.data(), demand.data(), 0, 0, 20, false, k * kDt);
  }
  return source;
}

// What learned_on_the_sound_car saved, for a restore test to alter.
ForceBalanceReferences references_of_the_sound_car(const VehicleParityParams& p) {
  ForceBalanceReferences saved;
  EXPECT_TRUE(learned_on_the_sound_car(p).save_references(saved));
  return saved;
}

TEST(VehicleParity, ARestoredReferenceOutsideTheToleranceIsNotTaken) {
  // A file learned before the budget existed (or with a wider one) holds a
  // worn damper as its reference: the configured value replaces it.
  VehicleParityParams p = sedan_params();
  p.model.cog_height_m = 0.0;
  ForceBalanceReferences saved = references_of_the_sound_car(p);
  ASSERT_EQ(saved.theta_size(), 6 + 2 * 4);
  saved.set_theta(6 + 2 * 1, 0.65);  // FR's damper scale
  VehicleParity restored(p);
  std::string why;
  ASSERT_TRUE(restored.restore_references(saved, why)) << why;
  EXPECT_EQ(restored.reference()[6 + 2 * 1], 1.0);
  ASSERT_EQ(restored.refusals().size(), 1u);
  EXPECT_EQ(restored.refusals()[0].corner, 1);
  EXPECT_EQ(restored.refusals()[0].kind, ParityKind::kDamping);
  EXPECT_EQ(restored.refusals()[0].fitted, 0.65);
}

TEST(VehicleParity, AReferenceTakenAtItsToleranceEdgeIsRestoredAsSaved) {
  // A part taken at its tolerance's edge (1.12, APartFittedJustOutside...)
  // is saved there; restored with no deviation, it must not be refused by
  // the rounding of |1.12 - 1| - 0.12 (1e-16).
  VehicleParityParams p = sedan_params();
  p.model.cog_height_m = 0.0;
  ForceBalanceReferences saved = references_of_the_sound_car(p);
  ASSERT_EQ(saved.theta_size(), 6 + 2 * 4);
  saved.set_theta(6 + 2 * 1, 1.0 + p.min_damping_change);
  saved.set_theta(6 + 2 * 2 + 1, p.nominal_friction_n[2] - p.min_friction_n);
  VehicleParity restored(p);
  std::string why;
  ASSERT_TRUE(restored.restore_references(saved, why)) << why;
  EXPECT_TRUE(restored.refusals().empty()) << "refused " << restored.refusals()[0].fitted;
  EXPECT_EQ(restored.reference()[6 + 2 * 1], 1.0 + p.min_damping_change);
}

TEST(VehicleParity, ARestartIsNoPassUntilTheTestsHaveDecided) {
  // References learned on the sound car, restored into a fresh check (a
  // restart) while FR's damper is worn (x0.7): until the tests' memory is
  // full again and the fault is isolated, no part reads as sound; a fault
  // memory that counted those seconds as a pass counted the fault twice.
  VehicleParityParams p = sedan_params();
  p.model.cog_height_m = 0.0;
  const VehicleParity source = learned_on_the_sound_car(p);
  RigidBody body;
  std::array<double, 4> accel{}, deflection{}, demand{};
  demand.fill(1500);
  ASSERT_TRUE(source.learned());
  EXPECT_FALSE(source.conclusive()) << "the tests started with the learning, their memory is not full yet";
  ForceBalanceReferences saved;
  ASSERT_TRUE(source.save_references(saved));
  VehicleParity restored(p);
  std::string why;
  ASSERT_TRUE(restored.restore_references(saved, why)) << why;
  body.damping_scale[1] = 0.7;
  double conclusive_from = -1, isolated_at = -1;
  for (int k = 21000; k < 41000; ++k) {
    const double t = k * kDt;
    body.sample(t, accel, deflection);
    restored.observe(accel.data(), deflection.data(), demand.data(), 0, 0, 20, false, t);
    if (k % 10 != 0) continue;
    restored.evaluate(t);
    if (isolated_at < 0 && restored.corner() >= 0) isolated_at = t;
    if (conclusive_from < 0 && restored.conclusive()) conclusive_from = t;
  }
  ASSERT_EQ(restored.corner(), 1);
  EXPECT_EQ(restored.kind(), config::DAMPING_CHANGE);
  ASSERT_GT(conclusive_from, 0);
  EXPECT_GE(conclusive_from - 21.0, p.restart_settle_s + p.memory_s - 1e-9);
  EXPECT_GE(conclusive_from, isolated_at) << "a part read as sound before the fault was named";
  std::printf("restored at 21 s: worn damper isolated at %.2f s, conclusive from %.2f s\n", isolated_at,
              conclusive_from);
}

TEST(VehicleParity, AValveNotHeardFromIsNotTestedAndRejoinsCleanly) {
  // FR's corner stops for 0.5 s (killed and restarted): no demand reaches
  // the supervisor, and the car's actuator goes to its fail-safe damping
  // after its 20 ms timeout. The balance does not test while FR's valve is
  // not known, and takes FR back without a symptom.
  VehicleParityParams p = sedan_params();
  p.model.cog_height_m = 0.0;
  ASSERT_EQ(p.valves[1].fail_safe_nspm, 2000.0);
  VehicleParity parity = learned_on_the_sound_car(p);
  RigidBody body;
  std::array<double, 4> accel{}, deflection{}, demand{};
  bool symptom = false, conclusive_in_gap = false, conclusive_after = false;
  for (int k = 21000; k < 40000; ++k) {
    const double t = k * kDt;
    const bool away = k >= 25000 && k < 25500;
    const bool fail_safe = k >= 25020 && k < 25500;  // the actuator's own timeout
    body.damping_scale[1] = fail_safe ? 2000.0 / 1500.0 : 1.0;
    demand.fill(1500);
    if (away) demand[1] = std::nan("");
    body.sample(t, accel, deflection);
    parity.observe(accel.data(), deflection.data(), demand.data(), 0, 0, 20, false, t);
    if (k % 10 != 0) continue;
    parity.evaluate(t);
    symptom = symptom || parity.fault().phase() != diagnosis::FaultPhase::kNone;
    if (k >= 25030 && k < 25500) conclusive_in_gap = conclusive_in_gap || parity.conclusive();
    if (k >= 39000) conclusive_after = conclusive_after || parity.conclusive();
  }
  EXPECT_FALSE(conclusive_in_gap) << "tested while FR's valve was not known";
  EXPECT_FALSE(symptom) << "a symptom on a sound car around FR's absence";
  EXPECT_TRUE(conclusive_after) << "never tested again after FR came back";
}

// FR's corner restarted: the car's valve takes the new corner's demands
// (4500 N s/m) 60 ms before the supervisor hears them (the vehicle matched
// the new writer first), while the balance's model of that valve still
// starts from the fail-safe damping. Returns whether anything was
// suspected, and the largest residual tested in the 0.3 s after.
struct Rejoin {
  bool symptom = false;
  double largest_heave_n = 0;
};
Rejoin rejoin_heard_late(double valve_settle_s) {
  VehicleParityParams p = sedan_params();
  p.model.cog_height_m = 0.0;
  p.valve_settle_s = valve_settle_s;
  VehicleParity parity = learned_on_the_sound_car(p);
  RigidBody body;
  std::array<double, 4> accel{}, deflection{}, demand{};
  Rejoin out;
  for (int k = 21000; k < 32000; ++k) {
    const double t = k * kDt;
    body.damping_scale[1] = k >= 25440 ? 3.0 : k >= 25020 ? 2000.0 / 1500.0 : 1.0;
    demand.fill(1500);
    if (k >= 25000) demand[1] = k < 25500 ? std::nan("") : 4500;
    body.sample(t, accel, deflection);
    parity.observe(accel.data(), deflection.data(), demand.data(), 0, 0, 20, false, t);
    if (k >= 25500 && k < 25800) out.largest_heave_n = std::max(out.largest_heave_n, std::abs(parity.residual()[0]));
    if (k % 10 != 0) continue;
    parity.evaluate(t);
    out.symptom = out.symptom || parity.fault().phase() != diagnosis::FaultPhase::kNone;
  }
  return out;
}

TEST(VehicleParity, AValveHeardAgainLateIsTestedOnlyOnceItsModelHasSettled) {
  // The tests resume valve_settle_s after FR's demands come again: by then
  // the model, the alignment and the filters have forgotten their start.
  // Tested at once instead, the first tests carried 300-700 N of a damper
  // force the model did not know (measured in real-time runs with ten
  // corner restarts: a false VEHICLE_PARITY in 6 of 11).
  const Rejoin settled = rejoin_heard_late(0.2);
  const Rejoin at_once = rejoin_heard_late(0.0);
  std::printf("heard 60 ms late: largest heave residual tested %.0f N settled, %.0f N at once\n",
              settled.largest_heave_n, at_once.largest_heave_n);
  EXPECT_FALSE(settled.symptom) << "a symptom after FR's valve was heard again";
  EXPECT_LT(settled.largest_heave_n, 0.1 * at_once.largest_heave_n);
  EXPECT_TRUE(at_once.symptom) << "the case does not show what the settling is for";
}

TEST(VehicleParity, AConfirmedFaultStaysWhileTheEquationsCannotBeTested) {
  // A worn damper at FR from the start, confirmed after the learning; then
  // 10 s held (a corner out, its sensor not the car's): the fault stays
  // confirmed and isolated (heal time 5 s), and is still there after.
  VehicleParityParams p = sedan_params();
  p.model.cog_height_m = 0.0;
  VehicleParity parity(p);
  RigidBody body;
  body.damping_scale[1] = 0.7;
  std::array<double, 4> accel{}, deflection{}, demand{};
  demand.fill(1500);
  const auto drive = [&](int from, int to, bool hold) {
    for (int k = from; k < to; ++k) {
      const double t = k * kDt;
      body.sample(t, accel, deflection);
      parity.observe(accel.data(), deflection.data(), demand.data(), 0, 0, 20, hold, t);
      if (k % 10 == 0) parity.evaluate(t);
    }
  };
  drive(0, 25000, false);
  ASSERT_TRUE(parity.fault().active());
  ASSERT_EQ(parity.corner(), 1);
  drive(25000, 35000, true);
  EXPECT_EQ(parity.fault().phase(), diagnosis::FaultPhase::kConfirmed);
  EXPECT_EQ(parity.corner(), 1);
  EXPECT_EQ(parity.kind(), config::DAMPING_CHANGE);
  drive(35000, 40000, false);
  EXPECT_TRUE(parity.fault().active());
  EXPECT_EQ(parity.corner(), 1);
}

TEST(VehicleParity, AForceNoCornerMakesIsDetectedAndUnknown) {
  // 300 N at 3 Hz on the body from outside: no corner's fault and no load.
  const auto out = run([](RigidBody& b) { b.extra_heave_n = 300; });
  EXPECT_FALSE(out.symptom_before);
  EXPECT_TRUE(out.detected);
  EXPECT_EQ(out.corner, -1) << config::FaultType_Name(out.kind);
  EXPECT_TRUE(out.unknown);
}

TEST(VehicleParity, AWeakerSpringIsFoundAtItsCorner) {
  const auto out = run([](RigidBody& b) { b.spring_scale[2] = 0.9; });
  EXPECT_EQ(out.corner, 2);
  EXPECT_EQ(out.kind, config::SPRING_STIFFNESS_CHANGE);
}

TEST(VehicleParity, MoreFrictionIsFoundAtItsCorner) {
  const auto out = run([](RigidBody& b) { b.friction_n[3] = 100; });
  EXPECT_EQ(out.corner, 3);
  EXPECT_EQ(out.kind, config::FRICTION_INCREASE);
}

TEST(VehicleParity, ADeflectionGainIsFoundAtItsCorner) {
  const auto out = run([](RigidBody& b) { b.deflection_gain[0] = 1.2; });
  EXPECT_EQ(out.corner, 0);
  EXPECT_EQ(out.kind, config::DEFLECTION_GAIN);
}

TEST(VehicleParity, ADeflectionOffsetNeedsItsStepAndIsFoundAtItsCorner) {
  // The step at 30 s is there in the raw deflection: an offset, at FR.
  const auto out = run([](RigidBody& b) { b.deflection_offset_m[1] = 0.005; });
  EXPECT_EQ(out.corner, 1);
  EXPECT_EQ(out.kind, config::DEFLECTION_OFFSET);
  EXPECT_EQ(config::DEFLECTION_OFFSET, fault_type(ParityKind::kDeflectionOffset));
}

TEST(VehicleParity, TheOffsetPatternIsTheSpringAndTheBarOfThatCorner) {
  // One metre of D at FL: its spring (20000) and the front bar (15000) on
  // FL, the bar's reaction on FR: heave 20000, pitch -1.2 * 20000, roll
  // 0.775 * (20000 + 2 * 15000).
  const auto p = sedan_params();
  Eigen::VectorXd unit = Eigen::VectorXd::Zero(4), force = Eigen::VectorXd::Zero(4);
  unit[0] = 1;
  estimation::spring_and_bar_forces(p.model, unit, force);
  EXPECT_DOUBLE_EQ(force[0], 35000);
  EXPECT_DOUBLE_EQ(force[1], -15000);
}

TEST(ComplementaryAngle, TakesTheRelativeAngleAtRestAndTheAccelerationsAbove) {
  // Body angle 0.01 sin(2 pi t) over a road turning 0.02 slowly
  // (0.01 Hz): the deflections see the body against the road, the
  // accelerometers the body itself.
  ComplementaryAngle angle(3.0, kDt);
  double worst = 0;
  for (int k = 0; k < 200000; ++k) {
    const double t = k * kDt;
    const double body = 0.01 * std::sin(2 * kPi * t) + 0.02 * std::sin(2 * kPi * 0.01 * t);
    const double accel =
        -0.01 * 4 * kPi * kPi * std::sin(2 * kPi * t) - 0.02 * 4 * kPi * kPi * 1e-4 * std::sin(2 * kPi * 0.01 * t);
    const double road = 0.02 * std::sin(2 * kPi * 0.01 * t);
    const double y = angle.step(accel, body - road);
    if (t > 100) worst = std::max(worst, std::abs(y - 0.01 * std::sin(2 * kPi * t)));
  }
  // The 1 Hz motion comes out whole; of the slow turn only its share above
  // the crossover (0.01 Hz against 1 / (2 pi 3 s): 3.5 %, 0.0007 rad).
  EXPECT_LT(worst, 0.0015);
}

TEST(HighPass, RemovesAConstantAndPassesTheBodyModes) {
  HighPass hp(0.2, 0.02);
  double last = 0, peak = 0;
  for (int k = 0; k < 5000; ++k) {
    const double t = k * 0.02;
    last = hp.step(3.0 + std::sin(2 * kPi * 2.0 * t));
    if (t > 50) peak = std::max(peak, std::abs(last));
  }
  EXPECT_GT(peak, 0.95);
  EXPECT_LT(peak, 1.1);
}

}  // namespace
}  // namespace suspension::supervisor
