#include "estimation/corner_estimator.h"

#include <algorithm>
#include <cmath>

namespace suspension::estimation {

std::unique_ptr<ParameterEstimator> make_parameter_estimator(const EstimatorSettings& c, double spring_stiffness_npm,
                                                             double dt_s) {
  const bool dsfi = c.algorithm == EstimationAlgorithm::kDsfi;
  const double p0 = c.initial_covariance;
  const double fc = c.filter_cutoff_hz;
  // The look-ahead less what the centred side fit already holds back.
  const int delay = static_cast<int>(std::lround(c.excitation_lookahead_s / dt_s)) -
                    static_cast<int>(std::lround(c.side_velocity_half_window_s / dt_s));
  const NoiseCompensationParams noise{c.noise_compensation, c.derivative_cutoff_hz};
  switch (c.damper_model) {
    case DamperModelKind::kLinear: {
      LinearDamperModel m{spring_stiffness_npm};
      if (dsfi) return std::make_unique<ModelEstimator<LinearDamperModel, true>>(m, p0, fc, dt_s, delay, noise);
      return std::make_unique<ModelEstimator<LinearDamperModel, false>>(m, p0, fc, dt_s, delay, noise);
    }
    case DamperModelKind::kNonlinear: {
      NonlinearDamperModel m{spring_stiffness_npm};
      if (dsfi) return std::make_unique<ModelEstimator<NonlinearDamperModel, true>>(m, p0, fc, dt_s, delay, noise);
      return std::make_unique<ModelEstimator<NonlinearDamperModel, false>>(m, p0, fc, dt_s, delay, noise);
    }
    case DamperModelKind::kPiecewiseSix:
      break;
  }
  PiecewiseDamperModel m{spring_stiffness_npm, c.breakpoint_v13_mps, c.breakpoint_v35_mps, c.breakpoint_v24_mps,
                         c.breakpoint_v46_mps};
  if (dsfi) return std::make_unique<ModelEstimator<PiecewiseDamperModel, true>>(m, p0, fc, dt_s, delay, noise);
  return std::make_unique<ModelEstimator<PiecewiseDamperModel, false>>(m, p0, fc, dt_s, delay, noise);
}

CornerEstimator::CornerEstimator(const CornerEstimatorParams& params)
    : params_(params),
      estimator_(make_parameter_estimator(params.settings, params.spring_stiffness_npm, params.dt_s)),
      deflection_filter_(params.settings.derivative_cutoff_hz, params.dt_s),
      body_filter_(params.settings.derivative_cutoff_hz, params.dt_s),
      wheel_filter_(params.settings.derivative_cutoff_hz, params.dt_s),
      state_deflection_(params.settings.filter_cutoff_hz, params.dt_s),
      state_body_(params.settings.filter_cutoff_hz, params.dt_s),
      excitation_(
          {params.settings.min_speed_mps, params.settings.excitation_window_s, params.settings.min_body_accel_std_mps2,
           params.settings.min_deflection_std_m, standstill_excitation_params(params.settings)},
          params.dt_s),
      body_velocity_(params.settings.body_velocity_time_constant_s, params.dt_s),
      static_mass_(params.nominal_body_mass_kg, params.spring_stiffness_npm,
                   params.settings.static_mass_time_constant_s, params.dt_s),
      deflection_noise_(params.settings.noise_variance_time_constant_s, params.dt_s),
      accel_noise_(params.settings.noise_variance_time_constant_s, params.dt_s),
      damping_compression_(params.settings.settle_band, params.settings.settle_time_s),
      damping_rebound_(params.settings.settle_band, params.settings.settle_time_s),
      body_mass_(params.settings.settle_band, params.settings.settle_time_s),
      side_half_window_(static_cast<int>(std::lround(params.settings.side_velocity_half_window_s / params.dt_s))),
      recent_(static_cast<std::size_t>(2 * side_half_window_)),
      error_alpha_(1.0 - std::exp(-params.dt_s / 2.0)) {
  // The delay line (excitation_lookahead_s) and the side window, and ten
  // time constants of the regression filter for it to forget a stale state.
  idle_after_samples_ =
      std::lround(params.settings.excitation_lookahead_s / params.dt_s) + 2 * std::int64_t{side_half_window_} + 1;
  warmup_samples_ = std::lround(10.0 / (2.0 * M_PI * params.settings.filter_cutoff_hz) / params.dt_s);
  warm_samples_ = warmup_samples_;  // at the start the filters start with the signals, as they always did
  double sum_k2 = 0;
  for (int k = -side_half_window_; k <= side_half_window_; ++k) sum_k2 += static_cast<double>(k) * k;
  slope_norm_ = sum_k2 > 0 ? 1.0 / (sum_k2 * params.dt_s) : 0.0;
}

bool CornerEstimator::centre_sample(const RegressionSignals& newest, RegressionSignals& centre) {
  recent_.push(newest);
  const auto m = static_cast<std::size_t>(side_half_window_);
  centre = recent_.at_age(m);
  if (m == 0) return true;
  // The least-squares slope of D over ages 2m..0 about the centre (age m):
  // sum_k k D(age m - k) / (dt sum k^2).
  double slope = 0;
  for (int k = -side_half_window_; k <= side_half_window_; ++k) {
    slope += k * recent_.at_age(static_cast<std::size_t>(side_half_window_ - k)).deflection_m;
  }
  centre.side_velocity_mps = slope * slope_norm_;
  return recent_.full();
}

void CornerEstimator::step(double body_accel_mps2, double wheel_accel_mps2, double deflection_m, double speed_mps,
                           double t_s, bool blocked) {
  const auto& c = params_.settings;
  deflection_filter_.step(deflection_m);
  body_filter_.step(body_accel_mps2);
  if (std::isfinite(wheel_accel_mps2)) wheel_filter_.step(wheel_accel_mps2);
  body_velocity_.update(body_accel_mps2);
  if (c.static_mass_estimate) static_mass_.update(deflection_m);
  if (c.noise_compensation) {
    deflection_noise_.update(deflection_m);
    accel_noise_.update(c.use_wheel_accel ? wheel_accel_mps2 : body_accel_mps2);
    estimator_->set_noise_variances(deflection_noise_.variance(), accel_noise_.variance());
  }

  RegressionSignals fast;
  fast.deflection_m = deflection_filter_.value();
  fast.deflection_velocity_mps = deflection_filter_.derivative();
  fast.deflection_accel_mps2 = deflection_filter_.second_derivative();
  // (4.4): zB'' = zW'' - D'' when the wheel accelerometer is used instead.
  fast.body_accel_mps2 = c.use_wheel_accel ? wheel_filter_.value() - fast.deflection_accel_mps2 : body_filter_.value();
  fast.body_accel_per_deflection_accel = c.use_wheel_accel ? -1.0 : 0.0;

  state_deflection_.step(deflection_m);
  state_body_.step(body_accel_mps2);

  // The sample side_velocity_half_window_s ago, with the centred slope of D
  // around it deciding its side and whether the damper sticks there (where
  // F0 sign(Ddot) does not hold). The fast Ddot's noise (0.03 m/s for
  // 0.2 mm of deflection noise) would put low-velocity samples on the
  // wrong side and let them through the stick test at random: those are
  // the body-mode samples that separate mB from dB at stiff settings.
  RegressionSignals s;
  const bool filled = centre_sample(fast, s);
  if (std::abs(s.side_velocity()) < c.stick_velocity_mps) last_stick_s_ = t_s;
  const bool sticking = t_s - last_stick_s_ < c.stick_hold_s;
  blocked_samples_ = blocked ? blocked_samples_ + 1 : 0;
  if (blocked_samples_ > idle_after_samples_) {
    warm_samples_ = 0;  // idle: every sample in the line is withheld already
  } else {
    if (warm_samples_ < warmup_samples_) ++warm_samples_;
    estimator_->filter(s, filled && !sticking && !blocked && warm_samples_ >= warmup_samples_);
  }
  out_.excitation = excitation_.update(state_body_.value(), state_deflection_.value(), speed_mps, blocked);
  out_.excited = excitation_.excited();
  // The excitation now, the sample's own flags from when it was taken
  // (excitation_lookahead_s ago).
  if (out_.excitation == Excitation::kOk && estimator_->usable()) {
    // Wind-up guard: forget only while every direction keeps information.
    const double forgetting = estimator_->min_information() < c.min_information ? 1.0 : c.forgetting_factor;
    estimator_->update(forgetting);
    ++out_.updates;
    const double e = estimator_->last_error();
    error_variance_ += error_alpha_ * (e * e - error_variance_);
  }

  out_.parameters = estimator_->physical();
  out_.body_mass_static_kg = c.static_mass_estimate ? static_mass_.mass_kg() : kUnknown;
  out_.body_mass_std_kg = estimator_->body_mass_std_kg(error_variance_);
  out_.body_mass_fused_kg = out_.updates > 0 ? fuse(out_.parameters.body_mass_kg, out_.body_mass_std_kg,
                                                    out_.body_mass_static_kg, static_mass_.std_kg())
                                             : out_.body_mass_static_kg;
  damping_compression_.update(out_.parameters.damping_compression_nspm, t_s);
  damping_rebound_.update(out_.parameters.damping_rebound_nspm, t_s);
  body_mass_.update(out_.body_mass_fused_kg, t_s);
  out_.damping_settled = out_.updates > 0 && damping_compression_.settled() && damping_rebound_.settled();
  out_.damping_compression_settled_at_s = damping_compression_.settled_at_s();
  out_.damping_rebound_settled_at_s = damping_rebound_.settled_at_s();
  out_.body_mass_settled = body_mass_.settled();
  out_.body_mass_settled_at_s = body_mass_.settled_at_s();
  out_.deflection_m = state_deflection_.value();
  out_.deflection_velocity_mps = state_deflection_.derivative();
  out_.deflection_accel_mps2 = state_deflection_.second_derivative();
  out_.body_accel_mps2 = state_body_.value();
  out_.body_velocity_mps = body_velocity_.velocity_mps();
}

CornerEstimatorSnapshot CornerEstimator::snapshot(double t_s) const {
  CornerEstimatorSnapshot snapshot;
  snapshot.corner_id = params_.corner_id;
  snapshot.damper_model = damper_model_name(params_.settings.damper_model);
  snapshot.spring_stiffness_npm = params_.spring_stiffness_npm;
  snapshot.static_mean_deflection_m = static_mass_.mean_deflection_m();
  snapshot.updates = out_.updates;
  snapshot.saved_at_s = t_s;
  snapshot.estimator = estimator_->save();
  return snapshot;
}

bool CornerEstimator::restore(const CornerEstimatorSnapshot& snapshot, std::string& why) {
  if (snapshot.format_version != CornerEstimatorSnapshot::kFormatVersion) {
    why = "unknown snapshot format " + std::to_string(snapshot.format_version);
    return false;
  }
  if (snapshot.corner_id != params_.corner_id) {
    why = "snapshot is of corner '" + snapshot.corner_id + "', not '" + params_.corner_id + "'";
    return false;
  }
  const std::string model(damper_model_name(params_.settings.damper_model));
  if (snapshot.damper_model != model) {
    why = "snapshot is of model " + snapshot.damper_model + ", configured " + model;
    return false;
  }
  if (std::abs(snapshot.spring_stiffness_npm - params_.spring_stiffness_npm) > 1e-9 * params_.spring_stiffness_npm) {
    why = "snapshot was learned with cB " + std::to_string(snapshot.spring_stiffness_npm) + " N/m";
    return false;
  }
  if (!estimator_->restore(snapshot.estimator, why)) return false;
  static_mass_.set_mean_deflection(snapshot.static_mean_deflection_m);
  out_.updates = snapshot.updates;
  out_.parameters = estimator_->physical();
  return true;
}

}  // namespace suspension::estimation
