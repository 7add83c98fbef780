#include "diagnosis/corner_diagnosis.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace suspension::diagnosis {
namespace {

// Isolation thresholds on the signature's relative changes (Table 4). The
// signature's own fault-free scatter on a class C road is about +-3 % for
// cB and dB and +-15 N for Fgl (forgetting 0.9995): these sit well above.
constexpr double kDampingChange = 0.15;
constexpr double kSpringChange = 0.06;
constexpr double kSmall = 0.08;
constexpr double kFrictionChangeN = 50;
constexpr double kGainChange = 0.12;
constexpr double kSlowConfirmS = 1.0;  // a signature must hold this long
constexpr double kForgetting = 0.9995;
constexpr double kStickVelocity = 0.02;
// A load is settling while the deflection's 0.5 s mean is this far from
// its 3 s mean; a load moving the static mass by this share re-learns.
constexpr double kLoadShiftM = 0.003;
constexpr double kRelearnMassChange = 0.05;
// A stuck channel's witness must move by this many of the channel's
// resolution steps, and by this many of its own noise's sigmas.
constexpr double kResolvedSteps = 4;
constexpr double kWitnessSigmas = 12;
constexpr double kQuietDeflectionStuckS = 0.5;

// The parity residual of a corner on a full car carries the other corners'
// forces and the anti-roll bar (about 1 m/s^2 RMS on class C against
// 0.02 m/s^2 of sensor noise): the mean test averages over 0.2 s.
EvaluatorParams evaluator_params(const CornerDiagnosisParams& p) {
  return {p.dt_s, p.config.learn_period_s(), p.config.threshold_sigma(), 0.2, 0.5, 0.1};
}

}  // namespace

CornerDiagnosisParams corner_diagnosis_params(const config::VehicleConfig& vehicle, int corner_index,
                                              double body_mass_kg) {
  const auto& corner = vehicle.corner(corner_index);
  CornerDiagnosisParams p;
  p.config = vehicle.diagnosis();
  p.corner_index = corner_index;
  p.dt_s = 1.0 / vehicle.sample_rate_hz();
  p.body_mass_kg = body_mass_kg;
  p.spring_npm = corner.spring_stiffness_npm();
  p.nominal_damping_nspm = vehicle.controller().passive_damping_nspm();
  const auto& s = corner.sensors();
  p.body_accel.full_scale = s.body_accel().full_scale_mps2();
  // A body's acceleration cannot jump by more than this between samples
  // (jerk 5000 m/s^3 at 1 kHz), nor the deflection by more than 3 m/s.
  p.body_accel.max_step = 5000 * p.dt_s;
  p.body_accel.stuck_samples = p.config.stuck_samples();
  p.deflection.full_scale = s.deflection().full_scale_m();
  p.deflection.max_step = 3.0 * p.dt_s;
  p.deflection.stuck_samples = p.config.stuck_samples();
  // A repeat of a channel whose noise does not dither its steps is stuck
  // only if the other channel moved meanwhile (signal_checks.h): by more
  // than a few of the repeating channel's steps, carried over through the
  // spring (zB'' ~ cB D / mB, (4.1)), and by more than its own noise moves
  // it over a long repeat (the extremes of a minute's filtered noise lie
  // about 9 sigma apart). The deflection witnesses the accelerometer at
  // once: this corner's force moves with it. The body's acceleration at a
  // corner also carries the other corners' forces (a rear board pitches the
  // front while its deflection holds at a turning point), so a repeating
  // deflection must also hold for half a second, a body's half period.
  const auto dithered = [](double noise, double step) { return noise > 0 && noise >= 0.5 * step; };
  p.body_accel.dithered = dithered(s.body_accel().noise_std_mps2(), s.body_accel().resolution_mps2());
  p.deflection.dithered = dithered(s.deflection().noise_std_m(), s.deflection().resolution_m());
  p.body_accel.quiet_stuck_samples = p.config.stuck_samples();
  p.deflection.quiet_stuck_samples =
      std::max(static_cast<std::uint32_t>(std::lround(kQuietDeflectionStuckS / p.dt_s)), p.config.stuck_samples());
  const double gain = MotionWitness::noise_gain(p.dt_s);
  const auto white = [](double noise, double step) { return std::sqrt(noise * noise + step * step / 12.0); };
  const double accel_per_deflection = p.spring_npm / body_mass_kg;
  p.body_accel.stuck_witness_range =
      std::max(kResolvedSteps * s.body_accel().resolution_mps2() / accel_per_deflection,
               kWitnessSigmas * gain * white(s.deflection().noise_std_m(), s.deflection().resolution_m()));
  p.deflection.stuck_witness_range =
      std::max(kResolvedSteps * s.deflection().resolution_m() * accel_per_deflection,
               kWitnessSigmas * gain * white(s.body_accel().noise_std_mps2(), s.body_accel().resolution_mps2()));
  return p;
}

CornerDiagnosis::CornerDiagnosis(const CornerDiagnosisParams& p)
    : params_(p),
      accel_check_(p.body_accel),
      deflection_check_(p.deflection),
      accel_witness_(p.body_accel.stuck_witness_range, p.dt_s),
      deflection_witness_(p.deflection.stuck_witness_range, p.dt_s),
      parity_({p.body_mass_kg, p.spring_npm, p.dt_s, 15.0}),
      evaluator_(evaluator_params(p)),
      fast_deflection_(100.0, p.dt_s),
      fast_accel_(100.0, p.dt_s),
      signature_estimator_(estimation::DiagnosisModel{p.body_mass_kg}, 1e9, 15.0, p.dt_s),
      excitation_alpha_(1 - std::exp(-p.dt_s / 2.0)),
      accel_alpha_(1 - std::exp(-p.dt_s / 2.0)),
      fast_alpha_(1 - std::exp(-p.dt_s / 0.5)),
      slow_alpha_(1 - std::exp(-p.dt_s / 3.0)),
      mass_kg_(p.body_mass_kg) {
  for (std::size_t i = 0; i < kTypes.size(); ++i) {
    const auto type = kTypes[i];
    const bool signal = type == config::SIGNAL_NAN || type == config::SIGNAL_RANGE || type == config::SIGNAL_RATE ||
                        type == config::SENSOR_STUCK || type == config::SAMPLE_GAP;
    // Signal symptoms are instantaneous: debounce them; the others are
    // already averaged by their tests.
    // The parity symptom is debounced too: a load settling shows in the
    // deflection's mean within a few tens of ms.
    const bool debounced = signal || type == config::PARITY_RESIDUAL;
    // The model-based findings confirm only where the configuration lets
    // them (corner_model_confirms); otherwise they stay suspected, hints.
    const double confirm_s = !signal && !p.config.corner_model_confirms()
                                 ? std::numeric_limits<double>::infinity()
                                 : (debounced ? std::max(p.config.confirm_time_s(), 0.03) : 0.0);
    faults_[i] = FaultState(type, confirm_s, p.config.heal_time_s());
  }
}

FaultState& CornerDiagnosis::state(config::FaultType type) {
  for (auto& f : faults_) {
    if (f.type() == type) return f;
  }
  return faults_.back();
}

const FaultState& CornerDiagnosis::fault(config::FaultType type) const {
  for (const auto& f : faults_) {
    if (f.type() == type) return f;
  }
  return faults_.back();
}

bool CornerDiagnosis::tested(config::FaultType type) const {
  switch (type) {
    case config::SIGNAL_NAN:
    case config::SIGNAL_RANGE:
    case config::SIGNAL_RATE:
    case config::SENSOR_STUCK:
    case config::SAMPLE_GAP:
      return true;
    case config::PARITY_RESIDUAL:
    case config::UNKNOWN_FAULT:
      return parity_tested_;
    default:
      return signature_tested_;
  }
}

bool CornerDiagnosis::fail_safe() const {
  for (const auto& f : faults_) {
    if (f.active() && reaction_of(f.type()) == Reaction::kFailSafe) return true;
  }
  return false;
}

void CornerDiagnosis::relearn(double body_mass_kg) {
  // The references belong to the old load: learn them again (faults keep
  // their states). Nothing here allocates.
  mass_kg_ = body_mass_kg;
  parity_ = ParityResidual({body_mass_kg, params_.spring_npm, params_.dt_s, 15.0});
  evaluator_ = ResidualEvaluator(evaluator_params(params_));
  signature_estimator_ = estimation::ModelEstimator<estimation::DiagnosisModel, true>(
      estimation::DiagnosisModel{body_mass_kg}, 1e9, 15.0, params_.dt_s);
  signature_updates_ = 0;
  reference_set_ = false;
  signature_ = Signature{};
  accel_count_ = 0;
  accel_mean_ref_ = accel_mean_m2_ = 0;
  ++relearns_;
}

void CornerDiagnosis::update_signature(const DiagnosisInputs& in, double deflection_m, double t_s) {
  fast_deflection_.step(deflection_m);
  fast_accel_.step(in.body_accel_mps2);
  estimation::RegressionSignals s;
  s.deflection_m = fast_deflection_.value();
  s.deflection_velocity_mps = fast_deflection_.derivative();
  s.body_accel_mps2 = fast_accel_.value();
  s.damping_ratio = in.damping_nspm / params_.nominal_damping_nspm;
  signature_estimator_.filter(s, true);
  if (in.excited && std::abs(s.deflection_velocity_mps) > kStickVelocity) {
    signature_estimator_.update(kForgetting);
    ++signature_updates_;
  }
  if (t_s < next_signature_s_) return;
  next_signature_s_ = t_s + 0.1;
  const auto e = signature_estimator_.physical();
  const double fgl_c = signature_estimator_.damper_force(1e-12), fgl_r = signature_estimator_.damper_force(-1e-12);
  // The reference: the signature once the evaluator has learned and the
  // estimator has seen enough (ten forgetting memories).
  if (!reference_set_) {
    if (evaluator_.learned() && signature_updates_ > static_cast<std::uint64_t>(10.0 / (1.0 - kForgetting))) {
      reference_ = e;
      reference_fgl_compression_ = fgl_c;
      reference_fgl_rebound_ = fgl_r;
      reference_set_ = true;
    }
    return;
  }
  signature_.valid = true;
  signature_.spring = e.spring_stiffness_npm / reference_.spring_stiffness_npm - 1;
  signature_.damping_compression = e.damping_compression_nspm / reference_.damping_compression_nspm - 1;
  signature_.damping_rebound = e.damping_rebound_nspm / reference_.damping_rebound_nspm - 1;
  signature_.friction_compression_n = fgl_c - reference_fgl_compression_;
  signature_.friction_rebound_n = fgl_r - reference_fgl_rebound_;
}

std::optional<DiagnosisReferences> CornerDiagnosis::save_references() const {
  if (!evaluator_.learned()) return std::nullopt;
  DiagnosisReferences out;
  out.spring_stiffness_npm = params_.spring_npm;
  out.nominal_damping_nspm = params_.nominal_damping_nspm;
  out.sample_period_s = params_.dt_s;
  out.body_mass_kg = mass_kg_;
  const EvaluatorReference r = evaluator_.reference();
  out.residual_mean = r.mean;
  out.residual_mean_spread = r.mean_spread;
  out.residual_variance = r.variance;
  out.residual_variance_spread = r.variance_spread;
  out.excitation_mps = r.excitation;
  out.accel_mean_mps2 = accel_mean_ref_;
  out.accel_mean_spread_mps2 = accel_mean_spread_;
  out.signature_estimator = signature_estimator_.save();
  out.signature_updates = signature_updates_;
  out.signature_reference_set = reference_set_;
  if (reference_set_) {
    out.reference_spring_stiffness_npm = reference_.spring_stiffness_npm;
    out.reference_damping_compression_nspm = reference_.damping_compression_nspm;
    out.reference_damping_rebound_nspm = reference_.damping_rebound_nspm;
    out.reference_friction_compression_n = reference_fgl_compression_;
    out.reference_friction_rebound_n = reference_fgl_rebound_;
  }
  out.relearns = relearns_;
  return out;
}

bool CornerDiagnosis::restore_references(const DiagnosisReferences& in, std::string& why) {
  const auto differs = [](double saved, double running) {
    return !(std::abs(saved - running) <= 1e-9 * std::max(std::abs(running), 1e-12));
  };
  if (differs(in.spring_stiffness_npm, params_.spring_npm)) {
    why = "learned with cB " + std::to_string(in.spring_stiffness_npm) + " N/m, configured " +
          std::to_string(params_.spring_npm);
    return false;
  }
  if (differs(in.nominal_damping_nspm, params_.nominal_damping_nspm)) {
    why = "learned with a nominal damping of " + std::to_string(in.nominal_damping_nspm) + " N s/m, configured " +
          std::to_string(params_.nominal_damping_nspm);
    return false;
  }
  if (differs(in.sample_period_s, params_.dt_s)) {
    why = "learned at a sample period of " + std::to_string(in.sample_period_s) + " s, configured " +
          std::to_string(params_.dt_s);
    return false;
  }
  const EvaluatorReference r{in.residual_mean, in.residual_mean_spread, in.residual_variance,
                             in.residual_variance_spread, in.excitation_mps};
  const double mass = in.body_mass_kg;
  if (!r.usable() || !std::isfinite(mass) || mass <= 0 || !std::isfinite(in.accel_mean_mps2) ||
      !std::isfinite(in.accel_mean_spread_mps2) || in.accel_mean_spread_mps2 < 0) {
    why = "the parity references are not finite and positive";
    return false;
  }
  const double ref_c = in.reference_spring_stiffness_npm, ref_dc = in.reference_damping_compression_nspm,
               ref_dr = in.reference_damping_rebound_nspm;
  if (in.signature_reference_set &&
      !(std::isfinite(ref_c) && ref_c != 0 && std::isfinite(ref_dc) && ref_dc != 0 && std::isfinite(ref_dr) &&
        ref_dr != 0 && std::isfinite(in.reference_friction_compression_n) &&
        std::isfinite(in.reference_friction_rebound_n))) {
    why = "the signature reference is not finite";
    return false;
  }
  auto estimator = estimation::ModelEstimator<estimation::DiagnosisModel, true>(estimation::DiagnosisModel{mass}, 1e9,
                                                                                15.0, params_.dt_s);
  if (!estimator.restore(in.signature_estimator, why)) {
    why = "signature estimator: " + why;
    return false;
  }
  // Everything checked: take it.
  mass_kg_ = mass;
  parity_ = ParityResidual({mass, params_.spring_npm, params_.dt_s, 15.0});
  evaluator_ = ResidualEvaluator(evaluator_params(params_));
  evaluator_.restore(r);
  excitation_sq_ = r.excitation * r.excitation;
  accel_mean_ref_ = accel_mean_ = in.accel_mean_mps2;
  accel_mean_spread_ = in.accel_mean_spread_mps2;
  accel_count_ = 1;  // learned (the count is read as "has a reference")
  signature_estimator_ = estimator;
  signature_updates_ = in.signature_updates;
  reference_set_ = in.signature_reference_set;
  if (reference_set_) {
    reference_.spring_stiffness_npm = ref_c;
    reference_.damping_compression_nspm = ref_dc;
    reference_.damping_rebound_nspm = ref_dr;
    reference_fgl_compression_ = in.reference_friction_compression_n;
    reference_fgl_rebound_ = in.reference_friction_rebound_n;
  }
  signature_ = Signature{};
  next_signature_s_ = 0;
  relearns_ = in.relearns;
  return true;
}

config::FaultType CornerDiagnosis::classify() const {
  const auto& s = signature_;
  const bool accel_moved = accel_count_ > 0 && std::abs(s.accel_mean_mps2) > std::max(0.15, 5 * accel_mean_spread_);
  if (accel_moved) return config::BODY_ACCEL_OFFSET;
  if (!s.valid) return config::FAULT_NONE;
  const double dc = s.damping_compression, dr = s.damping_rebound, c = s.spring;
  const bool offset_shift = (s.friction_compression_n > kFrictionChangeN && s.friction_rebound_n > kFrictionChangeN) ||
                            (s.friction_compression_n < -kFrictionChangeN && s.friction_rebound_n < -kFrictionChangeN);
  // Gains scale cB and dB alike (Table 4): up for zB'', down for D.
  const double mean_d = 0.5 * (dc + dr);
  const bool alike = std::abs(c - mean_d) < 0.5 * std::abs(mean_d) && std::abs(dc - dr) < 0.5 * std::abs(mean_d);
  if (alike && mean_d > kGainChange && c > kGainChange) return config::BODY_ACCEL_GAIN;
  if (alike && mean_d < -kGainChange && c < -kGainChange) return config::DEFLECTION_GAIN;
  if (std::abs(c) < kSmall && dc * dr > 0 && std::abs(dc) > kDampingChange && std::abs(dr) > kDampingChange) {
    return config::DAMPING_CHANGE;
  }
  if (std::abs(c) > kSpringChange && std::abs(dc) < kSmall + std::abs(c) && std::abs(dr) < kSmall + std::abs(c) &&
      !alike) {
    return config::SPRING_STIFFNESS_CHANGE;
  }
  if (s.friction_compression_n > kFrictionChangeN && s.friction_rebound_n < -kFrictionChangeN) {
    return config::FRICTION_INCREASE;
  }
  if (offset_shift) return config::DEFLECTION_OFFSET;  // the accelerometer's mean did not move
  return config::FAULT_NONE;
}

bool CornerDiagnosis::update(const DiagnosisInputs& in, double t_s) {
  bool changed = false;
  const ChannelSymptoms a = accel_check_.check(in.body_accel_mps2, in.body_accel_valid);
  const ChannelSymptoms d = deflection_check_.check(in.deflection_m, in.deflection_valid);
  changed |= state(config::SIGNAL_NAN).update(a.non_finite || d.non_finite, t_s);
  changed |= state(config::SIGNAL_RANGE).update(a.out_of_range || d.out_of_range, t_s);
  changed |= state(config::SIGNAL_RATE).update(a.rate || d.rate, t_s);
  // The deflection witnesses the accelerometer, and the other way round;
  // only a channel quieter than its step needs a witness.
  const bool moved_for_accel = accel_check_.needs_witness() &&
                               accel_witness_.moved(in.deflection_m, in.deflection_valid, accel_check_.repeats() == 0);
  const bool moved_for_deflection =
      deflection_check_.needs_witness() &&
      deflection_witness_.moved(in.body_accel_mps2, in.body_accel_valid, deflection_check_.repeats() == 0);
  const bool stuck = accel_check_.stuck(moved_for_accel) || deflection_check_.stuck(moved_for_deflection);
  changed |= state(config::SENSOR_STUCK).update(stuck, t_s);
  changed |= state(config::SAMPLE_GAP).update(in.sample_gap, t_s);
  const bool usable = !a.non_finite && !d.non_finite;
  parity_tested_ = signature_tested_ = false;
  if (usable) {
    // Loads and manoeuvres move the deflection's mean: the equations work
    // on the deflection about its slow mean, and hold while it settles.
    if (!deflection_initialised_) {
      deflection_fast_ = deflection_slow_ = in.deflection_m;
      deflection_initialised_ = true;
    }
    deflection_fast_ += fast_alpha_ * (in.deflection_m - deflection_fast_);
    deflection_slow_ += slow_alpha_ * (in.deflection_m - deflection_slow_);
    load_settling_ = in.manoeuvre || std::abs(deflection_fast_ - deflection_slow_) > kLoadShiftM;
    if (!load_settling_ && std::isfinite(in.static_body_mass_kg) &&
        std::abs(in.static_body_mass_kg - mass_kg_) > kRelearnMassChange * mass_kg_) {
      relearn(in.static_body_mass_kg);
    }
    const double deflection_m = in.deflection_m - deflection_slow_;
    residual_ = parity_.step(deflection_m, in.body_accel_mps2, in.damping_nspm);
    const double ddot = parity_.filtered_deflection_velocity_mps();
    excitation_sq_ += excitation_alpha_ * (ddot * ddot - excitation_sq_);
    const bool fault_free = !state(config::PARITY_RESIDUAL).active() && !a.any() && !d.any();
    evaluator_.update(residual_, std::sqrt(excitation_sq_), in.excited && fault_free && !load_settling_);
    accel_mean_ += accel_alpha_ * (in.body_accel_mps2 - accel_mean_);
    if (!evaluator_.learned() && in.excited) {
      ++accel_count_;
      const double delta = accel_mean_ - accel_mean_ref_;
      accel_mean_ref_ += delta / static_cast<double>(accel_count_);
      accel_mean_m2_ += delta * (accel_mean_ - accel_mean_ref_);
      if (accel_count_ > 1) accel_mean_spread_ = std::sqrt(accel_mean_m2_ / static_cast<double>(accel_count_ - 1));
    }
    signature_.accel_mean_mps2 = accel_mean_ - accel_mean_ref_;
    update_signature(in, deflection_m, t_s);
    parity_tested_ = evaluator_.learned() && in.excited && !load_settling_;
    signature_tested_ = parity_tested_ && learned();
  }
  const bool parity_symptom = !load_settling_ && (evaluator_.mean_alarm() || evaluator_.variance_alarm());
  changed |= state(config::PARITY_RESIDUAL).update(parity_symptom, t_s);

  // Isolation: after a parity detection; a symptom must hold kSlowConfirmS.
  isolated_ = learned() && !load_settling_ ? classify() : config::FAULT_NONE;
  // Under a semi-active controller the signature scatters by tens of per
  // cent on its own (measured: tools/diagnosis-sweeps), so it isolates only
  // what the parity residual has detected; slow process faults are not
  // isolated from the signature alone.
  const bool candidate = isolated_ != config::FAULT_NONE && state(config::PARITY_RESIDUAL).active();
  if (candidate) {
    if (slow_symptom_since_s_ < 0) slow_symptom_since_s_ = t_s;
  } else {
    slow_symptom_since_s_ = -1;
  }
  const bool held = candidate && t_s - slow_symptom_since_s_ >= kSlowConfirmS;
  for (auto type :
       {config::BODY_ACCEL_OFFSET, config::BODY_ACCEL_GAIN, config::DEFLECTION_OFFSET, config::DEFLECTION_GAIN,
        config::DAMPING_CHANGE, config::FRICTION_INCREASE, config::SPRING_STIFFNESS_CHANGE}) {
    changed |= state(type).update(held && isolated_ == type, t_s);
  }
  // Detected but matching no signature for a while: unknown.
  const bool unknown = state(config::PARITY_RESIDUAL).active() && isolated_ == config::FAULT_NONE &&
                       t_s - state(config::PARITY_RESIDUAL).confirmed_at_s() > 3.0;
  changed |= state(config::UNKNOWN_FAULT).update(unknown, t_s);
  return changed;
}

}  // namespace suspension::diagnosis
