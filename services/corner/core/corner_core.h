#pragma once
// One corner's pipeline (docs/architecture.md): sample order -> diagnosis
// (signal checks, parity, signatures, fault states: common/diagnosis) ->
// estimator (common/estimation; it waits while a fault is suspected or the
// damping moves) -> controller (common/control: the configured feedback
// law merged with the supervisor's demand, realised with the corner's
// actuators). Fail-safe damping when the corner's signals are invalid, a
// sensor fault is confirmed or the supervisor says so (rule 4); repeated
// and old samples are refused and counted (rule 3).

#include "control/corner_controller.h"
#include "diagnosis/corner_diagnosis.h"
#include "diagnosis/fault_memory.h"
#include "diagnosis/fault_report.h"
#include "dynamics/current_map.h"
#include "estimation/corner_estimator.h"
#include "interfaces/corner_io.h"

#include "suspension/vehicle_config.pb.h"

#include <cstdint>
#include <optional>
#include <string>

namespace suspension::corner {

// What a corner has learned: its estimator's state and, once learned, its
// diagnosis' references (services/corner/snapshot keeps it in a file).
struct CornerSnapshot {
  estimation::CornerEstimatorSnapshot estimator;
  std::optional<diagnosis::DiagnosisReferences> diagnosis;

  bool operator==(const CornerSnapshot&) const = default;
};

struct CornerCoreParams {
  double passive_damping_nspm = 1500;
  double fail_safe_damping_nspm = 2000;
  double damping_min_nspm = 100;
  double damping_max_nspm = 5000;
  bool active_fitted = false;
};

class CornerCore {
 public:
  // Parameters of corner `corner_index` of a validated configuration.
  CornerCore(const config::VehicleConfig& vehicle, int corner_index);

  // One sample. Vehicle speed gates the estimator (NaN: unknown).
  ActuatorCommand step(const SensorReading& reading, const SupervisorDemand& demand,
                       const VehicleContext& vehicle = {});

  const estimation::CornerEstimator& estimator() const { return estimator_; }
  // What the estimator and the diagnosis have learned, to survive a
  // restart (the node saves it; a snapshot that does not fit is refused
  // with the reason). The estimator and the diagnosis' references are
  // restored each on its own: one that does not fit leaves the other.
  CornerSnapshot snapshot(double t_s) const { return {estimator_.snapshot(t_s), diagnosis_.save_references()}; }
  bool restore_estimator(const CornerSnapshot& snapshot, std::string& why) {
    return estimator_.restore(snapshot.estimator, why);
  }
  bool restore_diagnosis(const CornerSnapshot& snapshot, std::string& why) {
    if (!snapshot.diagnosis) {
      why = "the snapshot has no diagnosis references (saved before the diagnosis had learned)";
      return false;
    }
    return diagnosis_.restore_references(*snapshot.diagnosis, why);
  }

  const control::CornerController& controller() const { return controller_; }
  const diagnosis::CornerDiagnosis& diagnosis() const { return diagnosis_; }

  // The corner's fault memory (diagnosis/fault_memory.h): every fault this
  // corner confirms, kept across operation cycles. The node restores it
  // before the first sample (which otherwise opens cycle 1) and closes the
  // cycle at a stop; a clear request goes through clear_fault_memory(),
  // after which the next fault report is due.
  const diagnosis::FaultMemory& fault_memory() const { return memory_; }
  diagnosis::FaultMemory& fault_memory_to_restore() { return memory_; }
  diagnosis::ClearResult clear_fault_memory(std::uint32_t code);
  void end_operation_cycle() { memory_.close_cycle(); }
  // Samples refused because their sequence number was repeated or old.
  std::uint64_t rejected_samples() const { return rejected_samples_; }
  // True when the last step changed a fault's phase (the fault topic
  // publishes on change).
  bool faults_changed() const { return faults_changed_; }

  // The corner's state after the last sample (the CornerState topic; the
  // node publishes it when state_due()), and its faults (the CornerFault
  // topic, published when faults_changed()). fault_counter() counts the
  // changes, so a state says which fault report it goes with.
  CornerStateOut state() const;
  diagnosis::CornerFaultReport fault_report() const;
  std::uint64_t fault_counter() const { return fault_counter_; }
  // A state is due after samples whose sequence number is a multiple of
  // the state period in samples.
  bool state_due(std::uint64_t sequence) const { return sequence % state_every_ == 0; }
  int corner_index() const { return corner_index_; }
  // No valid supervisor demand in the last sample.
  bool supervisor_lost() const { return supervisor_lost_; }

  const CornerCoreParams& params() const { return params_; }
  std::uint64_t invalid_samples() const { return invalid_samples_; }

 private:
  ActuatorCommand damping_command(const SensorReading& reading, ActuatorMode mode, double damping_nspm) const;
  ActuatorCommand decide(const SensorReading& reading, const SupervisorDemand& demand, double vehicle_speed_mps);
  // The diagnosis' results into the fault memory; true if a record changed.
  bool record_faults(const SensorReading& reading, double vehicle_speed_mps, double t_s);

  CornerCoreParams params_;
  int corner_index_;
  int code_position_;  // of its fault codes (diagnosis::code_position)
  std::uint64_t state_every_;
  std::uint64_t fault_counter_ = 0;
  bool supervisor_lost_ = true;
  bool own_fail_safe_ = false;
  SensorReading last_reading_;
  dynamics::CurrentMap current_map_;
  estimation::CornerEstimator estimator_;
  control::CornerController controller_;
  diagnosis::CornerDiagnosis diagnosis_;
  diagnosis::FaultMemory memory_;
  diagnosis::SampleTimingCheck timing_;
  bool diagnosis_enabled_ = true;
  bool faults_changed_ = false;
  std::uint64_t rejected_samples_ = 0;
  ActuatorCommand last_command_;
  double manoeuvre_until_s_ = -1;
  std::uint64_t invalid_samples_ = 0;
};

}  // namespace suspension::corner
