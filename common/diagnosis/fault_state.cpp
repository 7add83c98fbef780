#include "diagnosis/fault_state.h"

#include <algorithm>
#include <cmath>
#include <numeric>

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

std::uint32_t fault_code(int position, config::FaultType type) {
  return static_cast<std::uint32_t>(position + 1) * 100u + static_cast<std::uint32_t>(type);
}

std::vector<int> code_positions(const config::VehicleConfig& vehicle) {
  const int n = vehicle.corner_size();
  std::vector<int> by_x(static_cast<std::size_t>(n));
  std::iota(by_x.begin(), by_x.end(), 0);
  const auto& c = vehicle.corner();
  std::stable_sort(by_x.begin(), by_x.end(), [&](int a, int b) { return c[a].x_m() > c[b].x_m(); });
  // Axles: a gap of more than 0.1 m in x starts the next one.
  std::vector<int> axle(static_cast<std::size_t>(n), 0);
  for (std::size_t k = 1; k < by_x.size(); ++k) {
    const bool next = c[by_x[k - 1]].x_m() - c[by_x[k]].x_m() > 0.1;
    axle[static_cast<std::size_t>(by_x[k])] = axle[static_cast<std::size_t>(by_x[k - 1])] + (next ? 1 : 0);
  }
  std::vector<int> order = by_x;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const int axle_a = axle[static_cast<std::size_t>(a)], axle_b = axle[static_cast<std::size_t>(b)];
    if (axle_a != axle_b) return axle_a < axle_b;
    if (c[a].y_m() != c[b].y_m()) return c[a].y_m() > c[b].y_m();
    return c[a].id() < c[b].id();
  });
  std::vector<int> position(static_cast<std::size_t>(n), 0);
  for (std::size_t k = 0; k < order.size(); ++k) position[static_cast<std::size_t>(order[k])] = static_cast<int>(k);
  return position;
}

int code_position(const config::VehicleConfig& vehicle, int corner_index) {
  if (corner_index < 0 || corner_index >= vehicle.corner_size()) return -1;
  return code_positions(vehicle)[static_cast<std::size_t>(corner_index)];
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
