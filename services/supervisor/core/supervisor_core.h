#pragma once
// The supervisor's logic (docs/architecture.md), the same in the simulator and in
// the DDS node:
//  - modal body estimate (heave, pitch, roll and their rates) from every
//    corner's body accelerometer and deflection, for any corner layout
//    (control/body_modes.h);
//  - roll and pitch coordination: modal skyhook on the body rates plus
//    feed-forward of the manoeuvre moments from VehicleMotion, allocated to
//    per-corner force demands within what each corner's actuator can do;
//  - the rigid-body check of the body accelerometers (vehicle-level
//    analytic redundancy), isolated with the corners' own residuals;
//  - fault aggregation into a vehicle health and degraded strategies;
//  - the vehicle-level parameter estimator (estimation/vehicle_estimator.h).
//
// Timing, so that every transport gives the same numbers (rule 2): samples
// are observed in order; corner reports are buffered and take effect at the
// first tick after the sample they reflect; a tick's demands are used by the
// corners from the next sample on.
//
// Degraded operation (rule 4): a corner that is lost (not heard for
// corner_timeout_s, or reported lost by the node) or in fail-safe leaves
// the allocation, the others share its part of the modal demand (three
// corners still determine heave, pitch and roll), and its partner on the
// same anti-roll bar gets the fail-safe damping as a floor, so the axle
// stays symmetric in roll. With more than max_degraded_corners such
// corners the vehicle is in fail-safe and every corner is told so.

#include "control/body_modes.h"
#include "diagnosis/fault_memory.h"
#include "diagnosis/fault_state.h"
#include "estimation/vehicle_estimator.h"
#include "interfaces/supervisor_io.h"
#include "supervisor/core/accel_consistency.h"
#include "supervisor/core/manoeuvre_preview.h"
#include "supervisor/core/vehicle_parity.h"

#include "suspension/supervisor_snapshot.pb.h"
#include "suspension/vehicle_config.pb.h"

#include <cstdint>
#include <string>
#include <vector>

namespace suspension::supervisor {

class SupervisorCore {
 public:
  explicit SupervisorCore(const config::VehicleConfig& vehicle);

  // Every sample, in order: the corners' body accelerations and deflections
  // in configuration order, NaN where a corner's sample is missing or invalid.
  // `lost` (one per corner, or null for none): the corner's sample did not
  // arrive (the network, or a sensor that sent nothing), as against one
  // that arrived saying its value is invalid. A lost sample holds the
  // corner's last value for a few samples (kMaxHeldSamples): the filters
  // behind the force balance and the vehicle estimator then keep their
  // time axis. Skipped instead, at 10 % loss per datagram a third of the
  // rows missed a corner and every derivative came a third too large: the
  // force balance read the dampers a quarter weak and confirmed
  // VEHICLE_PARITY on a healthy car (2 of 3 runs).
  void observe_samples(const double* body_accel_mps2, const double* deflection_m, const bool* lost, double t_s);
  // How many corner values observe_samples held for a lost sample.
  std::uint64_t held_samples() const { return held_samples_; }
  // Once a sample: the damping each corner asked of its valve since the
  // last call (DamperCommand), in configuration order; NaN where no new
  // demand came. The force balance's valve model holds the last demand
  // and, after the actuator's command timeout, takes its fail-safe.
  void observe_damping_demands(const double* damping_nspm);
  // The latest VehicleMotion (held until the next one).
  void observe_motion(const VehicleMotionIn& motion);
  // A corner's report; takes effect at the first tick after report.t_s.
  void observe_corner_report(int corner, const CornerReportIn& report);
  // The node's own evidence that a corner is gone (deadline or liveliness);
  // cleared by the corner's next report.
  void mark_corner_lost(int corner);
  // Applies the corners marked lost to the health now, without a tick: when
  // the vehicle stops, no sample comes to tick on, and the health must
  // still say the corners are gone. True if the health changed (then
  // health_changed() says so until the next tick). The next tick computes
  // the same from the same marks.
  bool apply_losses();

  // One tick at vehicle time t_s: applies the reports, updates health,
  // computes the demands (one per configured corner).
  const std::vector<CornerDemandOut>& step(double t_s);

  const std::vector<CornerDemandOut>& step_demands() const { return demands_; }
  const BodyMotionOut& body_motion() const { return body_; }
  const VehicleHealthOut& health() const { return health_; }
  // The vehicle-level accelerometer check (threshold, isolation).
  const AccelConsistencyCheck& accel_consistency() const { return consistency_; }
  // The vehicle-level force balance (deflection sensors, dampers, springs).
  const VehicleParity& vehicle_parity() const { return parity_; }
  // The last tick changed the vehicle health, a corner status or a fault.
  bool health_changed() const { return health_changed_; }
  const VehicleMotionIn& motion() const { return motion_; }

  const estimation::VehicleEstimates& vehicle_estimates() const { return vehicle_estimator_.estimates(); }
  // Body mass each corner carries at rest: distributed by the static load
  // change each corner shows (mean deflection through its spring and bar,
  // exact with every corner's deflection at hand) and scaled to the
  // dynamically estimated total mass. NaN before the first update.
  double corner_body_mass_kg(int corner) const;

  // The supervisor's fault memory (diagnosis/fault_memory.h): what its own
  // checks confirmed (the accelerometer check, the force balance and what
  // it isolated), per corner and for the vehicle. The node restores it
  // before the first tick (which otherwise opens cycle 1), closes the cycle
  // at a stop and clears through clear_fault_memory().
  const diagnosis::FaultMemory& fault_memory() const { return memory_; }
  diagnosis::FaultMemory& fault_memory_to_restore() { return memory_; }
  diagnosis::ClearResult clear_fault_memory(std::uint32_t code);
  void end_operation_cycle() { memory_.close_cycle(); }

  // What the vehicle-level diagnosis learned of the fault-free vehicle
  // (the force balance's identification, the accelerometer check's
  // threshold), to survive a restart: the node saves it, and restores it
  // before the first sample. Each part is restored on its own; one that
  // does not fit is learned again (the result says why).
  SupervisorSnapshot snapshot(double t_s) const;
  struct Restored {
    bool force_balance = false, accel_consistency = false;
    std::string force_balance_why, accel_consistency_why;
  };
  Restored restore(const SupervisorSnapshot& snapshot);

  double period_s() const { return period_s_; }
  int corner_count() const { return static_cast<int>(corners_.size()); }

 private:
  struct CornerSlot {
    std::vector<CornerReportIn> pending;
    CornerReportIn applied;
    bool reported = false;     // a report has been applied
    double heard_s = -1;       // vehicle time of the applied report
    bool marked_lost = false;  // by the node
    int partner = -1;          // the other corner on its anti-roll bar
    double force_limit_n = 0;
    double fail_safe_damping_nspm = 0;
  };

  void update_modes(const double* body_accel_mps2, const double* deflection_m, bool any_held);
  void update_health(double t_s);
  // The vehicle's health from its corners lost or in fail-safe and any
  // fault (one rule for a tick and for losses applied between ticks).
  Health vehicle_health(int degraded_corners, bool any_fault) const;
  // The own checks' results into the fault memory; true if a record changed.
  bool record_faults(double t_s);
  // Codes by the corners' code positions, not their configuration index.
  void with_vehicle_codes(std::vector<std::pair<int, diagnosis::FaultEntry>>& entries) const;
  void coordinate();

  config::SupervisorConfig config_;
  double period_s_, dt_s_;
  double body_mass_kg_, cog_height_m_;
  std::vector<CornerSlot> corners_;
  std::vector<std::string> corner_ids_;
  std::vector<int> code_positions_;  // per corner: diagnosis::code_position
  control::BodyModes sensor_modes_;  // over the corners with valid signals
  // Over every corner: the rigid-body redundancy of the accelerometers
  // (N - 3 combinations no rigid motion explains; the first is watched,
  // which for four corners is all there is).
  control::BodyModes redundancy_modes_;
  control::BodyModes actuator_modes_;  // over the corners that can act
  BodyMotionOut body_;
  Eigen::Vector3d modal_velocity_ = Eigen::Vector3d::Zero();
  double velocity_leak_;
  AccelConsistencyCheck consistency_;
  std::vector<std::pair<int, diagnosis::FaultEntry>> consistency_entries_;
  VehicleParity parity_;
  std::vector<std::pair<int, diagnosis::FaultEntry>> parity_entries_;
  diagnosis::FaultMemory memory_;
  bool memory_changed_ = false;                              // by a clear, published at the next tick
  std::vector<double> last_accel_mps2_, last_deflection_m_;  // for freeze frames
  // The longest run of lost samples a corner's last value stands in for: a
  // hold's error grows with its length (a deflection moving 0.1 m/s is
  // 0.5 mm off after 5 ms, the sensor's noise is 0.2 mm); a longer gap is
  // what it is, a corner without data, and skipped as an invalid sample is.
  static constexpr int kMaxHeldSamples = 5;
  std::vector<double> held_accel_mps2_, held_deflection_m_;  // the last values that arrived
  std::vector<int> held_run_;                                // lost samples held in a row
  std::vector<double> filled_accel_mps2_, filled_deflection_m_;
  std::uint64_t held_samples_ = 0;
  std::vector<double> damping_demand_nspm_;
  VehicleMotionIn motion_;
  double motion_slope_[2] = {0, 0};  // d/dt of ax, ay between the last two
  const ManoeuvrePreviewParams preview_;
  VehicleHealthOut health_, next_health_;
  bool health_changed_ = false;
  std::vector<CornerDemandOut> demands_;
  std::vector<double> scratch_accel_, scratch_forces_, redundant_scratch_;
  std::vector<bool> usable_;
  double t_s_ = 0;
  double first_tick_s_ = -1;

  estimation::VehicleEstimator vehicle_estimator_;
  std::vector<double> nominal_corner_masses_kg_;
  double static_alpha_;
  std::vector<double> mean_deflection_m_;  // static part, low-passed
};

}  // namespace suspension::supervisor
