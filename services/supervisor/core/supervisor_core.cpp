#include "supervisor/core/supervisor_core.h"

namespace suspension::supervisor {

SupervisorCore::SupervisorCore(const config::VehicleConfig& vehicle)
    : period_s_(1.0 / vehicle.dds().supervisor_rate_hz()),
      demands_(static_cast<std::size_t>(vehicle.corner_size())) {}

const std::vector<CornerDemandOut>& SupervisorCore::step(std::int64_t /*time_ns*/) { return demands_; }

}  // namespace suspension::supervisor
