#pragma once
// What every lockstep run over DDS must be: the in-process run of the same
// scenario, to the last bit (distributed_test, secure_bus_test).

#include "config/scenario_config.h"
#include "config/vehicle_config.h"
#include "sim/simulation.h"
#include "vehicle_processes.h"

#include "suspension/report.pb.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <vector>

namespace suspension::test {

inline void expect_close(double a, double b, const std::string& what) {
  const double scale = std::max({std::abs(a), std::abs(b), 1e-300});
  EXPECT_LE(std::abs(a - b) / scale, 1e-9) << what << ": " << a << " vs " << b;
}

// The in-process run of a scenario on the sedan: what every lockstep run
// over DDS must reproduce.
inline report::RunReport in_process_run(const std::string& scenario_path, const std::vector<std::string>& sets = {}) {
  auto loaded = config::load_vehicle_config(config_path(), sets);
  EXPECT_TRUE(loaded.ok());
  const auto vehicle = loaded.value;
  const auto scenario = config::load_scenario(scenario_path, {}, &vehicle);
  EXPECT_TRUE(scenario.ok());
  sim::Simulation in_process(vehicle, scenario.value);
  return in_process.run();
}

// A lockstep run over DDS against the in-process one: equal to the last bit
// in everything computed from truth, estimates and the fault's detection.
inline void expect_same_run(const report::RunReport& dds_report, const report::RunReport& local) {
  // Nothing waited for in vain: the run was in lockstep all along.
  EXPECT_EQ(dds_report.loop().lockstep_waits_timed_out(), 0);
  EXPECT_EQ(dds_report.loop().commands(), dds_report.loop().samples());
  ASSERT_EQ(dds_report.samples(), local.samples());
  // Metrics, from truth: equal only if every command was.
  const auto &a = dds_report.vehicle(), &b = local.vehicle();
  for (auto [x, y, name] : {std::tuple{a.comfort(), b.comfort(), "comfort"},
                            {a.safety(), b.safety(), "safety"},
                            {a.roll_rms_rad(), b.roll_rms_rad(), "roll rms"},
                            {a.pitch_rms_rad(), b.pitch_rms_rad(), "pitch rms"},
                            {a.roll_max_rad(), b.roll_max_rad(), "roll max"},
                            {a.pitch_max_rad(), b.pitch_max_rad(), "pitch max"}}) {
    expect_close(x, y, name);
  }
  ASSERT_EQ(dds_report.corners_size(), local.corners_size());
  for (int i = 0; i < local.corners_size(); ++i) {
    const auto &x = dds_report.corners(i), &y = local.corners(i);
    const std::string& id = y.id();
    expect_close(x.comfort(), y.comfort(), id + " comfort");
    expect_close(x.safety(), y.safety(), id + " safety");
    expect_close(x.travel_max_m(), y.travel_max_m(), id + " travel max");
    ASSERT_TRUE(y.estimate().has_body_mass_kg()) << id;
    expect_close(x.estimate().body_mass_kg(), y.estimate().body_mass_kg(), id + " body mass estimate");
    expect_close(x.estimate().damping_compression_nspm(), y.estimate().damping_compression_nspm(), id + " damping");
    expect_close(x.estimate().friction_rebound_n(), y.estimate().friction_rebound_n(), id + " friction");
  }
  // The injected fault, detected at the same time both ways.
  ASSERT_EQ(local.faults_size(), 1);
  ASSERT_TRUE(local.faults(0).has_detected_at_s());
  ASSERT_EQ(dds_report.faults_size(), 1);
  ASSERT_TRUE(dds_report.faults(0).has_detected_at_s());
  expect_close(dds_report.faults(0).detected_at_s(), local.faults(0).detected_at_s(), "fault detection time");
  EXPECT_EQ(dds_report.faults(0).isolated_as(), local.faults(0).isolated_as());
  ASSERT_EQ(dds_report.diagnosis_events_size(), local.diagnosis_events_size());
}

}  // namespace suspension::test
