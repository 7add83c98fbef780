#pragma once
// The life of one fault at one corner (section 6): a symptom makes it
// SUSPECTED; held for confirm_time_s it is CONFIRMED (debounced); once the
// symptom is gone it stays LATCHED until it has been absent for
// heal_time_s, then it is HEALED (and may be suspected again). Times are
// kept for the fault topic and the report. No allocation.

#include "suspension/faults.pb.h"
#include "suspension/vehicle_config.pb.h"

#include <cstdint>
#include <limits>
#include <vector>

namespace suspension::diagnosis {

enum class FaultPhase : std::uint8_t { kNone, kSuspected, kConfirmed, kLatched, kHealed };

const char* phase_name(FaultPhase phase);

enum class Severity : std::uint8_t { kInfo, kWarning, kCritical };

// What a confirmed fault asks the corner to do (docs/architecture.md rule 4).
enum class Reaction : std::uint8_t {
  kReport,    // keep controlling, report (a worn damper, friction)
  kFailSafe,  // the corner's sensors cannot be trusted: fail-safe damping
};

Severity severity_of(config::FaultType type);
Reaction reaction_of(config::FaultType type);
// A stable code per corner and fault type: (position + 1) * 100 + type,
// with the corner's code_position(); a vehicle-level code (position -1)
// is the type alone.
std::uint32_t fault_code(int position, config::FaultType type);
// A corner's place for its codes: axles front to rear (x_m falling;
// corners within 0.1 m of x are one axle), on an axle left before right
// (y_m falling), then by id. The codes so do not depend on the order the
// configuration lists the corners in: FL 1xx, FR 2xx, RL 3xx, RR 4xx on a
// car; FL FR ML MR RL RR on the six-wheeler. 0-based.
int code_position(const config::VehicleConfig& vehicle, int corner_index);
// Every corner's position, by configuration index.
std::vector<int> code_positions(const config::VehicleConfig& vehicle);

class FaultState {
 public:
  FaultState() = default;
  FaultState(config::FaultType type, double confirm_time_s, double heal_time_s)
      : type_(type), confirm_s_(confirm_time_s), heal_s_(heal_time_s) {}

  // The symptom at time t; returns true when the phase changed.
  bool update(bool symptom, double t_s);

  config::FaultType type() const { return type_; }
  FaultPhase phase() const { return phase_; }
  // Confirmed or latched: the fault holds.
  bool active() const { return phase_ == FaultPhase::kConfirmed || phase_ == FaultPhase::kLatched; }
  double suspected_at_s() const { return suspected_at_s_; }
  double confirmed_at_s() const { return confirmed_at_s_; }
  double first_confirmed_at_s() const { return first_confirmed_at_s_; }
  double healed_at_s() const { return healed_at_s_; }
  std::uint32_t confirmations() const { return confirmations_; }

 private:
  config::FaultType type_ = config::FAULT_NONE;
  double confirm_s_ = 0.02, heal_s_ = 5;
  FaultPhase phase_ = FaultPhase::kNone;
  double suspected_at_s_ = kNan, confirmed_at_s_ = kNan, first_confirmed_at_s_ = kNan, healed_at_s_ = kNan;
  double symptom_gone_at_s_ = kNan;
  std::uint32_t confirmations_ = 0;
  static constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace suspension::diagnosis
