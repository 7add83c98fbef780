// libFuzzer target: every wire-to-core conversion. Input: one byte choosing
// the topic type, then a CDR payload as the middleware would hand it over
// (encapsulation header first). What deserialises goes through
// messages::from_wire; a refusal must say why, and what is accepted must be
// finite where the cores need it finite.

#include "messages/messages.h"

#include "suspension_dds/CornerFaultPubSubTypes.h"
#include "suspension_dds/CornerStatePubSubTypes.h"
#include "suspension_dds/DamperCommandPubSubTypes.h"
#include "suspension_dds/SensorSamplePubSubTypes.h"
#include "suspension_dds/SupervisorCommandPubSubTypes.h"
#include "suspension_dds/VehicleFaultStatePubSubTypes.h"
#include "suspension_dds/VehicleMotionPubSubTypes.h"

#include <fastrtps/rtps/common/SerializedPayload.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;

template <typename PubSub, typename T>
bool decode(const std::uint8_t* data, std::size_t size, T& out) {
  // The middleware never hands over less than the encapsulation header.
  if (size < 4) return false;
  SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  PubSub type;
  try {
    return type.deserialize(&payload, &out);
  } catch (...) {
    return false;  // Fast DDS drops such a sample the same way
  }
}

void check(bool ok, const std::string& why) {
  if (!ok && why.empty()) __builtin_trap();  // a refusal names its reason
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::uint8_t which = data[0] % 7;
  ++data;
  --size;
  using namespace suspension;
  std::string why;
  switch (which) {
    case 0: {
      SensorSample s;
      if (decode<SensorSamplePubSubType>(data, size, s)) (void)messages::from_wire(s);
      break;
    }
    case 1: {
      DamperCommand c;
      corner::ActuatorCommand out;
      if (decode<DamperCommandPubSubType>(data, size, c)) {
        const bool ok = messages::from_wire(c, out, why);
        check(ok, why);
        if (ok && !(std::isfinite(out.damping_demand_nspm) && out.damping_demand_nspm >= 0)) __builtin_trap();
      }
      break;
    }
    case 2: {
      SupervisorCommand c;
      corner::SupervisorDemand out;
      if (decode<SupervisorCommandPubSubType>(data, size, c)) check(messages::from_wire(c, out, why), why);
      break;
    }
    case 3: {
      VehicleMotion m;
      supervisor::VehicleMotionIn out;
      if (decode<VehicleMotionPubSubType>(data, size, m)) check(messages::from_wire(m, out, why), why);
      break;
    }
    case 4: {
      CornerState s;
      if (decode<CornerStatePubSubType>(data, size, s)) (void)messages::from_wire(s);
      break;
    }
    case 5: {
      CornerFault f;
      if (decode<CornerFaultPubSubType>(data, size, f)) {
        const auto report = messages::from_wire(f);
        if (report.faults.size() > 32) __builtin_trap();  // the topic's bound
      }
      break;
    }
    default: {
      VehicleFaultState h;
      (void)decode<VehicleFaultStatePubSubType>(data, size, h);
      break;
    }
  }
  return 0;
}
