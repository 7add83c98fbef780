#pragma once
// The passive conflict curve (REFERENCE.md section 3, paper Fig. 3): the
// same scenario driven with the passive damping fixed at points across the
// damper's range, giving comfort against safety. A controller is judged
// against this curve at equal safety, never against one passive setting.

#include "suspension/report.pb.h"
#include "suspension/scenario.pb.h"
#include "suspension/vehicle_config.pb.h"

#include <vector>

namespace suspension::sim {

struct ConflictOptions {
  int points = 14;   // log-spaced over [damping_min, damping_max]
  int threads = 0;   // 0: one per core
};

// Damping settings of the sweep.
std::vector<double> conflict_damping_points(const config::VehicleConfig& vehicle, int points);

// Runs the sweep; the result carries passive_curve[] sorted by damping.
report::RunReport passive_conflict_curve(const config::VehicleConfig& vehicle, const config::Scenario& scenario,
                                         const ConflictOptions& options = {});

}  // namespace suspension::sim
