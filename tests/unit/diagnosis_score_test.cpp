// The simulator's scoring of the diagnosis against the injected faults
// (sim/diagnosis_score.h, sim/fault_ledger.h): typed fault kinds, what
// explains what, each confirmation counted once, the phase at the end.

#include "sim/diagnosis_score.h"
#include "sim/fault_ledger.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace suspension::sim {
namespace {

config::VehicleConfig four_corners() {
  config::VehicleConfig vehicle;
  for (const char* id : {"FL", "FR", "RL", "RR"}) vehicle.add_corner()->set_id(id);
  return vehicle;
}

FaultTruth injected(config::FaultType type, int corner, const std::string& id, double at_s) {
  FaultTruth f;
  f.type = type;
  f.corner = corner;
  f.corner_id = id;
  f.injected_at_s = at_s;
  f.magnitude = 1;
  return f;
}

TEST(DiagnosisScore, WhatExplainsWhat) {
  // A signature or a signal check isolates; the parity and the vehicle's
  // redundancy checks only detect.
  EXPECT_TRUE(isolates(config::DAMPING_CHANGE));
  EXPECT_TRUE(isolates(config::SIGNAL_RANGE));
  EXPECT_FALSE(isolates(config::PARITY_RESIDUAL));
  EXPECT_FALSE(isolates(config::VEHICLE_PARITY));
  EXPECT_FALSE(isolates(config::ACCEL_CONSISTENCY));
  EXPECT_FALSE(isolates(config::SAMPLE_GAP));
  // The accelerometer redundancy explains a body accelerometer's fault, not
  // a damper's; the force balance its own kinds, not a sensor's.
  EXPECT_TRUE(vehicle_level_detection(config::ACCEL_CONSISTENCY, config::BODY_ACCEL_GAIN));
  EXPECT_FALSE(vehicle_level_detection(config::ACCEL_CONSISTENCY, config::DAMPING_CHANGE));
  EXPECT_TRUE(vehicle_level_detection(config::VEHICLE_PARITY, config::SPRING_STIFFNESS_CHANGE));
  EXPECT_TRUE(vehicle_level_detection(config::UNKNOWN_FAULT, config::DAMPING_CHANGE));
  EXPECT_FALSE(vehicle_level_detection(config::VEHICLE_PARITY, config::BODY_ACCEL_OFFSET));
  EXPECT_FALSE(is_fault(config::BODY_MASS_CHANGE));
  EXPECT_TRUE(is_fault(config::FRICTION_INCREASE));
}

TEST(DiagnosisScore, DetectedIsolatedAndFalseAlarmsAgainstWhatWasInjected) {
  const auto vehicle = four_corners();
  FaultLedger ledger(4);
  ledger.record(-1, config::VEHICLE_PARITY, 6.0);  // the force balance, before it knows the corner
  ledger.record(3, config::VEHICLE_PARITY, 6.0);   // the same verdict, now at RR: counted once
  ledger.record(3, config::DAMPING_CHANGE, 6.04);
  ledger.record(3, config::DAMPING_CHANGE, 6.04);  // the supervisor's copy of RR's report
  ledger.record(1, config::SPRING_STIFFNESS_CHANGE, 25.0);
  ledger.record(-1, config::ACCEL_CONSISTENCY, 30.0);
  const std::vector<FaultTruth> faults = {injected(config::DAMPING_CHANGE, 3, "RR", 0.0),
                                          injected(config::BODY_MASS_CHANGE, 1, "FR", 20.0)};
  std::vector<supervisor::VehicleFault> newest(1);
  newest[0].corner = 3;
  newest[0].fault.type = config::DAMPING_CHANGE;
  newest[0].fault.phase = diagnosis::FaultPhase::kLatched;

  report::RunReport r;
  score_diagnosis(faults, ledger, newest, vehicle, r);

  ASSERT_EQ(r.faults_size(), 2);
  const auto& damper = r.faults(0);
  EXPECT_EQ(damper.corner(), "RR");
  EXPECT_EQ(damper.type(), "DAMPING_CHANGE");
  EXPECT_DOUBLE_EQ(damper.detected_at_s(), 6.0);
  EXPECT_EQ(damper.detected_as(), "VEHICLE_PARITY");
  EXPECT_EQ(damper.isolated_as(), "DAMPING_CHANGE");
  EXPECT_DOUBLE_EQ(damper.isolated_at_s(), 6.04);
  EXPECT_EQ(damper.final_state(), "LATCHED");
  EXPECT_FALSE(damper.has_removed_at_s());
  // The load's corner said SPRING_STIFFNESS_CHANGE: shown beside the load,
  // and a false alarm, since a load is no fault. No phase lists it: healed.
  const auto& load = r.faults(1);
  EXPECT_EQ(load.detected_as(), "SPRING_STIFFNESS_CHANGE");
  EXPECT_EQ(load.final_state(), "HEALED");

  ASSERT_EQ(r.diagnosis_events_size(), 4);
  EXPECT_EQ(r.diagnosis_events(0).corner(), "RR");
  EXPECT_EQ(r.diagnosis_events(0).type(), "VEHICLE_PARITY");
  EXPECT_EQ(r.diagnosis_events(3).corner(), "vehicle");
  ASSERT_EQ(r.false_alarms_size(), 2);
  EXPECT_EQ(r.false_alarms(0).corner(), "FR");
  EXPECT_EQ(r.false_alarms(0).type(), "SPRING_STIFFNESS_CHANGE");
  // No accelerometer fault was injected: the vehicle's redundancy check
  // explains nothing here.
  EXPECT_EQ(r.false_alarms(1).corner(), "vehicle");
  EXPECT_EQ(r.false_alarms(1).type(), "ACCEL_CONSISTENCY");
}

TEST(DiagnosisScore, ConfirmationsBeforeAFaultDoNotDetectIt) {
  const auto vehicle = four_corners();
  FaultLedger ledger(4);
  ledger.record(0, config::FRICTION_INCREASE, 4.0);
  report::RunReport r;
  score_diagnosis({injected(config::FRICTION_INCREASE, 0, "FL", 10.0)}, ledger, {}, vehicle, r);
  ASSERT_EQ(r.faults_size(), 1);
  EXPECT_FALSE(r.faults(0).has_detected_at_s());
  EXPECT_FALSE(r.faults(0).has_final_state());
  ASSERT_EQ(r.false_alarms_size(), 1);
  EXPECT_EQ(r.false_alarms(0).type(), "FRICTION_INCREASE");
}

}  // namespace
}  // namespace suspension::sim
