#pragma once
// Between the topic types (idl/dds) and the cores' plain values
// (corner_io.h, supervisor_io.h, fault_report.h): the only place that knows
// both. Every conversion from the wire checks what it takes (rule 3) and
// says why it refuses.

#include "diagnosis/fault_clear.h"
#include "diagnosis/fault_report.h"
#include "interfaces/corner_io.h"
#include "interfaces/supervisor_io.h"

#include "suspension_dds/BodyMotion.h"
#include "suspension_dds/CornerFault.h"
#include "suspension_dds/CornerState.h"
#include "suspension_dds/DamperCommand.h"
#include "suspension_dds/FaultClear.h"
#include "suspension_dds/SensorSample.h"
#include "suspension_dds/SupervisorCommand.h"
#include "suspension_dds/VehicleFaultState.h"
#include "suspension_dds/VehicleMotion.h"

#include <string>
#include <vector>

namespace suspension::messages {

// Sensor samples. Values pass as they are (NaN included: the corner's
// signal checks judge them); only the validity bits are masked.
corner::SensorReading from_wire(const SensorSample& sample);
SensorSample to_wire(const std::string& corner_id, const corner::SensorReading& reading);

DamperCommand to_wire(const std::string& corner_id, std::uint64_t counter, const corner::ActuatorCommand& command);
// False (with the reason) for a command no actuator should take: a
// non-finite damping demand or current.
bool from_wire(const DamperCommand& command, corner::ActuatorCommand& out, std::string& why);

SupervisorCommand to_wire(const std::string& corner_id, std::uint64_t counter, std::int64_t time_ns,
                          const supervisor::CornerDemandOut& demand, diagnosis::Health vehicle_health);
// False for non-finite forces or a negative damping floor.
bool from_wire(const SupervisorCommand& command, corner::SupervisorDemand& out, std::string& why);

VehicleMotion to_wire(std::uint64_t counter, const interfaces::VehicleMotionIn& motion);
// False for accelerations or a speed no car has. A bad steering angle or
// brake pressure alone is dropped (NaN in out) and said in why; the message
// is still taken.
bool from_wire(const VehicleMotion& motion, interfaces::VehicleMotionIn& out, std::string& why);

CornerState to_wire(const std::string& corner_id, std::uint64_t counter, const corner::CornerStateOut& state,
                    diagnosis::Health own_health);
corner::CornerStateOut from_wire(const CornerState& state);

CornerFault to_wire(const std::string& corner_id, std::uint64_t counter, std::int64_t time_ns,
                    const diagnosis::CornerFaultReport& report);
diagnosis::CornerFaultReport from_wire(const CornerFault& fault);
// One fault of a CornerFault or VehicleFaultState (its corner is the caller's).
diagnosis::FaultEntry from_wire(const ActiveFault& fault);
// A fault memory's record; false for a fault type this build does not know.
StoredFault to_wire(const diagnosis::DtcRecord& record);
bool from_wire(const StoredFault& stored, diagnosis::DtcRecord& out, std::string& why);

FaultClearRequest to_wire(const diagnosis::ClearRequest& request);
// False for a request with no requester (every service logs who cleared).
bool from_wire(const FaultClearRequest& request, diagnosis::ClearRequest& out, std::string& why);
FaultClearReply to_wire(const diagnosis::ClearReply& reply);
diagnosis::ClearReply from_wire(const FaultClearReply& reply);

BodyMotion to_wire(std::uint64_t counter, std::int64_t time_ns, const supervisor::BodyMotionOut& body);

VehicleFaultState to_wire(std::uint64_t counter, std::int64_t time_ns, const supervisor::VehicleHealthOut& health,
                          const std::vector<std::string>& corner_ids);

::suspension::Health to_wire(diagnosis::Health health);
diagnosis::Health from_wire(::suspension::Health health);
std::int64_t to_ns(double t_s);

}  // namespace suspension::messages
