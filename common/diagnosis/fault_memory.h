#pragma once
// The fault memory of an ECU (docs/diagnosis.md, "Fault memory"): every
// fault that was confirmed is kept under its stable code with the DTC
// status byte of ISO 14229-1 (Annex D), an occurrence counter, its first
// and last occurrence, an aging counter and a freeze frame, across
// operation cycles (one start to stop of the service) until it ages out
// or a clear request removes it.
//
// What the diagnosis reports per sample and code is a test result
// (TestResult): failed (the fault is confirmed or latched, debounced by
// FaultState), a symptom not yet debounced, clean, or not run (not
// excited, not yet learned). Clean for pass_delay_s in a row (the healing
// time) is a passed test; a symptom in between starts it again, so a
// fault still present after a restart confirms again before it can pass.
// The status bits then follow Annex D:
//   bit 0 testFailed                          the latest result is failed
//   bit 1 testFailedThisOperationCycle        failed once in this cycle
//   bit 2 pendingDTC                          failed in this or the last completed cycle
//   bit 3 confirmedDTC                        confirmed, not yet aged out
//   bit 4 testNotCompletedSinceLastClear      no result since the clear
//   bit 5 testFailedSinceLastClear            failed since the clear
//   bit 6 testNotCompletedThisOperationCycle  no result in this cycle
//   bit 7 warningIndicatorRequested           confirmed and critical, until
//                                             warning_off_cycles passed cycles
// A debounced failure confirms at once (the debouncing is FaultState's), so
// pendingDTC and confirmedDTC rise together; they fall apart: pending at
// the end of the first cycle that passed, confirmed after aging_cycles
// passed cycles in a row (then the record is removed; testFailedSinceLastClear
// stays until a clear, as Annex D leaves to the implementation).
//
// End of a cycle is decided from the status byte itself, so a service
// killed without a stop closes its cycle at the next start (close_cycle()
// then begin_cycle()). No allocation after construction.

#include "suspension/faults.pb.h"
#include "suspension/vehicle_config.pb.h"

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace suspension::diagnosis {

namespace dtc_status {
constexpr std::uint8_t kTestFailed = 0x01;
constexpr std::uint8_t kTestFailedThisOperationCycle = 0x02;
constexpr std::uint8_t kPendingDtc = 0x04;
constexpr std::uint8_t kConfirmedDtc = 0x08;
constexpr std::uint8_t kTestNotCompletedSinceLastClear = 0x10;
constexpr std::uint8_t kTestFailedSinceLastClear = 0x20;
constexpr std::uint8_t kTestNotCompletedThisOperationCycle = 0x40;
constexpr std::uint8_t kWarningIndicatorRequested = 0x80;
// After a clear (and before any test): 0x50.
constexpr std::uint8_t kAfterClear = kTestNotCompletedSinceLastClear | kTestNotCompletedThisOperationCycle;
}  // namespace dtc_status

// The bits set in `status` by their ISO 14229-1 names, "|"-separated
// ("" for 0); for logs and the monitor.
std::string dtc_status_names(std::uint8_t status);

// The corner's signals, estimates and command when a fault was confirmed.
// NaN where the service does not know a value.
struct FreezeFrame {
  static constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
  double time_s = kUnknown;  // vehicle time of the cycle
  double deflection_m = kUnknown;
  double deflection_velocity_mps = kUnknown;
  double body_accel_mps2 = kUnknown;
  double damping_command_nspm = kUnknown;
  double vehicle_speed_mps = kUnknown;
  double parity_residual_mps2 = kUnknown;
  double body_mass_estimate_kg = kUnknown;
  double damping_estimate_nspm = kUnknown;  // compression side
  double spring_estimate_npm = kUnknown;
};

// When a DTC happened: the operation cycle and the vehicle time in it.
struct Occurrence {
  std::uint32_t cycle = 0;
  double time_s = 0;
};

struct DtcRecord {
  std::uint32_t code = 0;
  config::FaultType type = config::FAULT_NONE;
  std::uint8_t status = dtc_status::kAfterClear;
  std::uint32_t occurrences = 0;  // failed results after a pass (or the first)
  Occurrence first, last;
  // Passed cycles in a row since the last failure; confirmedDTC ages out
  // at aging_cycles, the warning indicator goes off at warning_off_cycles.
  std::uint32_t passed_cycles = 0;
  FreezeFrame freeze_frame;  // at the first confirmation since the clear
  // Something to report: failed since the last clear (bit 5) or still
  // pending / confirmed.
  bool stored() const {
    return (status & (dtc_status::kTestFailedSinceLastClear | dtc_status::kPendingDtc | dtc_status::kConfirmedDtc)) !=
           0;
  }
};

enum class TestResult : std::uint8_t { kNotRun, kSymptom, kClean, kFailed };

struct FaultMemoryParams {
  // A clean test passes after this long (the diagnosis' heal_time_s).
  double pass_delay_s = 5;
  // OBD's warm-up cycles for erasing a confirmed code (ISO 15031-6: 40)
  // and for the indicator (three cycles without the fault).
  std::uint32_t aging_cycles = 40;
  std::uint32_t warning_off_cycles = 3;
};

// From the diagnosis configuration: pass delay = heal_time_s, aging and
// warning cycles.
FaultMemoryParams fault_memory_params(const config::DiagnosisConfig& config);

// What a clear request did.
struct ClearResult {
  bool cleared = false;              // at least one stored code was removed
  std::vector<std::uint32_t> codes;  // the codes removed
  std::string reason;                // why nothing was cleared
};

class FaultMemory {
 public:
  // One slot per code this service may report (a corner: each fault type
  // at its corner), and whether a confirmation lights the warning indicator.
  struct Supported {
    std::uint32_t code = 0;
    config::FaultType type = config::FAULT_NONE;
    bool warning_indicator = false;
  };
  FaultMemory(const FaultMemoryParams& params, const std::vector<Supported>& supported);

  // Operation cycles. A fresh memory is in cycle 0, closed; begin_cycle()
  // opens the next one. close_cycle() is what a stop does; begin_cycle()
  // closes a cycle still open first (the service died).
  void begin_cycle();
  void close_cycle();
  std::uint32_t cycle() const { return cycle_; }
  bool cycle_open() const { return cycle_open_; }

  // One test result for `code` at vehicle time `t_s` of this cycle;
  // `frame` is taken on a confirmation. Returns true when the record
  // changed (status or occurrence: the fault topic publishes it). Unknown
  // codes are ignored (false).
  bool report(std::uint32_t code, TestResult result, double t_s, const FreezeFrame& frame);

  // Clears one code, or every code with `code` 0 (ClearDiagnosticInformation
  // of group 0xFFFFFF). A code this memory does not support, or holds
  // nothing for, is answered with the reason.
  ClearResult clear(std::uint32_t code);

  const std::vector<DtcRecord>& records() const { return records_; }
  const DtcRecord* find(std::uint32_t code) const;
  bool supports(std::uint32_t code) const { return find(code) != nullptr; }
  std::size_t stored_count() const;
  const FaultMemoryParams& params() const { return params_; }

  // Restoring a saved memory: the records replace the supported slots with
  // the same codes (others are dropped and counted); the cycle is taken
  // as saved, open or not.
  struct Restored {
    std::size_t restored = 0, dropped = 0;
  };
  Restored restore(std::uint32_t cycle, bool cycle_open, const std::vector<DtcRecord>& saved);

 private:
  DtcRecord* slot(std::uint32_t code);

  FaultMemoryParams params_;
  std::vector<DtcRecord> records_;
  std::vector<bool> warning_indicator_;
  std::vector<double> clean_since_s_;  // per record, this cycle; NaN: not clean
  std::uint32_t cycle_ = 0;
  bool cycle_open_ = false;
};

}  // namespace suspension::diagnosis
