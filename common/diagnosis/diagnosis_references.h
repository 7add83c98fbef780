#pragma once
// What a corner's diagnosis learned of the fault-free state, so that a
// restarted corner tests at full sensitivity at once instead of learning
// again for diagnosis.learn_period_s from whatever the car does then (a
// fault present at the restart would become the reference). Kept with the
// estimator's snapshot (services/corner/snapshot).

#include "estimation/parameter_estimator.h"

#include <cstdint>

namespace suspension::diagnosis {

struct DiagnosisReferences {
  // What they were learned with: restored only if these match the running
  // configuration (a load is the diagnosis' own business: it learns again
  // when the static mass moves).
  double spring_stiffness_npm = 0;
  double nominal_damping_nspm = 0;
  double sample_period_s = 0;
  double body_mass_kg = 0;  // the load they belong to
  // The parity residual's evaluation (residual_evaluator.h): the mean and
  // spread of its mean and variance statistics, and the excitation level.
  double residual_mean = 0;
  double residual_mean_spread = 0;
  double residual_variance = 0;
  double residual_variance_spread = 0;
  double excitation_mps = 0;
  // The body accelerometer's long-run mean and its spread.
  double accel_mean_mps2 = 0;
  double accel_mean_spread_mps2 = 0;
  // The signature (Table 4): its estimator, how many updates it has seen,
  // and, once set, its fault-free reference.
  estimation::ParameterEstimatorState signature_estimator;
  std::uint64_t signature_updates = 0;
  bool signature_reference_set = false;
  double reference_spring_stiffness_npm = 0;
  double reference_damping_compression_nspm = 0;
  double reference_damping_rebound_nspm = 0;
  double reference_friction_compression_n = 0;
  double reference_friction_rebound_n = 0;
  std::uint32_t relearns = 0;

  bool operator==(const DiagnosisReferences&) const = default;
};

}  // namespace suspension::diagnosis
