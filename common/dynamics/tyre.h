#pragma once
// Tyre: a linear spring (optionally with damping) that cannot pull. The
// dynamic load Fz_dyn = cW (r - zW) + dW (r' - zW') is floored at -Fz_stat:
// below that the wheel has left the road and the tyre carries nothing.

#include "dynamics/road_input.h"

namespace suspension::dynamics {

struct Tyre {
  double stiffness_npm = 200000;
  double damping_nspm = 0;

  struct Force {
    double dynamic_n;  // Fz_dyn, positive = more load than static
    bool lifted;
  };

  Force force(const RoadInput& road, double wheel_m, double wheel_velocity_mps, double static_load_n) const {
    const double dynamic =
        stiffness_npm * (road.height_m - wheel_m) + damping_nspm * (road.rate_mps - wheel_velocity_mps);
    if (static_load_n + dynamic < 0.0) return {-static_load_n, true};
    return {dynamic, false};
  }
};

}  // namespace suspension::dynamics
