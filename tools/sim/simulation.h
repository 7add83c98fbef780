#pragma once
// The in-process closed loop: the full-car plant with its road, drive and
// sensors, one corner core per corner and the supervisor core, stepped at
// the sample rate; metrics from truth. The same cores run as DDS services.

#include "corner/core/corner_core.h"
#include "dynamics/drive_profile.h"
#include "dynamics/full_car.h"
#include "dynamics/ride_metrics.h"
#include "sim/command_stats.h"
#include "sim/fault_injector.h"
#include "sim/plant_builder.h"
#include "supervisor/core/supervisor_core.h"

#include "suspension/report.pb.h"
#include "suspension/scenario.pb.h"
#include "suspension/vehicle_config.pb.h"

#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace suspension::sim {

struct SimOptions {
  // Run the passive suspension at this fixed damping (conflict sweep).
  std::optional<double> passive_damping_nspm;
  std::string trace_path;  // CSV time series of truth and sensors; empty: none
  int trace_every = 1;     // write every n-th sample
  // Called about once per simulated second with (time, duration).
  std::function<void(double, double)> progress;
  std::string config_name, scenario_name;  // for the report
};

class Simulation {
 public:
  Simulation(const config::VehicleConfig& vehicle, const config::Scenario& scenario, SimOptions options = {});
  ~Simulation();

  // Runs to the end of the scenario and reports.
  report::RunReport run();

  // One sample; false once the scenario's duration is reached.
  bool step();
  report::RunReport report() const;

  double time_s() const { return static_cast<double>(sample_) * dt_s_; }
  const dynamics::FullCar& car() const { return car_; }
  const dynamics::DriveProfile& drive() const { return drive_; }
  // What each corner was given at the last sample, and whether it was
  // published at all (a dropped-out sample is not).
  const std::vector<corner::SensorReading>& readings() const { return readings_; }
  const std::vector<corner::ActuatorCommand>& commands() const { return commands_; }
  const corner::CornerCore& corner_core(int corner) const { return corners_[static_cast<std::size_t>(corner)]; }
  bool published(int corner) const { return published_[static_cast<std::size_t>(corner)]; }

 private:
  void sample_sensors(std::int64_t time_ns);
  void run_cores(std::int64_t time_ns);
  void accumulate_metrics();
  void watch_diagnosis();
  void fill_diagnosis(report::RunReport& r) const;
  void write_trace_header();
  void write_trace_row();

  config::VehicleConfig vehicle_;
  config::Scenario scenario_;
  SimOptions options_;
  double dt_s_;
  std::int64_t period_ns_;
  std::uint64_t total_samples_;
  std::uint64_t warmup_samples_;
  std::uint64_t sample_ = 0;

  dynamics::FullCar car_;
  ScenarioRoad road_;
  dynamics::DriveProfile drive_;
  std::vector<dynamics::Track> tracks_;
  std::vector<CornerSensors> sensors_;
  FaultInjector faults_;

  std::vector<corner::CornerCore> corners_;
  supervisor::SupervisorCore supervisor_;
  std::uint64_t supervisor_every_;
  std::vector<corner::SupervisorDemand> demands_;
  std::vector<corner::SensorReading> readings_;
  std::vector<corner::ActuatorCommand> commands_;
  std::vector<bool> published_;
  std::vector<double> last_command_s_;
  std::vector<double> vehicle_accel_, vehicle_deflection_;  // every corner's sample, for the supervisor

  std::vector<dynamics::CornerMetrics> corner_metrics_;
  std::vector<CommandStats> command_stats_;
  // Every confirmation of a fault by the corners' diagnosis: (corner, type, time).
  struct Confirmation {
    int corner;
    config::FaultType type;
    double at_s;
  };
  std::vector<Confirmation> confirmations_;
  std::vector<std::vector<std::uint32_t>> seen_confirmations_;
  dynamics::VehicleMetrics vehicle_metrics_;
  double wall_time_s_ = 0;

  std::unique_ptr<std::ofstream> trace_;
};

}  // namespace suspension::sim
