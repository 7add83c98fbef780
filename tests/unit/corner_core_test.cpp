// The corner's core and its diagnosis, directly, without DDS or the
// simulator: which samples the core takes, when it commands fail-safe, what
// the supervisor's demand does to the command and what the corner says when
// the supervisor is gone (services/corner/core); what the diagnosis confirms
// from bad signals, what it learns, and what a saved reference restores
// (common/diagnosis/corner_diagnosis.h).

#include "corner/core/corner_core.h"
#include "config/vehicle_config.h"
#include "diagnosis/corner_diagnosis.h"
#include "dynamics/vehicle_params.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace suspension {
namespace {

using corner::ActuatorMode;
using corner::CornerCore;
using corner::SensorReading;
using corner::SupervisorDemand;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

config::VehicleConfig sedan(const std::vector<std::string>& overrides = {}) {
  auto loaded = config::load_vehicle_config(std::string(SUSPENSION_DEPLOY_DIR) + "/config/sedan.pb.txt", overrides);
  EXPECT_TRUE(loaded.ok()) << config::to_string(loaded.errors);
  return loaded.value;
}

// A corner on a road: the body at its own mode (about 1.3 Hz) with
// broadband road content on top, about 0.4 m/s^2 RMS; the deflection
// following it through the linearised (4.1) (D + T Ddot = K zB'',
// K = mB/cB, T = dB/cB); plus the sensors' white noise. So the signals are
// consistent with the parity equation (6.3), nothing looks stuck, and the
// deflection's slow mean stays put (no load settling).
struct CornerSignals {
  double mass_kg, spring_npm, damping_nspm, dt_s = 1e-3;
  std::mt19937 rng{11};
  std::normal_distribution<double> unit{0.0, 1.0};
  double phase = 0, broadband = 0, accel = 0, deflection = 0;
  double accel_noise = 0.02, deflection_noise = 2e-4;  // the sedan's sensors
  std::uint64_t sequence = 0;

  SensorReading next() {
    phase += 2 * std::numbers::pi * 1.3 * dt_s + 0.002 * unit(rng);
    broadband = 0.9 * broadband + 0.09 * unit(rng);  // about 0.2 m/s^2 RMS
    accel = 0.35 * std::sin(phase) + broadband;
    const int sub = 10;
    for (int k = 0; k < sub; ++k) {
      deflection += (mass_kg * accel - spring_npm * deflection) / damping_nspm * dt_s / sub;
    }
    ++sequence;
    SensorReading r;
    r.sequence_number = sequence;
    r.sample_time_ns = static_cast<std::int64_t>(sequence) * 1'000'000;
    r.body_accel_mps2 = accel + accel_noise * unit(rng);
    r.deflection_m = deflection + deflection_noise * unit(rng);
    r.validity = corner::kBodyAccelValid | corner::kDeflectionValid;
    return r;
  }
};

CornerSignals signals_of(const config::VehicleConfig& vehicle, int corner_index = 0) {
  const double mass = dynamics::corner_sprung_masses_kg(vehicle)[static_cast<std::size_t>(corner_index)];
  return CornerSignals{mass, vehicle.corner(corner_index).spring_stiffness_npm(),
                       vehicle.controller().passive_damping_nspm()};
}

SupervisorDemand no_demand() {
  return {};
}

SupervisorDemand demand(double damping_nspm, bool fail_safe = false) {
  SupervisorDemand d;
  d.valid = true;
  d.damping_demand_nspm = damping_nspm;
  d.fail_safe = fail_safe;
  return d;
}

bool has_active(const diagnosis::CornerFaultReport& report, config::FaultType type) {
  return std::any_of(report.faults.begin(), report.faults.end(), [&](const diagnosis::FaultEntry& e) {
    return e.type == type &&
           (e.phase == diagnosis::FaultPhase::kConfirmed || e.phase == diagnosis::FaultPhase::kLatched);
  });
}

// ---------------------------------------------------------------------------
// CornerCore

TEST(CornerCore, RefusesRepeatedAndOldSamplesAndKeepsTheCommandOfTheNewest) {
  const auto vehicle = sedan();
  CornerCore core(vehicle, 0);
  auto signals = signals_of(vehicle);
  SensorReading tenth;
  for (int k = 0; k < 10; ++k) {
    tenth = signals.next();
    core.step(tenth, no_demand());
  }
  SensorReading fifth = tenth;
  fifth.sequence_number = 5;
  fifth.sample_time_ns = 5'000'000;
  const auto repeated = core.step(tenth, no_demand());
  const auto old = core.step(fifth, no_demand());
  EXPECT_EQ(core.rejected_samples(), 2U);
  EXPECT_EQ(core.state().rejected_samples, 2U);
  EXPECT_EQ(repeated.answers_sequence, 10U);
  EXPECT_EQ(old.answers_sequence, 10U);
  EXPECT_EQ(core.state().sequence, 10U);  // the refused ones changed nothing
  const auto next = core.step(signals.next(), no_demand());
  EXPECT_EQ(next.answers_sequence, 11U);
  EXPECT_EQ(core.rejected_samples(), 2U);
}

TEST(CornerCore, InvalidOrNonFiniteSignalsCommandFailSafeDampingUntilTheyAreValidAgain) {
  const auto vehicle = sedan();
  CornerCore core(vehicle, 0);
  auto signals = signals_of(vehicle);
  for (int k = 0; k < 500; ++k) core.step(signals.next(), no_demand());
  const double fail_safe = vehicle.corner(0).damper_actuator().fail_safe_damping_nspm();
  ASSERT_NE(core.state().mode, ActuatorMode::kFailSafe);
  ASSERT_NE(core.fault_report().health, diagnosis::Health::kFailSafe);

  auto flagged = signals.next();
  flagged.validity = corner::kBodyAccelValid;  // the deflection flagged invalid
  const auto first = core.step(flagged, no_demand());
  EXPECT_EQ(first.mode, ActuatorMode::kFailSafe);
  EXPECT_DOUBLE_EQ(first.damping_demand_nspm, fail_safe);
  EXPECT_TRUE(core.faults_changed());  // the corner's health verdict changed
  EXPECT_EQ(core.fault_report().health, diagnosis::Health::kFailSafe);

  auto non_finite = signals.next();
  non_finite.body_accel_mps2 = kNaN;  // flagged valid, but NaN
  EXPECT_EQ(core.step(non_finite, no_demand()).mode, ActuatorMode::kFailSafe);
  EXPECT_EQ(core.invalid_samples(), 2U);
  EXPECT_EQ(core.state().invalid_samples, 2U);

  const auto valid = core.step(signals.next(), no_demand());
  EXPECT_NE(valid.mode, ActuatorMode::kFailSafe);
  EXPECT_TRUE(std::isfinite(valid.damping_demand_nspm));
  EXPECT_TRUE(core.faults_changed());
  EXPECT_EQ(core.invalid_samples(), 2U);
}

TEST(CornerCore, TheSupervisorsDampingIsAFloorAndItsFailSafeOverridesTheLaw) {
  const auto vehicle = sedan({"controller.kind=PASSIVE"});
  CornerCore core(vehicle, 0);
  auto signals = signals_of(vehicle);
  const double passive = vehicle.controller().passive_damping_nspm();
  const double fail_safe = vehicle.corner(0).damper_actuator().fail_safe_damping_nspm();
  const double max = vehicle.corner(0).damper_actuator().damping_max_nspm();
  for (int k = 0; k < 200; ++k) core.step(signals.next(), no_demand());

  EXPECT_DOUBLE_EQ(core.step(signals.next(), no_demand()).damping_demand_nspm, passive);
  // Above the law's setting the supervisor's damping wins ...
  EXPECT_DOUBLE_EQ(core.step(signals.next(), demand(passive + 1500)).damping_demand_nspm, passive + 1500);
  // ... below it, it changes nothing (a floor) ...
  EXPECT_DOUBLE_EQ(core.step(signals.next(), demand(passive - 1000)).damping_demand_nspm, passive);
  // ... and beyond the valve's range the valve's limit is commanded.
  EXPECT_DOUBLE_EQ(core.step(signals.next(), demand(10 * max)).damping_demand_nspm, max);

  const auto ordered = core.step(signals.next(), demand(kNaN, /*fail_safe=*/true));
  EXPECT_EQ(ordered.mode, ActuatorMode::kFailSafe);
  EXPECT_DOUBLE_EQ(ordered.damping_demand_nspm, fail_safe);
  // An order is not the corner's own verdict: its health stays as it was
  // (it would otherwise feed back through the supervisor).
  EXPECT_NE(core.fault_report().health, diagnosis::Health::kFailSafe);
  EXPECT_EQ(core.state().mode, ActuatorMode::kFailSafe);
}

TEST(CornerCore, WithoutTheSupervisorItRunsOnItsOwnFeedbackAndSaysSo) {
  const auto vehicle = sedan();  // ADAPTIVE_LQ
  CornerCore core(vehicle, 0);
  auto signals = signals_of(vehicle);
  const auto& actuator = vehicle.corner(0).damper_actuator();
  double lowest = actuator.damping_max_nspm(), highest = actuator.damping_min_nspm();
  for (int k = 0; k < 3000; ++k) {
    const auto command = core.step(signals.next(), no_demand());
    ASSERT_EQ(command.mode, ActuatorMode::kNormal) << "sample " << k;
    lowest = std::min(lowest, command.damping_demand_nspm);
    highest = std::max(highest, command.damping_demand_nspm);
  }
  EXPECT_TRUE(core.supervisor_lost());
  EXPECT_TRUE(core.state().supervisor_lost);
  // Its own law moves the valve within the actuator's range.
  EXPECT_GE(lowest, actuator.damping_min_nspm());
  EXPECT_LE(highest, actuator.damping_max_nspm());
  EXPECT_GT(highest - lowest, 100.0);

  SupervisorDemand back = demand(kNaN);
  back.force_demand_n = 0;
  core.step(signals.next(), back);
  EXPECT_FALSE(core.supervisor_lost());
  EXPECT_FALSE(core.state().supervisor_lost);
}

TEST(CornerCore, AStuckDeflectionSensorIsConfirmedStoredAndFailsTheCornerSafe) {
  const auto vehicle = sedan();
  CornerCore core(vehicle, 0);
  auto signals = signals_of(vehicle);
  for (int k = 0; k < 2000; ++k) core.step(signals.next(), demand(kNaN));
  ASSERT_FALSE(has_active(core.fault_report(), config::SENSOR_STUCK));
  const std::uint64_t counter_before = core.fault_counter();

  double stuck_at = 0;
  int samples = 0;
  bool failed_safe = false;
  for (; samples < 3000 && !failed_safe; ++samples) {
    auto reading = signals.next();
    if (samples == 0) stuck_at = reading.deflection_m;
    reading.deflection_m = stuck_at;  // the body moves on, the sensor does not
    failed_safe = core.step(reading, demand(kNaN)).mode == ActuatorMode::kFailSafe;
  }
  ASSERT_TRUE(failed_safe) << "no fail-safe within 3 s of a stuck deflection sensor";
  EXPECT_TRUE(has_active(core.fault_report(), config::SENSOR_STUCK));
  EXPECT_EQ(core.fault_report().health, diagnosis::Health::kFailSafe);
  EXPECT_GT(core.fault_counter(), counter_before);
  // Not before it has repeated for diagnosis.stuck_samples (the sensor's
  // noise dithers its steps, so no witness is needed), and well within the
  // 3 s allowed.
  EXPECT_GE(samples, static_cast<int>(vehicle.diagnosis().stuck_samples()));
  EXPECT_LT(samples, 500);
  // In the fault memory, with its code.
  const auto& memory = core.fault_report().memory;
  EXPECT_TRUE(std::any_of(memory.begin(), memory.end(),
                          [](const diagnosis::DtcRecord& r) { return r.type == config::SENSOR_STUCK; }));
}

// ---------------------------------------------------------------------------
// CornerDiagnosis

diagnosis::CornerDiagnosis diagnosis_of(const config::VehicleConfig& vehicle, int corner_index = 0) {
  const double mass = dynamics::corner_sprung_masses_kg(vehicle)[static_cast<std::size_t>(corner_index)];
  return diagnosis::CornerDiagnosis(diagnosis::corner_diagnosis_params(vehicle, corner_index, mass));
}

diagnosis::DiagnosisInputs inputs(const SensorReading& r, double damping_nspm) {
  diagnosis::DiagnosisInputs in;
  in.deflection_m = r.deflection_m;
  in.body_accel_mps2 = r.body_accel_mps2;
  in.damping_nspm = damping_nspm;
  return in;
}

double seconds(const SensorReading& r) {
  return static_cast<double>(r.sample_time_ns) * 1e-9;
}

TEST(CornerDiagnosis, ANonFiniteSignalIsConfirmedAndAsksForFailSafe) {
  const auto vehicle = sedan();
  auto diagnosis = diagnosis_of(vehicle);
  auto signals = signals_of(vehicle);
  for (int k = 0; k < 200; ++k) diagnosis.update(inputs(signals.next(), signals.damping_nspm), k * 1e-3);
  ASSERT_FALSE(diagnosis.fail_safe());
  bool changed = false;
  for (int k = 0; k < 200 && !diagnosis.fault(config::SIGNAL_NAN).active(); ++k) {
    auto r = signals.next();
    r.body_accel_mps2 = kNaN;
    changed |= diagnosis.update(inputs(r, signals.damping_nspm), seconds(r));
  }
  EXPECT_TRUE(changed);
  EXPECT_TRUE(diagnosis.fault(config::SIGNAL_NAN).active());
  EXPECT_TRUE(diagnosis.fail_safe());
}

TEST(CornerDiagnosis, MissingSamplesAreASampleGap) {
  const auto vehicle = sedan();
  auto diagnosis = diagnosis_of(vehicle);
  auto signals = signals_of(vehicle);
  for (int k = 0; k < 200; ++k) diagnosis.update(inputs(signals.next(), signals.damping_nspm), k * 1e-3);
  ASSERT_EQ(diagnosis.fault(config::SAMPLE_GAP).phase(), diagnosis::FaultPhase::kNone);
  for (int k = 0; k < 500; ++k) {
    signals.next();  // lost on the way
    const auto r = signals.next();
    auto in = inputs(r, signals.damping_nspm);
    in.sample_gap = true;  // every sample that arrives follows a gap
    diagnosis.update(in, seconds(r));
  }
  EXPECT_NE(diagnosis.fault(config::SAMPLE_GAP).phase(), diagnosis::FaultPhase::kNone);
}

TEST(CornerDiagnosis, LearnsQuietlyThenAnAccelerometerOffsetBreaksTheParityAtOnce) {
  const auto vehicle = sedan({"diagnosis.learn_period_s=8"});
  auto diagnosis = diagnosis_of(vehicle);
  auto signals = signals_of(vehicle);
  int learned_at = -1;
  for (int k = 0; k < 12000; ++k) {
    diagnosis.update(inputs(signals.next(), signals.damping_nspm), (k + 1) * 1e-3);
    if (learned_at < 0 && diagnosis.evaluator().learned()) learned_at = k;
  }
  // The parity evaluation has learned (the signature's reference takes
  // ten of its estimator's memories more).
  ASSERT_TRUE(diagnosis.evaluator().learned());
  EXPECT_GE(learned_at, 7900);  // not before its learning period
  for (const auto& f : diagnosis.faults()) {
    EXPECT_EQ(f.phase(), diagnosis::FaultPhase::kNone) << config::FaultType_Name(f.type()) << " on a healthy corner";
  }
  // 3 % of the accelerometer's full scale (the paper's Fig. 13).
  const double offset = 0.03 * vehicle.corner(0).sensors().body_accel().full_scale_mps2();
  int detected_after = -1;
  for (int k = 0; k < 1000 && detected_after < 0; ++k) {
    auto r = signals.next();
    r.body_accel_mps2 += offset;
    diagnosis.update(inputs(r, signals.damping_nspm), seconds(r));
    if (diagnosis.fault(config::PARITY_RESIDUAL).phase() != diagnosis::FaultPhase::kNone) detected_after = k;
  }
  EXPECT_GE(detected_after, 0) << "an offset of " << offset << " m/s^2 not detected within 1 s";
  EXPECT_LT(detected_after, 100);
}

TEST(CornerDiagnosis, SavedReferencesGiveFullSensitivityAfterARestartAndOnlyOnTheSameCorner) {
  const auto vehicle = sedan({"diagnosis.learn_period_s=8"});
  auto first = diagnosis_of(vehicle);
  auto signals = signals_of(vehicle);
  EXPECT_FALSE(first.save_references());  // nothing learned yet
  for (int k = 0; k < 9000; ++k) first.update(inputs(signals.next(), signals.damping_nspm), (k + 1) * 1e-3);
  const auto saved_references = first.save_references();
  ASSERT_TRUE(saved_references);
  const auto& saved = *saved_references;

  auto restarted = diagnosis_of(vehicle);
  auto fresh = diagnosis_of(vehicle);  // the same restart without references
  std::string why;
  ASSERT_TRUE(restarted.restore_references(saved, why)) << why;
  for (int k = 0; k < 1000; ++k) {
    const auto r = signals.next();
    restarted.update(inputs(r, signals.damping_nspm), seconds(r));
    fresh.update(inputs(r, signals.damping_nspm), seconds(r));
  }
  EXPECT_TRUE(restarted.evaluator().learned()) << "still learning 1 s after a restart with references";
  EXPECT_FALSE(fresh.evaluator().learned());

  auto other_corner = diagnosis_of(vehicle, 3);
  why.clear();
  EXPECT_FALSE(other_corner.restore_references(saved, why));
  EXPECT_FALSE(why.empty());
  EXPECT_FALSE(other_corner.evaluator().learned());
}

}  // namespace
}  // namespace suspension
