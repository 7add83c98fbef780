#pragma once
// How much of the commanded damping the damper really delivers (fading, a
// worn damper), for the parameter-feedback level of Fig. 12. While a
// semi-active valve moves every sample the estimator's constant-dB model
// (4.1) does not apply, but the corner knows what it commanded: with the
// valve's nominal dead time and lag it predicts the commanded damping now,
// d_c(t), and regresses the observed suspension force on it,
//   F = s d_c Ddot + F0 sign(Ddot)   ->  theta = [s, F0]
// with RLS and forgetting (no update while the damper may stick). s = 1 for
// a healthy damper; the realisation then commands d / s.

#include "dynamics/lag.h"
#include "estimation/rls.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace suspension::control {

struct FadeEstimatorParams {
  double dt_s = 0.001;
  double valve_time_constant_s = 0.008;
  double valve_dead_time_s = 0.002;
  double initial_damping_nspm = 1500;
  double forgetting_factor = 0.9999;
  double min_deflection_velocity_mps = 0.02;  // below this the damper may stick
  // Plausible range of s: a damper wears, it does not grow stronger; an
  // estimate above 1 is the regression's error and is not compensated.
  double min_fade = 0.5, max_fade = 1.0;
  // Below this the fade is compensated; above, 1 (the estimate's own
  // scatter is +-10 %, and compensating scatter feeds back on itself).
  double deadband = 0.85;
  // Commands at the valve's limits say nothing about its scale.
  double damping_min_nspm = 100, damping_max_nspm = 5000;
  // The regression is biased by what the rest of the body passes to this
  // corner (a few per cent to 10 %, fixed for a given car): s is judged
  // against the value learned over the first reference_updates updates,
  // the fault-free reference (a snapshot would carry it across restarts).
  double reference_updates = 4000;
};

class FadeEstimator {
 public:
  FadeEstimator() = default;
  explicit FadeEstimator(const FadeEstimatorParams& params)
      : params_(params),
        dead_time_(params.valve_dead_time_s, params.dt_s, params.initial_damping_nspm),
        lag_(params.valve_time_constant_s, params.dt_s, params.initial_damping_nspm),
        rls_(params.forgetting_factor, 1.0) {
    Eigen::Vector2d theta(1.0, 0.0);
    rls_.set_state(theta, Eigen::Matrix2d::Identity());
  }

  // The damping commanded at this sample, and the observed force and Ddot.
  void update(double commanded_damping_nspm, double suspension_force_n, double ddot_mps) {
    const double predicted = lag_.step(dead_time_.step(commanded_damping_nspm));
    if (std::abs(ddot_mps) < params_.min_deflection_velocity_mps || !std::isfinite(suspension_force_n)) return;
    const double margin = 0.02 * (params_.damping_max_nspm - params_.damping_min_nspm);
    if (commanded_damping_nspm < params_.damping_min_nspm + margin ||
        commanded_damping_nspm > params_.damping_max_nspm - margin) {
      return;
    }
    // Scaled regressors keep the covariance well conditioned: s ~ 1, F0 ~ 100 N.
    const Eigen::Vector2d psi(predicted * ddot_mps / kForceScale, (ddot_mps > 0 ? 1.0 : -1.0) * 0.1);
    // Wind-up guard: forget only while the covariance stays below its start
    // (poorly excited stretches would otherwise blow it up, and the next
    // samples would throw the estimate anywhere).
    const double forgetting = rls_.covariance().trace() < 2.0 ? params_.forgetting_factor : 1.0;
    rls_.update(psi, suspension_force_n / kForceScale, forgetting);
    ++updates_;
    if (reference_ <= 0 && static_cast<double>(updates_) >= params_.reference_updates && rls_.estimate()[0] > 0.1) {
      reference_ = rls_.estimate()[0];
    }
  }
  // Realised / commanded damping against the reference (1 until the
  // reference is learned).
  double fade() const {
    if (reference_ <= 0) return 1.0;
    const double s = rls_.estimate()[0] / reference_;
    if (s > params_.deadband) return 1.0;
    return std::clamp(s, params_.min_fade, params_.max_fade);
  }
  double reference() const { return reference_; }
  // A new load changes the regression's bias: learn the reference again
  // (fade reads 1 meanwhile).
  void relearn_reference() {
    reference_ = 0;
    updates_ = 0;
  }
  // The damping the valve realises now, by its nominal dynamics.
  double predicted_damping_nspm() const { return lag_.value(); }
  double friction_n() const { return rls_.estimate()[1] * 0.1 * kForceScale; }
  double raw_fade() const { return rls_.estimate()[0]; }
  std::uint64_t updates() const { return updates_; }

 private:
  static constexpr double kForceScale = 1000.0;
  FadeEstimatorParams params_;
  dynamics::DeadTime dead_time_;
  dynamics::FirstOrderLag lag_;
  estimation::Rls<2> rls_;
  std::uint64_t updates_ = 0;
  double reference_ = 0;
};

}  // namespace suspension::control
