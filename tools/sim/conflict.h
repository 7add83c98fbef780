#pragma once
// The passive conflict curve (docs/equations.md section 3, paper Fig. 3): the
// same scenario driven with the passive damping fixed at points across the
// damper's range, giving comfort against safety. A controller is judged
// against this curve at equal safety, never against one passive setting.

#include "suspension/report.pb.h"
#include "suspension/scenario.pb.h"
#include "suspension/vehicle_config.pb.h"

#include <algorithm>
#include <vector>

namespace suspension::sim {

struct ConflictOptions {
  int points = 14;  // log-spaced over [damping_min, damping_max]
  int threads = 0;  // 0: one per core
};

// Damping settings of the sweep.
std::vector<double> conflict_damping_points(const config::VehicleConfig& vehicle, int points);

// Runs the sweep; the result carries passive_curve[] sorted by damping.
report::RunReport passive_conflict_curve(const config::VehicleConfig& vehicle, const config::Scenario& scenario,
                                         const ConflictOptions& options = {});

// A point judged against the passive curve (piecewise linear between the
// sweep's points). "Passive comfort at equal safety" is the best comfort
// any passive setting on the curve reaches with a safety no worse than the
// point's: the conservative reading (the soft branch of the curve, where
// comfort is worse at the same safety, never flatters the controller).
struct PassiveComparison {
  double passive_comfort_at_safety = 0;
  double passive_safety_at_comfort = 0;
  double comfort_improvement = 0;     // 1 - comfort / passive_comfort_at_safety
  double safety_improvement = 0;      // 1 - safety / passive_safety_at_comfort
  bool safety_beyond_curve = false;   // no passive setting is this safe
  bool comfort_beyond_curve = false;  // no passive setting is this comfortable
  bool less_safe_than_every_setting = false;
  // Below the curve: worse than what passive reaches at the other figure.
  bool safety_below_curve() const { return safety_improvement < 0; }
  bool comfort_below_curve() const { return comfort_improvement < 0; }
  // The ranking measure: the smaller reading (RunReport.gain_over_passive_curve).
  double gain() const { return std::min(comfort_improvement, safety_improvement); }
};
PassiveComparison compare_with_passive(const std::vector<report::PassivePoint>& curve, double comfort, double safety);

// The passive sweep and the configured controller on the same road: the
// report of the controlled run with passive_curve[], controlled and the
// improvements filled in.
report::RunReport controlled_conflict(const config::VehicleConfig& vehicle, const config::Scenario& scenario,
                                      const ConflictOptions& options = {});
// The same against a passive curve measured before (another vehicle
// variant on the same road: Table 3 compares every actuator with one
// passive car).
report::RunReport controlled_against(const config::VehicleConfig& vehicle, const config::Scenario& scenario,
                                     const std::vector<report::PassivePoint>& passive_curve);

}  // namespace suspension::sim
