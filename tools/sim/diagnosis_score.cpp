#include "sim/diagnosis_score.h"

#include "supervisor/core/vehicle_parity.h"

#include <string>

namespace suspension::sim {

bool isolates(config::FaultType confirmed) {
  return confirmed != config::PARITY_RESIDUAL && confirmed != config::SAMPLE_GAP &&
         confirmed != config::ACCEL_CONSISTENCY && confirmed != config::VEHICLE_PARITY;
}

namespace {

bool is_accelerometer_fault(config::FaultType injected) {
  return injected == config::BODY_ACCEL_OFFSET || injected == config::BODY_ACCEL_GAIN;
}

bool is_force_balance_fault(config::FaultType injected) {
  for (int k = 0; k < supervisor::kParityKinds; ++k) {
    if (injected == supervisor::fault_type(static_cast<supervisor::ParityKind>(k))) return true;
  }
  return false;
}

}  // namespace

bool vehicle_level_detection(config::FaultType confirmed, config::FaultType injected) {
  return (confirmed == config::ACCEL_CONSISTENCY && is_accelerometer_fault(injected)) ||
         ((confirmed == config::VEHICLE_PARITY || confirmed == config::UNKNOWN_FAULT) &&
          is_force_balance_fault(injected));
}

bool is_fault(config::FaultType injected) {
  return injected != config::BODY_MASS_CHANGE;
}

void score_diagnosis(const std::vector<FaultTruth>& injected, const FaultLedger& ledger,
                     const std::vector<supervisor::VehicleFault>& vehicle_faults, const config::VehicleConfig& vehicle,
                     report::RunReport& out) {
  const auto confirmations = ledger.in_time_order();
  for (const auto& f : injected) {
    auto* scored = out.add_faults();
    scored->set_corner(f.corner_id);
    scored->set_type(config::FaultType_Name(f.type));
    scored->set_injected_at_s(f.injected_at_s);
    scored->set_magnitude(f.magnitude);
    if (f.removed_at_s) scored->set_removed_at_s(*f.removed_at_s);
    auto isolated_as = config::FAULT_NONE;
    for (const auto& c : confirmations) {
      if (c.at_s < f.injected_at_s) continue;
      // The vehicle-level check detects an accelerometer fault wherever it
      // is, before it can say which corner (the corners' residuals isolate).
      const bool vehicle_level = vehicle_level_detection(c.type, f.type) && (c.corner < 0 || c.corner == f.corner);
      if (c.corner != f.corner && !vehicle_level) continue;
      if (!scored->has_detected_at_s()) {
        scored->set_detected_at_s(c.at_s);
        scored->set_detected_as(config::FaultType_Name(c.type));
      }
      if (isolated_as == config::FAULT_NONE && isolates(c.type)) {
        isolated_as = c.type;
        scored->set_isolated_as(config::FaultType_Name(c.type));
        scored->set_isolated_at_s(c.at_s);
      }
    }
    // The isolated fault's phase; a detection never isolated, the parity's.
    if (isolated_as != config::FAULT_NONE || scored->has_detected_at_s()) {
      const auto type = isolated_as != config::FAULT_NONE ? isolated_as : config::PARITY_RESIDUAL;
      scored->set_final_state(diagnosis::phase_name(ledger.final_phase(vehicle_faults, f.corner, type)));
    }
  }
  auto corner_name = [&](int corner) { return corner < 0 ? std::string("vehicle") : vehicle.corner(corner).id(); };
  for (const auto& c : confirmations) {
    auto* event = out.add_diagnosis_events();
    event->set_corner(corner_name(c.corner));
    event->set_type(config::FaultType_Name(c.type));
    event->set_at_s(c.at_s);
  }
  for (const auto& c : confirmations) {
    bool explained = false;
    for (const auto& f : injected) {
      if (f.injected_at_s > c.at_s || !is_fault(f.type)) continue;
      if (f.corner == c.corner) explained = true;
      if (c.corner < 0 && vehicle_level_detection(c.type, f.type)) explained = true;
    }
    if (explained) continue;
    auto* alarm = out.add_false_alarms();
    alarm->set_corner(corner_name(c.corner));
    alarm->set_type(config::FaultType_Name(c.type));
    alarm->set_at_s(c.at_s);
  }
}

}  // namespace suspension::sim
