#pragma once
// The run's report (report.proto RunReport) from a simulation as it stands:
// the settings it ran with, the ride metrics, each corner's estimates
// beside truth and its commands, the vehicle-level estimates, and the
// diagnosis scored against the injected faults (diagnosis_score.h).

#include "suspension/report.pb.h"

namespace suspension::sim {

class Simulation;

report::RunReport build_run_report(const Simulation& simulation);

}  // namespace suspension::sim
