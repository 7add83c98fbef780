#pragma once
// Road height under one tyre and its time derivative.

namespace suspension::dynamics {

struct RoadInput {
  double height_m = 0;
  double rate_mps = 0;  // d(height)/dt
};

}  // namespace suspension::dynamics
