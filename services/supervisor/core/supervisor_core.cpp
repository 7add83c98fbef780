#include "supervisor/core/supervisor_core.h"

#include "config/vehicle_config.h"
#include "dynamics/vehicle_params.h"

#include <cmath>
#include <vector>

namespace suspension::supervisor {
namespace {

estimation::VehicleEstimatorParams vehicle_estimator_params(const config::VehicleConfig& vehicle) {
  estimation::VehicleEstimatorParams p;
  for (const auto& c : vehicle.corner()) p.corners.push_back({c.x_m(), c.y_m(), c.spring_stiffness_npm()});
  for (const auto& bar : vehicle.anti_roll_bar()) {
    p.bars.push_back({*config::corner_index(vehicle, bar.left_corner()), *config::corner_index(vehicle, bar.right_corner()),
                      bar.stiffness_npm()});
  }
  const auto& e = vehicle.estimator();
  p.cog_height_m = vehicle.body().cog_height_m();
  p.dt_s = 1.0 / vehicle.sample_rate_hz();
  p.derivative_cutoff_hz = e.derivative_cutoff_hz();
  p.filter_cutoff_hz = e.filter_cutoff_hz();
  p.stick_velocity_mps = e.stick_velocity_mps();
  p.stick_hold_s = e.stick_hold_s();
  p.min_speed_mps = e.min_speed_mps();
  p.forgetting = e.vehicle_forgetting_factor();
  return p;
}

}  // namespace

SupervisorCore::SupervisorCore(const config::VehicleConfig& vehicle)
    : period_s_(1.0 / vehicle.dds().supervisor_rate_hz()),
      demands_(static_cast<std::size_t>(vehicle.corner_size())),
      vehicle_estimator_(vehicle_estimator_params(vehicle)),
      nominal_corner_masses_kg_(dynamics::corner_sprung_masses_kg(vehicle)),
      nominal_mass_kg_(vehicle.body().mass_kg()),
      static_alpha_(1.0 - std::exp(-1.0 / (vehicle.sample_rate_hz() * vehicle.estimator().static_mass_time_constant_s()))),
      mean_deflection_m_(static_cast<std::size_t>(vehicle.corner_size()), 0.0) {}

const std::vector<CornerDemandOut>& SupervisorCore::step(std::int64_t /*time_ns*/) { return demands_; }

void SupervisorCore::observe_samples(const double* body_accel_mps2, const double* deflection_m, double ax, double ay,
                                     double speed_mps, double t_s) {
  for (int i = 0; i < vehicle_estimator_.corner_count(); ++i) {
    if (!std::isfinite(body_accel_mps2[i]) || !std::isfinite(deflection_m[i])) return;
  }
  for (std::size_t i = 0; i < mean_deflection_m_.size(); ++i) {
    mean_deflection_m_[i] += static_alpha_ * (deflection_m[i] - mean_deflection_m_[i]);
  }
  vehicle_estimator_.step(body_accel_mps2, deflection_m, ax, ay, speed_mps, t_s);
}

double SupervisorCore::corner_body_mass_kg(int corner) const {
  const double mass = vehicle_estimator_.estimates().body_mass_kg;
  if (vehicle_estimator_.estimates().updates == 0 || !(mass > 0)) return std::nan("");
  // Static load change per corner: spring plus bar on the mean deflections.
  std::vector<double> change_n(mean_deflection_m_.size());
  estimation::spring_and_bar_forces(vehicle_estimator_.params(), mean_deflection_m_, change_n);
  double static_total = 0;
  for (std::size_t i = 0; i < change_n.size(); ++i) static_total += nominal_corner_masses_kg_[i] + change_n[i] / 9.81;
  const auto k = static_cast<std::size_t>(corner);
  const double static_share = nominal_corner_masses_kg_[k] + change_n[k] / 9.81;
  return static_share * mass / static_total;
}

}  // namespace suspension::supervisor
