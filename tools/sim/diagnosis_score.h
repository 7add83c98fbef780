#pragma once
// The diagnosis scored against the faults the run injected: for each fault
// when it was first detected and isolated, as what, and its phase at the
// end; every confirmation as an event; the confirmations no injected fault
// explains as false alarms (report.proto FaultReport, FalseAlarm).

#include "interfaces/supervisor_io.h"
#include "sim/fault_injector.h"
#include "sim/fault_ledger.h"

#include "suspension/report.pb.h"
#include "suspension/vehicle_config.pb.h"

#include <vector>

namespace suspension::sim {

// A confirmation of this type says which fault it is (a signature, a
// signal check), not only that the corner's or the vehicle's balance broke.
bool isolates(config::FaultType confirmed);

// A vehicle-level confirmation, before the check can say which corner:
// of any injected fault of its kind wherever it is (the accelerometer
// redundancy of a body accelerometer's fault, the force balance of the
// faults of its kinds, vehicle_parity.h).
bool vehicle_level_detection(config::FaultType confirmed, config::FaultType injected);

// A load is no fault: nothing the diagnosis says is explained by it.
bool is_fault(config::FaultType injected);

// Fills `out`'s faults (one per injected fault, in order), diagnosis events
// and false alarms. `vehicle_faults` is the supervisor's newest list (the
// phases at the end).
void score_diagnosis(const std::vector<FaultTruth>& injected, const FaultLedger& ledger,
                     const std::vector<supervisor::VehicleFault>& vehicle_faults, const config::VehicleConfig& vehicle,
                     report::RunReport& out);

}  // namespace suspension::sim
