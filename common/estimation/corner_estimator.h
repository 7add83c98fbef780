#pragma once
// The corner's estimator, every sample: a fast state-variable filter
// differentiates D (and smooths zB'', zW'' alike); the damper model's
// regressor psi and output y (4.1)/(4.4) are built from these, nonlinear
// terms included, and every column then passes the same regression filter,
// so that the filter cancels in y = psi^T theta exactly (filtering Ddot
// first and taking its sign after would not). The excitation indicator
// gates a DSFI or RLS update; the static-deflection mass source is fused
// with the dynamic one; body velocity for the controller; settling of each
// estimate. Bounded time, no allocation per sample.

#include "estimation/body_velocity.h"
#include "estimation/delay_line.h"
#include "estimation/estimator_settings.h"
#include "estimation/excitation.h"
#include "estimation/parameter_estimator.h"
#include "estimation/settle_tracker.h"
#include "estimation/state_variable_filter.h"
#include "estimation/static_mass.h"
#include "estimation/white_noise_variance.h"

#include <cstdint>
#include <memory>
#include <string>

namespace suspension::estimation {

struct CornerEstimatorParams {
  EstimatorSettings settings;  // algorithm, model, forgetting, filters, gates
  double dt_s = 0.001;
  double spring_stiffness_npm = 20000;  // cB, known in (4.1)
  double nominal_body_mass_kg = 350;    // static share, for the static source
  std::string corner_id;
};

struct CornerEstimates {
  PhysicalEstimate parameters;  // from the dynamic estimator
  double body_mass_fused_kg = kUnknown;
  double body_mass_static_kg = kUnknown;
  double body_mass_std_kg = kUnknown;
  Excitation excitation = Excitation::kLow;
  bool excited = false;  // signals excited and moving, updates withheld or not
  std::uint64_t updates = 0;
  // settling (SettleTracker) of damping per side and of the body mass
  bool damping_settled = false;
  double damping_compression_settled_at_s = kUnknown;
  double damping_rebound_settled_at_s = kUnknown;
  bool body_mass_settled = false;
  double body_mass_settled_at_s = kUnknown;
  // filtered states
  double deflection_m = 0, deflection_velocity_mps = 0, deflection_accel_mps2 = 0;
  double body_accel_mps2 = 0;    // filtered
  double body_velocity_mps = 0;  // drift-free integral of the raw zB''
};

// What a corner's estimator has learned, for a restart: restored only into
// an estimator of the same corner, model and spring (the node keeps it in a
// file, services/corner/snapshot).
struct CornerEstimatorSnapshot {
  static constexpr std::uint32_t kFormatVersion = 1;
  std::uint32_t format_version = kFormatVersion;
  std::string corner_id;
  std::string damper_model;         // damper_model_name()
  double spring_stiffness_npm = 0;  // the known cB it was learned with
  double static_mean_deflection_m = 0;
  std::uint64_t updates = 0;
  double saved_at_s = 0;  // vehicle time
  ParameterEstimatorState estimator;

  bool operator==(const CornerEstimatorSnapshot&) const = default;
};

class CornerEstimator {
 public:
  explicit CornerEstimator(const CornerEstimatorParams& params);

  // One sample of the corner's sensors (NaN wheel_accel when not fitted);
  // speed NaN when unknown; `blocked` withholds updates (a suspected fault).
  void step(double body_accel_mps2, double wheel_accel_mps2, double deflection_m, double speed_mps, double t_s,
            bool blocked = false);

  const CornerEstimates& estimates() const { return out_; }
  double damper_force(double v) const { return estimator_->damper_force(v); }
  // The algorithm itself, for what is not needed every sample (its
  // condition number, at the state rate).
  const ParameterEstimator& estimator() const { return *estimator_; }
  const ExcitationIndicator& excitation() const { return excitation_; }

  CornerEstimatorSnapshot snapshot(double t_s) const;
  // Restores a snapshot if it matches this estimator; otherwise says why
  // and leaves the estimator as it was.
  bool restore(const CornerEstimatorSnapshot& snapshot, std::string& why);

 private:
  // Stores the newest fast signals and gives the sample half a side window
  // ago with its centred side velocity; false until the window is full.
  bool centre_sample(const RegressionSignals& newest, RegressionSignals& centre);

  CornerEstimatorParams params_;
  std::unique_ptr<ParameterEstimator> estimator_;
  StateVariableFilter deflection_filter_, body_filter_, wheel_filter_;  // fast: regressor signals
  StateVariableFilter state_deflection_, state_body_;                   // regression bandwidth: states, gating
  ExcitationIndicator excitation_;
  BodyVelocityEstimator body_velocity_;
  StaticMassEstimator static_mass_;
  // The sensors' white noise, for the errors-in-variables compensation:
  // deflection, and the accelerometer zB'' comes from.
  WhiteNoiseVariance deflection_noise_, accel_noise_;
  SettleTracker damping_compression_, damping_rebound_, body_mass_;
  // The fast signals of the last 2 m + 1 samples, for the centred slope of
  // D that decides the side of the sample m ago (side_velocity_half_window_s).
  int side_half_window_ = 0;
  DelayLine<RegressionSignals> recent_;
  double slope_norm_ = 0;  // 1 / (dt sum k^2)
  double error_variance_ = 0;
  double last_stick_s_ = -1e9;  // last time |Ddot| was in the stick band
  double error_alpha_;
  // Withheld from outside for longer than the delay line holds, the
  // parameter estimator's per-sample work (regressor, regression filters,
  // noise moments: most of a corner's step) is skipped; resumed, its first
  // warmup_samples_ settle the filters and the noise moments and teach
  // nothing. The default controllers move the valve, so this is the
  // corner's usual state.
  std::int64_t blocked_samples_ = 0;
  std::int64_t idle_after_samples_ = 0;
  std::int64_t warmup_samples_ = 0;
  std::int64_t warm_samples_ = 0;
  CornerEstimates out_;
};

std::unique_ptr<ParameterEstimator> make_parameter_estimator(const EstimatorSettings& settings,
                                                             double spring_stiffness_npm, double dt_s);

}  // namespace suspension::estimation
