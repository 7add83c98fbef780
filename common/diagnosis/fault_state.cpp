#include "diagnosis/fault_state.h"

#include <cmath>

namespace suspension::diagnosis {

const char* phase_name(FaultPhase phase) {
  switch (phase) {
    case FaultPhase::kNone:
      return "NONE";
    case FaultPhase::kSuspected:
      return "SUSPECTED";
    case FaultPhase::kConfirmed:
      return "CONFIRMED";
    case FaultPhase::kLatched:
      return "LATCHED";
    case FaultPhase::kHealed:
      return "HEALED";
  }
  return "NONE";
}

Severity severity_of(config::FaultType type) {
  switch (type) {
    case config::BODY_ACCEL_OFFSET:
    case config::BODY_ACCEL_GAIN:
    case config::DEFLECTION_OFFSET:
    case config::DEFLECTION_GAIN:
    case config::SENSOR_STUCK:
    case config::SIGNAL_NAN:
    case config::SIGNAL_RANGE:
    case config::SIGNAL_RATE:
    case config::ACTUATOR_STUCK:
      return Severity::kCritical;
    case config::SAMPLE_GAP:
    case config::PARITY_RESIDUAL:
    case config::VEHICLE_PARITY:
    case config::UNKNOWN_FAULT:
    case config::DAMPING_CHANGE:
    case config::FRICTION_INCREASE:
    case config::SPRING_STIFFNESS_CHANGE:
      return Severity::kWarning;
    default:
      return Severity::kInfo;
  }
}

Reaction reaction_of(config::FaultType type) {
  // Signal-level faults put the corner in fail-safe. The model-based sensor
  // isolations (offsets and gains from the signature) only report for now:
  // their false-alarm rate is not yet one a car may act on
  // (tools/diagnosis-sweeps), and a spurious fail-safe costs comfort.
  switch (type) {
    case config::SENSOR_STUCK:
    case config::SIGNAL_NAN:
    case config::SIGNAL_RANGE:
    case config::SIGNAL_RATE:
      return Reaction::kFailSafe;
    default:
      return Reaction::kReport;
  }
}

std::uint32_t fault_code(int corner_index, config::FaultType type) {
  return static_cast<std::uint32_t>(corner_index + 1) * 100u + static_cast<std::uint32_t>(type);
}

bool FaultState::update(bool symptom, double t_s) {
  const FaultPhase before = phase_;
  switch (phase_) {
    case FaultPhase::kNone:
    case FaultPhase::kHealed:
      if (symptom) {
        phase_ = FaultPhase::kSuspected;
        suspected_at_s_ = t_s;
        if (confirm_s_ <= 0) phase_ = FaultPhase::kConfirmed;
      }
      break;
    case FaultPhase::kSuspected:
      if (!symptom) {
        phase_ = FaultPhase::kNone;
      } else if (t_s - suspected_at_s_ >= confirm_s_ - 1e-12) {
        phase_ = FaultPhase::kConfirmed;
      }
      break;
    case FaultPhase::kConfirmed:
      if (!symptom) {
        phase_ = FaultPhase::kLatched;
        symptom_gone_at_s_ = t_s;
      }
      break;
    case FaultPhase::kLatched:
      if (symptom) {
        phase_ = FaultPhase::kConfirmed;
      } else if (t_s - symptom_gone_at_s_ >= heal_s_ - 1e-12) {
        phase_ = FaultPhase::kHealed;
        healed_at_s_ = t_s;
      }
      break;
  }
  if (phase_ == FaultPhase::kConfirmed && before != FaultPhase::kConfirmed && before != FaultPhase::kLatched) {
    confirmed_at_s_ = t_s;
    if (std::isnan(first_confirmed_at_s_)) first_confirmed_at_s_ = t_s;
    ++confirmations_;
  }
  return phase_ != before;
}

}  // namespace suspension::diagnosis
