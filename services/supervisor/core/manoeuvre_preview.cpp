#include "supervisor/core/manoeuvre_preview.h"

#include <algorithm>
#include <cmath>

namespace suspension::supervisor {
namespace {

double ahead(double measured, double target, double preview_s, double time_constant_s) {
  if (!(time_constant_s > 0.0) || !(preview_s > 0.0) || !std::isfinite(target)) return measured;
  return measured + std::min(1.0, preview_s / time_constant_s) * (target - measured);
}

}  // namespace

ManoeuvreAccels preview_manoeuvre(const ManoeuvrePreviewParams& p, const VehicleMotionIn& motion) {
  ManoeuvreAccels out{motion.longitudinal_accel_mps2, motion.lateral_accel_mps2};
  // Below walking pace the steering says little about the lateral
  // acceleration (and v^2 / l nothing at all).
  const double v = motion.speed_mps;
  if (std::isfinite(v) && std::abs(v) > 2.0 && std::isfinite(motion.steering_angle_rad) && p.wheelbase_m > 0) {
    const double target = v * v * motion.steering_angle_rad / p.wheelbase_m;
    out.lateral_mps2 = ahead(motion.lateral_accel_mps2, target, p.preview_s, p.lateral_time_constant_s);
  }
  // The brake's target while it is applied or released (pressure 0, the
  // car still decelerating); the drive's is not published, so accelerating
  // stays as measured.
  const double pressure = motion.brake_pressure_pa;
  if (std::isfinite(pressure) && (pressure > 0.0 || motion.longitudinal_accel_mps2 < 0.0)) {
    const double target = -p.deceleration_per_brake_pressure_mps2ppa * pressure;
    out.longitudinal_mps2 = ahead(motion.longitudinal_accel_mps2, target, p.preview_s, p.longitudinal_time_constant_s);
  }
  return out;
}

}  // namespace suspension::supervisor
