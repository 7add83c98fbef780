#pragma once
// The supervisor's logic: modal body estimate, roll/pitch coordination,
// fault aggregation (ARCHITECTURE.md). It grows with the distributed-system
// issue; today it is the composition point and asks nothing of the corners.

#include "suspension/vehicle_config.pb.h"

#include <cstdint>
#include <vector>

namespace suspension::supervisor {

struct CornerDemandOut {
  double force_demand_n = 0;
  bool fail_safe = false;
};

class SupervisorCore {
 public:
  explicit SupervisorCore(const config::VehicleConfig& vehicle);

  // One supervisor tick at vehicle time `time_ns`; one demand per configured
  // corner, in configuration order.
  const std::vector<CornerDemandOut>& step(std::int64_t time_ns);

  double period_s() const { return period_s_; }

 private:
  double period_s_;
  std::vector<CornerDemandOut> demands_;
};

}  // namespace suspension::supervisor
