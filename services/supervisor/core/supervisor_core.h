#pragma once
// The supervisor's logic: modal body estimate, roll/pitch coordination,
// fault aggregation (ARCHITECTURE.md). It grows with the distributed-system
// issue; today it asks nothing of the corners and runs the vehicle-level
// parameter estimator (common/estimation/vehicle_estimator.h) on every
// corner's samples, which a corner alone cannot do free of the body's
// coupling.

#include "estimation/vehicle_estimator.h"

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

  // Every sample: the corners' body accelerations and deflections (in
  // configuration order; NaN where a corner's sample is missing or invalid,
  // which withholds the update) and the vehicle's motion.
  void observe_samples(const double* body_accel_mps2, const double* deflection_m, double longitudinal_accel_mps2,
                       double lateral_accel_mps2, double speed_mps, double t_s);

  const estimation::VehicleEstimates& vehicle_estimates() const { return vehicle_estimator_.estimates(); }
  // Body mass each corner carries at rest: distributed by the static load
  // change each corner shows (mean deflection through its spring and bar,
  // exact with every corner's deflection at hand) and scaled to the
  // dynamically estimated total mass. NaN before the first update.
  double corner_body_mass_kg(int corner) const;

  double period_s() const { return period_s_; }

 private:
  double period_s_;
  std::vector<CornerDemandOut> demands_;
  estimation::VehicleEstimator vehicle_estimator_;
  std::vector<double> nominal_corner_masses_kg_;
  double nominal_mass_kg_;
  double static_alpha_;
  std::vector<double> mean_deflection_m_;  // static part, low-passed
};

}  // namespace suspension::supervisor
