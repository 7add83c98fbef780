#include "control/corner_controller.h"

#include <algorithm>
#include <cmath>

namespace suspension::control {

namespace {

FadeEstimatorParams fade_params(const CornerControllerParams& p) {
  FadeEstimatorParams f;
  f.dt_s = p.dt_s;
  f.valve_time_constant_s = p.valve_time_constant_s;
  f.valve_dead_time_s = p.valve_dead_time_s;
  f.initial_damping_nspm = p.settings.passive_damping_nspm;
  f.forgetting_factor = p.settings.fade_forgetting_factor;
  f.damping_min_nspm = p.damper.damping_min_nspm;
  f.damping_max_nspm = p.damper.damping_max_nspm;
  return f;
}

}  // namespace

CornerController::CornerController(const CornerControllerParams& params)
    : params_(params),
      observer_(params.observer),
      damper_(params.damper, params.settings.passive_damping_nspm),
      predictive_({params.settings.realisation_horizon_s, params.settings.realisation_rate_weight_m2ps2,
                   params.valve_time_constant_s, params.valve_dead_time_s, params.dt_s}),
      spring_(params.spring),
      command_filter_(params.settings.command_filter_time_constant_s, params.dt_s,
                      params.settings.passive_damping_nspm),
      fade_(fade_params(params)),
      deflection_mean_alpha_(1.0 - std::exp(-params.dt_s / params.settings.deflection_mean_time_constant_s)),
      adaptive_(params.settings.kind == ControllerKind::kAdaptiveLq) {
  adaptation_.design_body_mass_kg = params.design.body_mass_kg;
  adaptation_.design_damping_nspm = params.design.damping_nspm;
  if (uses_lq(params.settings.kind)) {
    LqWeights w{params.settings.lq_weight_body_accel, params.settings.lq_weight_tyre_load,
                params.settings.lq_weight_deflection, params.settings.lq_weight_force};
    design_ = design_lq(params.design, w, params.dt_s);
    current_gain_ = previous_gain_ = design_.gain;
  }
}

void CornerController::set_base_damping(double damping_nspm) {
  params_.settings.passive_damping_nspm = damping_nspm;
  params_.design.damping_nspm = damping_nspm;
  damper_.damping(damping_nspm);
}

Eigen::Matrix<double, 1, 4> CornerController::gain(double t_s) const {
  const double blend = params_.settings.adaptation_blend_s;
  if (adaptation_.last_redesign_s < 0 || blend <= 0) return current_gain_;
  const double share = std::clamp((t_s - adaptation_.last_redesign_s) / blend, 0.0, 1.0);
  return previous_gain_ + share * (current_gain_ - previous_gain_);
}

bool CornerController::redesign(double body_mass_kg, double damping_nspm, double t_s) {
  QuarterCarDesignParams d = params_.design;
  d.body_mass_kg = body_mass_kg;
  d.damping_nspm = damping_nspm;
  LqWeights w{params_.settings.lq_weight_body_accel, params_.settings.lq_weight_tyre_load,
              params_.settings.lq_weight_deflection, params_.settings.lq_weight_force};
  const LqDesign next = design_lq(d, w, params_.dt_s);
  ObserverParams o = params_.observer;
  o.body_mass_kg = body_mass_kg;
  if (!next.ok) {
    ++adaptation_.failed_redesigns;
    return false;
  }
  SuspensionObserver candidate = observer_;
  if (!candidate.redesign(o)) {
    ++adaptation_.failed_redesigns;
    return false;
  }
  // Bumpless: blend from the gain in use now to the new one; the observer
  // keeps its state, only its gain changes.
  previous_gain_ = gain(t_s);
  current_gain_ = next.gain;
  design_ = next;
  observer_ = candidate;
  adaptation_.design_body_mass_kg = body_mass_kg;
  adaptation_.design_damping_nspm = damping_nspm;
  adaptation_.last_redesign_s = t_s;
  ++adaptation_.redesigns;
  return true;
}

void CornerController::adapt(const ControlInputs& in, double t_s) {
  if (t_s < next_adaptation_s_) return;
  next_adaptation_s_ = t_s + params_.settings.adaptation_period_s;
  const double threshold = params_.settings.adaptation_threshold;
  double mass = adaptation_.design_body_mass_kg;
  if (std::isfinite(in.body_mass_estimate_kg) && in.body_mass_estimate_kg > 0) mass = in.body_mass_estimate_kg;
  // An active corner's passive damper is part of the plant: a fading one
  // changes the design model. A semi-active one is compensated instead.
  double damping = params_.design.damping_nspm;
  if (params_.active_fitted && params_.settings.fade_compensation) damping *= fade_.fade();
  const bool mass_moved =
      std::abs(mass - adaptation_.design_body_mass_kg) > threshold * adaptation_.design_body_mass_kg;
  const bool damping_moved =
      std::abs(damping - adaptation_.design_damping_nspm) > threshold * adaptation_.design_damping_nspm;
  if (mass_moved || damping_moved) {
    if (redesign(mass, damping, t_s) && mass_moved) fade_.relearn_reference();
  }
}

double CornerController::feedback_force(const ObservedStates& s) const {
  using K = ControllerKind;
  const auto& c = params_.settings;
  const double sky = -c.skyhook_damping_nspm * s.body_velocity_mps;
  const double ground = c.groundhook_damping_nspm * s.wheel_velocity_mps;
  switch (c.kind) {
    case K::kSkyhook:
      return sky;
    case K::kGroundhook:
      return ground;
    case K::kHybrid:
      return c.hybrid_sky_share * sky + (1 - c.hybrid_sky_share) * ground;
    case K::kLq:
    case K::kAdaptiveLq: {
      const Eigen::Vector4d x(-s.deflection_m, s.body_velocity_mps, s.tyre_deflection_m, s.wheel_velocity_mps);
      const double u = -(gain(t_s_) * x)(0, 0);
      return params_.design.damping_nspm * s.deflection_velocity_mps + u;
    }
    case K::kSkyhookOnOff:  // realised as a damping switch below
    case K::kPassive:
      break;
  }
  return params_.design.damping_nspm * s.deflection_velocity_mps;
}

ControlOutputs CornerController::step(const ControlInputs& in, double t_s) {
  t_s_ = t_s;
  ControlOutputs out;
  // The design model lives about the static equilibrium: a load change or
  // a manoeuvre moves the deflection's mean, and feedback on that offset
  // would ask the damper for a constant force it cannot give. The slow
  // mean is removed (roll and pitch are the supervisor's).
  if (!deflection_mean_initialised_) {
    deflection_mean_m_ = in.deflection_m;
    deflection_mean_initialised_ = true;
  }
  deflection_mean_m_ += deflection_mean_alpha_ * (in.deflection_m - deflection_mean_m_);
  const double deflection_m = in.deflection_m - deflection_mean_m_;
  observer_.step(deflection_m, in.body_accel_mps2);
  const ObservedStates now = observer_.states();
  states_ = observer_.predicted_states(params_.settings.prediction_horizon_s, fade_.predicted_damping_nspm());
  // The force through the suspension, straight from the sensors (5.1): the
  // observer's F is smoothed, and a smoothed force would read as fading.
  const double measured_force_n =
      adaptation_.design_body_mass_kg * in.body_accel_mps2 - params_.design.spring_npm * deflection_m;
  if (adaptive_) adapt(in, t_s);
  const bool compensate = adaptive_ && params_.settings.fade_compensation && params_.semi_active;
  out.fade = compensate ? fade_.fade() : 1.0;

  const double base = params_.design.damping_nspm;
  const double ddot = states_.deflection_velocity_mps;
  if (in.fail_safe) {
    out.damping_nspm = damper_.damping(in.fail_safe_damping_nspm);
    command_filter_.reset(out.damping_nspm);  // at once, not filtered
    out.desired_force_n = out.damping_nspm * ddot;
    if (params_.active_fitted) out.active_force_n = 0;
    if (params_.spring_fitted) out.spring_stiffness_npm = spring_.stiffness_for_gain(0);
    fade_.update(out.damping_nspm, measured_force_n, now.deflection_velocity_mps);
    return out;
  }

  // A PASSIVE corner holds its setting (diagnosis, tests, the passive
  // reference): only the supervisor's floor and fail-safe reach it.
  const double supervisor_force_n = params_.settings.kind == ControllerKind::kPassive ? 0.0 : in.supervisor_force_n;
  out.desired_force_n = feedback_force(states_) + supervisor_force_n;
  const double extra = out.desired_force_n - base * ddot;  // dFu
  if (params_.active_fitted) {
    out.active_force_n = clip_active_force(extra, params_.active_force_limit_n);
    out.damping_nspm = damper_.damping(base, out.fade);
  } else if (params_.spring_fitted && params_.semi_active) {
    // Fig. 10: deflection-dependent to the spring, the rest to the damper.
    double spring_part = 0;
    if (uses_lq(params_.settings.kind)) {
      const double k_deflection = gain(t_s)(0, 0);  // dFu = -K1 (zB - zW) = K1 D
      out.spring_stiffness_npm = spring_.stiffness_for_gain(k_deflection);
      spring_part = (out.spring_stiffness_npm - params_.spring.nominal_npm) * states_.deflection_m;
    } else {
      out.spring_stiffness_npm = spring_.stiffness_for_gain(0);
    }
    out.damping_nspm = damper_.damping_for_force(out.desired_force_n - spring_part, ddot, out.fade);
  } else if (params_.spring_fitted) {
    out.spring_stiffness_npm = spring_.stiffness_for_force(extra, states_.deflection_m);
    out.damping_nspm = base;
  } else if (params_.settings.kind == ControllerKind::kSkyhookOnOff) {
    const bool on = states_.body_velocity_mps * ddot < 0;
    out.damping_nspm =
        damper_.damping(on ? params_.damper.damping_max_nspm : params_.damper.damping_min_nspm, out.fade);
    if (supervisor_force_n != 0) out.damping_nspm = damper_.damping_for_force(out.desired_force_n, ddot, out.fade);
  } else if (predictive_.enabled() && params_.settings.kind != ControllerKind::kPassive) {
    // Over the valve's horizon, from the states now (the horizon is the
    // prediction), in realised damping: the valve's nominal output times
    // the fade it is compensated for.
    const double fade = out.fade > 0 ? out.fade : 1.0;
    const double wanted = predictive_.damping(
        observer_.params(), now, fade * fade_.predicted_damping_nspm(), fade * damper_.last_damping_nspm(),
        [&](const ObservedStates& s) { return feedback_force(s) + supervisor_force_n; });
    out.damping_nspm = damper_.damping(wanted, out.fade);
  } else {
    out.damping_nspm = damper_.damping_for_force(out.desired_force_n, ddot, out.fade);
  }
  if (std::isfinite(in.supervisor_damping_nspm)) {
    out.damping_nspm = damper_.damping(std::max(out.damping_nspm * out.fade, in.supervisor_damping_nspm), out.fade);
  }
  // Sample-to-sample jitter of (5.4) (noise in Ddot near its zero crossings)
  // is faster than any valve follows; a short low-pass keeps the switching
  // and drops the jitter. It averages values inside the range: no limit
  // can be crossed.
  out.damping_nspm = command_filter_.step(out.damping_nspm);
  fade_.update(out.damping_nspm, measured_force_n, now.deflection_velocity_mps);
  return out;
}

}  // namespace suspension::control
