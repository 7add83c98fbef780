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
#include "sim/in_process_link.h"
#include "sim/plant_builder.h"
#include "sim/run_tally.h"
#include "sim/service_link.h"
#include "supervisor/core/supervisor_core.h"

#include "suspension/report.pb.h"
#include "suspension/scenario.pb.h"
#include "suspension/vehicle_config.pb.h"

#include <atomic>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace suspension::sim {

struct SimOptions {
  // Run the passive suspension at this fixed damping (conflict sweep).
  std::optional<double> passive_damping_nspm;
  std::string trace_path;  // CSV time series of truth and sensors; empty: none
  int trace_every = 1;     // write every n-th sample
  // Called about once per simulated second, after the sample.
  std::function<void(const class Simulation&)> progress;
  std::string config_name, scenario_name;  // for the report
  // When set (SIGINT/SIGTERM), run() ends after the current sample and
  // reports what ran, marked interrupted.
  const std::atomic<bool>* stop = nullptr;
  // In-process only: what the services learned, restored from this folder
  // before the first sample, and saved to that one at the end of run()
  // (InProcessLink::restore/save; the report lists what was restored).
  std::string restore_from_dir, save_to_dir;
  // In-process only: what the services would have put on the bus goes
  // here too (suspension-sim --record); it must outlive the run.
  BusTap* bus_tap = nullptr;
};

// The plant's state became non-finite: what (corner or body, the value's
// name), when (vehicle time, sample). No report of such a run is written.
class NonFiniteState : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Simulation {
 public:
  // With the services in-process (no link given) or over a link (DDS).
  Simulation(const config::VehicleConfig& vehicle, const config::Scenario& scenario, SimOptions options = {},
             std::unique_ptr<ServiceLink> link = nullptr);
  ~Simulation();

  // Runs to the end of the scenario and reports.
  report::RunReport run();

  // One sample; false once the scenario's duration is reached.
  // Throws NonFiniteState when the plant's state is no longer finite.
  bool step();
  report::RunReport report() const;

  double time_s() const { return static_cast<double>(sample_) * dt_s_; }
  double duration_s() const { return scenario_.duration_s(); }
  // The services as the vehicle sees them (their newest states).
  const ServiceLink& services() const { return *link_; }
  const dynamics::FullCar& car() const { return car_; }
  const dynamics::DriveProfile& drive() const { return drive_; }
  // What each corner was given at the last sample, and whether it was
  // published at all (a dropped-out sample is not).
  const std::vector<corner::SensorReading>& readings() const { return readings_; }
  const std::vector<corner::ActuatorCommand>& commands() const { return commands_; }
  // The in-process services (throws std::logic_error over DDS).
  const InProcessLink& in_process() const;
  const corner::CornerCore& corner_core(int corner) const { return in_process().corner_core(corner); }
  // The vehicle's VehicleMotion for the services (held between its ticks).
  const supervisor::VehicleMotionIn& vehicle_motion() const { return motion_; }
  bool published(int corner) const { return published_[static_cast<std::size_t>(corner)]; }
  // What the in-process services restored (SimOptions::restore_from_dir).
  const std::vector<std::string>& restored() const { return restored_; }
  bool in_process_services() const { return in_process_ != nullptr; }

  // What the report is built from (run_report.h).
  const config::VehicleConfig& vehicle() const { return vehicle_; }  // as run (SimOptions applied)
  const config::Scenario& scenario() const { return scenario_; }
  const SimOptions& options() const { return options_; }
  std::uint64_t samples() const { return sample_; }
  const RunTally& tally() const { return tally_; }
  const FaultInjector& fault_injector() const { return faults_; }

 private:
  void check_finite() const;
  void sample_sensors(std::int64_t time_ns);
  void exchange(std::int64_t time_ns);
  void accumulate_metrics();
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

  std::unique_ptr<ServiceLink> link_;
  InProcessLink* in_process_ = nullptr;
  std::vector<std::string> restored_;
  std::uint64_t motion_every_;
  supervisor::VehicleMotionIn motion_;
  std::vector<corner::SensorReading> readings_;
  std::vector<CommandSlot> slots_;
  std::vector<corner::ActuatorCommand> commands_;
  std::vector<bool> published_;
  std::vector<double> last_command_s_;

  RunTally tally_;

  std::unique_ptr<std::ofstream> trace_;
};

}  // namespace suspension::sim
