#include "supervisor/core/vehicle_parity.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace suspension::supervisor {
namespace {

constexpr double kGravity = 9.81;
constexpr int kColumnsPerCorner = 4;  // D, dB(t) Ddot, sign(Ddot), zB''

}  // namespace

config::FaultType fault_type(ParityKind kind) {
  switch (kind) {
    case ParityKind::kDeflectionOffset:
      return config::DEFLECTION_OFFSET;
    case ParityKind::kDeflectionGain:
      return config::DEFLECTION_GAIN;
    case ParityKind::kDamping:
      return config::DAMPING_CHANGE;
    case ParityKind::kFriction:
      return config::FRICTION_INCREASE;
    case ParityKind::kSpring:
      return config::SPRING_STIFFNESS_CHANGE;
  }
  return config::UNKNOWN_FAULT;
}

VehicleParity::VehicleParity(const VehicleParityParams& params)
    : params_(params),
      n_(static_cast<int>(params.model.corners.size())),
      fault_(config::VEHICLE_PARITY, params.detect_confirm_s, params.heal_time_s),
      isolated_fault_(config::VEHICLE_PARITY, 0.0, params.heal_time_s),
      unknown_fault_(config::UNKNOWN_FAULT, 0.0, params.heal_time_s),
      second_fault_(config::VEHICLE_PARITY, 0.0, params.heal_time_s) {
  const auto& m = params_.model;
  const Eigen::Index n = n_;
  const Eigen::Index p = kBody + kPerCorner * n;
  levers_.resize(3, n);
  Eigen::MatrixXd geometry(n, 3);
  double lever_pitch = 0, lever_roll = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& c = m.corners[static_cast<std::size_t>(i)];
    levers_.col(i) << 1.0, -c.x_m, c.y_m;
    geometry.row(i) << 1.0, -c.x_m, c.y_m;  // zB_i'' = zc'' - x_i th'' + y_i ph''
    lever_pitch += c.x_m * c.x_m / static_cast<double>(n);
    lever_roll += c.y_m * c.y_m / static_cast<double>(n);
  }
  accel_fit_ = geometry.completeOrthogonalDecomposition().pseudoInverse();
  // The same fit without each corner's accelerometer, for one known faulty
  // (none with three corners: the modes would no longer be determined).
  for (Eigen::Index i = 0; n > 3 && i < n; ++i) {
    Eigen::MatrixXd without = geometry;
    without.row(i).setZero();
    accel_fit_without_.push_back(without.completeOrthogonalDecomposition().pseudoInverse());
  }
  // The first combination of corner values no rigid motion makes (for the
  // sedan 0.5 (FL - FR - RL + RR)); none with three corners.
  warp_weights_ = Eigen::VectorXd::Zero(n);
  if (n > 3) {
    const Eigen::MatrixXd kernel = Eigen::FullPivLU<Eigen::MatrixXd>(geometry.transpose()).kernel();
    warp_weights_ = kernel.col(0) / (2.0 * kernel.col(0).cwiseAbs().maxCoeff());
  }
  // Moments weighed as forces at the corners' mean lever.
  row_weight_ << 1.0, 1.0 / std::max(lever_pitch, 1e-6), 1.0 / std::max(lever_roll, 1e-6);
  offset_pattern_.resize(3, n);
  Eigen::VectorXd unit = Eigen::VectorXd::Zero(n), force = Eigen::VectorXd::Zero(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    unit.setZero();
    unit[i] = 1.0;
    estimation::spring_and_bar_forces(m, unit, force);
    offset_pattern_.col(i) = levers_ * force;
  }
  params_.valves.resize(static_cast<std::size_t>(n));  // a corner not given one has the default valve
  params_.nominal_friction_n.resize(static_cast<std::size_t>(n), 40.0);
  params_.tyre_stiffness_npm.resize(static_cast<std::size_t>(n), 0.0);
  tyre_compliance_ = Eigen::VectorXd::Zero(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double k = params_.tyre_stiffness_npm[static_cast<std::size_t>(i)];
    tyre_compliance_[i] = k > 0 ? 1.0 / k : 0.0;
  }
  to_road_ = Eigen::VectorXd::Zero(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& v = params_.valves[static_cast<std::size_t>(i)];
    valve_delay_.emplace_back(v.dead_time_s, m.dt_s, v.initial_nspm);
    valve_lag_.emplace_back(v.time_constant_s, m.dt_s, v.initial_nspm);
    last_demand_nspm_.push_back(v.initial_nspm);
    demand_unheard_s_.push_back(0.0);
    // Ddot comes from the state-variable filter, which delays it by its
    // low-frequency group delay 2 / w (third-order Butterworth); the
    // damping multiplying it must be as old (measured: with 0 samples the
    // residual of a noise-free car under LQ is 30-40 N, with this 1.5-3 N).
    align_.emplace_back(2.0 / (2.0 * std::numbers::pi * m.derivative_cutoff_hz), m.dt_s, v.initial_nspm);
    fast_deflection_.emplace_back(m.derivative_cutoff_hz, m.dt_s);
    fast_accel_.emplace_back(m.derivative_cutoff_hz, m.dt_s);
  }
  for (auto& lag : motion_sensor_lag_) {
    lag = dynamics::FirstOrderLag(1.0 / (2.0 * std::numbers::pi * params_.corner_sensor_bandwidth_hz), m.dt_s, 0.0);
  }
  fast_motion_.fill(estimation::StateVariableFilter(m.derivative_cutoff_hz, m.dt_s));
  filters_.assign(static_cast<std::size_t>(kColumnsPerCorner * n + 2),
                  estimation::StateVariableFilter(m.filter_cutoff_hz, m.dt_s));
  d_ = damper_ = sign_ = accel_ = spring_force_ = raw_force_ = Eigen::VectorXd::Zero(n);
  phi_ = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, p);
  rhs_rows_ = Eigen::Matrix<double, Eigen::Dynamic, 3>::Zero(p, 3);
  normal_rows_.assign(3, Eigen::MatrixXd::Zero(p, p));
  theta_ = Eigen::VectorXd::Zero(p);
  theta_sd_ = Eigen::VectorXd::Zero(p);
  row_ = Eigen::VectorXd::Zero(p);
  s_.assign(static_cast<std::size_t>(n * kParityKinds), 0.0);
  q_.assign(static_cast<std::size_t>(n * kParityKinds), 0.0);
  row_s_ = row_q_ = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, n * kParityKinds);
  patterns_ = Eigen::MatrixXd::Zero(4, n * kParityKinds);
  cross_ = Eigen::MatrixXd::Zero(n * kParityKinds, n * kParityKinds);
  stacked_cross_ = Eigen::MatrixXd::Zero(n, n);
  stacked_s_ = Eigen::VectorXd::Zero(n);
  stacked_tolerance_ = Eigen::VectorXd::Constant(n, params_.min_spring_change);
  stacked_fit_ = estimation::StackedToleranceFit(n);
  lambda_ = std::exp(-params_.decimation_s / params_.memory_s);
  pitch_ = roll_ = ComplementaryAngle(3, m.dt_s);
  pitch_without_.assign(accel_fit_without_.size(), pitch_);
  roll_without_.assign(accel_fit_without_.size(), roll_);
  roll_pattern_.resize(static_cast<std::size_t>(n * kParityKinds));
  pitch_pattern_.resize(static_cast<std::size_t>(n * kParityKinds));
  jumps_.assign(static_cast<std::size_t>(n), Jump{});
  settle_fast_alpha_ = 1.0 - std::exp(-params_.decimation_s / 1.0);
  settle_slow_alpha_ = 1.0 - std::exp(-params_.decimation_s / params_.memory_s);
  noise_alpha_ = 1.0 - std::exp(-params_.decimation_s / params_.noise_time_constant_s);
  start_learning();
}

void VehicleParity::start_learning() {
  rhs_rows_.setZero();
  for (auto& a : normal_rows_) a.setZero();
  yy_.setZero();
  learned_count_ = 0;
  learned_ = false;
  last_test_s_ = -1;
  refining_ = false;
  warp_sum_ = warp_sum_sq_ = 0;
  reset_tests();
}

void VehicleParity::reset_tests(bool prime) {
  prime_ = prime_heave_ = prime;
  std::fill(s_.begin(), s_.end(), 0.0);
  std::fill(q_.begin(), q_.end(), 0.0);
  row_s_.setZero();
  row_q_.setZero();
  cross_.setZero();
  load_s_.setZero();
  load_q_.setZero();
  roll_residual_ = pitch_residual_ = HighPass(params_.angle_highpass_hz, params_.decimation_s);
  std::fill(roll_pattern_.begin(), roll_pattern_.end(), roll_residual_);
  std::fill(pitch_pattern_.begin(), pitch_pattern_.end(), roll_residual_);
  roll_load_.fill(roll_residual_);
  pitch_load_.fill(roll_residual_);
  heave_fast_ = heave_slow_ = 0;
  settling_ = false;
  energy_.setZero();
  symptom_ = candidate_ = symptom2_ = candidate2_ = false;
  quiet_ = true;
  candidate_since_s_ = candidate2_since_s_ = -1;
}

void VehicleParity::rows(const Eigen::Vector3d& modal, Eigen::Matrix<double, 3, Eigen::Dynamic>& phi,
                         Eigen::Vector3d& y) const {
  const double h = params_.model.cog_height_m;
  // Known side: the springs and bars.
  y = levers_ * spring_force_;
  phi.setZero();
  // The body's mass carries its manoeuvre moments as well as its heave:
  // M zc'' = ..., Iyy th'' = ... + M h (-ax + g th), Ixx ph'' = ... +
  // M h (ay + g ph). With the configured mass there (as before), a car
  // 10 % heavier, or a load, left 10 % of every curve's roll moment as a
  // residual: 128 false alarms in the sweeps' drive of the sedan within its
  // tolerance once the simulator's loads leaned into curves.
  phi(0, 0) = modal[0];
  phi(1, 0) = -h * (-ax_ + kGravity * pitch_rad_);
  phi(2, 0) = -h * (ay_ + kGravity * roll_rad_);
  phi(1, 1) = modal[1];
  phi(2, 2) = modal[2];
  phi(0, 3) = phi(1, 4) = phi(2, 5) = -1.0;
  for (int i = 0; i < n_; ++i) {
    const int k = kBody + kPerCorner * i;
    for (int r = 0; r < 3; ++r) {
      phi(r, k) = -levers_(r, i) * damper_[i];
      phi(r, k + 1) = -levers_(r, i) * sign_[i];
    }
  }
}

void VehicleParity::learn(const Eigen::Matrix<double, 3, Eigen::Dynamic>& phi, const Eigen::Vector3d& y) {
  for (int r = 0; r < 3; ++r) {
    row_ = phi.row(r).transpose();
    normal_rows_[static_cast<std::size_t>(r)].noalias() += row_ * row_.transpose();
    rhs_rows_.col(r) += y[r] * row_;
    yy_[r] += y[r] * y[r];
  }
  warp_sum_ += warp_;
  warp_sum_sq_ += warp_ * warp_;
  ++learned_count_;
  const double learned_s = static_cast<double>(learned_count_) * params_.model.dt_s;
  // Tested from the first period on, identified again with everything
  // learned by the second (the noise levels of a few seconds of road are
  // a small sample: after a load, a lane change 140 s later exceeded the
  // levels of 5 s and not those of 30 s).
  const bool first = !learned_ && learned_s >= params_.learn_period_s;
  const bool last = learned_s >= std::max(params_.learn_period_s, params_.refine_period_s);
  if (first || last) identify(last);
}

void VehicleParity::identify(bool last) {
  // At the end of each learning period (this allocates, no sample does).
  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(theta_.size(), theta_.size());
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(theta_.size());
  for (int r = 0; r < 3; ++r) {
    normal += row_weight_[r] * normal_rows_[static_cast<std::size_t>(r)];
    rhs += row_weight_[r] * rhs_rows_.col(r);
  }
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(normal);
  const Eigen::VectorXd theta = ldlt.solve(rhs);
  if (ldlt.info() != Eigen::Success || !theta.allFinite() || theta[0] <= 0 || theta[1] <= 0 || theta[2] <= 0) {
    if (!learned_) start_learning();  // not identifiable from this stretch: learn on
    refining_ = false;                // (or keep what the first period identified)
    return;
  }
  theta_ = theta;
  const double count = static_cast<double>(learned_count_);
  for (int r = 0; r < 3; ++r) {
    const auto& a = normal_rows_[static_cast<std::size_t>(r)];
    const double sse = yy_[r] - 2.0 * theta_.dot(rhs_rows_.col(r)) + theta_.dot(a * theta_);
    noise_var_[r] = std::max(sse / count, 1e-6);
  }
  // Each parameter's standard deviation, for admit_nominal(): the rows are
  // weighed by row_weight_, not by their noise, so the covariance is the
  // sandwich N^-1 (sum_r w_r^2 sigma_r^2 A_r) N^-1; and the samples are
  // correlated over the 15 Hz filters' time, about independent only every
  // decimation_s (as the tests take them), so it is that many times larger.
  Eigen::MatrixXd meat = Eigen::MatrixXd::Zero(theta_.size(), theta_.size());
  for (int r = 0; r < 3; ++r) {
    meat += row_weight_[r] * row_weight_[r] * noise_var_[r] * normal_rows_[static_cast<std::size_t>(r)];
  }
  const Eigen::MatrixXd covariance = ldlt.solve(ldlt.solve(meat).transpose());
  theta_sd_ = (covariance.diagonal() * (params_.decimation_s / params_.model.dt_s)).cwiseMax(0.0).cwiseSqrt();
  // The noise is the fitted model's (what the car does when nothing is
  // wrong); only then the configuration has its say on the parts.
  admit_nominal();
  warp_mean_ = warp_sum_ / count;
  noise_var_[3] =
      std::max(warp_sum_sq_ / count - warp_mean_ * warp_mean_, params_.min_warp_spread_m * params_.min_warp_spread_m);
  if (!learned_) conclusive_from_s_ = t_s_ + params_.memory_s;  // the tests start now
  learned_ = true;
  refining_ = !last;
  noise_now_ = noise_var_;
  next_test_s_ = t_s_;
}

void VehicleParity::admit_nominal() {
  ++identifications_;
  refusals_.clear();
  taken_at_edge_.clear();
  for (int i = 0; i < n_; ++i) {
    const int k = kBody + kPerCorner * i;
    admit(i, ParityKind::kDamping, k, 1.0, params_.min_damping_change);
    admit(i, ParityKind::kFriction, k + 1, params_.nominal_friction_n[static_cast<std::size_t>(i)],
          params_.min_friction_n);
  }
}

void VehicleParity::admit(int corner, ParityKind kind, Eigen::Index k, double nominal, double tolerance) {
  const double fitted = theta_[k];
  // (A part taken at its edge and saved is restored with no deviation:
  // its |fitted - nominal| is the tolerance up to rounding, 1e-16 over.)
  const double excess = std::abs(fitted - nominal) - tolerance;
  const double rounding = 1e-9 * std::max(tolerance, 1.0);
  if (!(excess <= params_.admission_sigmas * theta_sd_[k] + rounding)) {
    refusals_.push_back({corner, kind, fitted, nominal, tolerance, theta_sd_[k]});
    theta_[k] = nominal;
  } else if (excess > 0.0) {
    // Outside by less than the fit can tell: a part at its tolerance's
    // edge as far as these seconds show (the van's RR damper, +6 %, fitted
    // at 1.126 with a deviation of 0.047 over 5 s, was replaced by the
    // nominal and raised DAMPING_CHANGE at 14.6 s).
    taken_at_edge_.push_back({corner, kind, fitted, nominal, tolerance, theta_sd_[k]});
    theta_[k] = std::clamp(fitted, nominal - tolerance, nominal + tolerance);
  }
}

std::vector<double> VehicleParity::configuration() const {
  const auto& m = params_.model;
  std::vector<double> c{static_cast<double>(n_), m.cog_height_m,         m.dt_s,
                        m.filter_cutoff_hz,      m.derivative_cutoff_hz, params_.nominal_body_mass_kg};
  for (const auto& corner : m.corners) c.insert(c.end(), {corner.x_m, corner.y_m, corner.spring_stiffness_npm});
  for (const auto& bar : m.bars) {
    c.insert(c.end(), {static_cast<double>(bar.left), static_cast<double>(bar.right), bar.stiffness_npm});
  }
  for (const auto& v : params_.valves) {
    c.insert(c.end(), {v.damping_min_nspm, v.damping_max_nspm, v.time_constant_s, v.dead_time_s});
  }
  return c;
}

bool VehicleParity::save_references(ForceBalanceReferences& out) const {
  if (!learned_) return false;
  out.Clear();
  for (const double v : configuration()) out.add_configuration(v);
  for (Eigen::Index i = 0; i < theta_.size(); ++i) out.add_theta(theta_[i]);
  for (Eigen::Index i = 0; i < noise_var_.size(); ++i) out.add_noise_variance(noise_var_[i]);
  out.set_warp_mean_m(warp_mean_);
  out.set_relearns(relearns_);
  return true;
}

bool VehicleParity::restore_references(const ForceBalanceReferences& in, std::string& why) {
  const std::vector<double> running = configuration();
  bool same = static_cast<std::size_t>(in.configuration_size()) == running.size();
  for (std::size_t i = 0; same && i < running.size(); ++i) {
    same = std::abs(in.configuration(static_cast<int>(i)) - running[i]) <= 1e-9 * std::max(std::abs(running[i]), 1.0);
  }
  if (!same) {
    why = "identified with another vehicle configuration (geometry, springs, bars or valves differ)";
    return false;
  }
  if (in.theta_size() != theta_.size() || in.noise_variance_size() != noise_var_.size()) {
    why = "has " + std::to_string(in.theta_size()) + " parameters, the force balance " + std::to_string(theta_.size());
    return false;
  }
  Eigen::VectorXd theta(theta_.size());
  for (Eigen::Index i = 0; i < theta.size(); ++i) theta[i] = in.theta(static_cast<int>(i));
  Row4 noise;
  for (Eigen::Index i = 0; i < noise.size(); ++i) noise[i] = in.noise_variance(static_cast<int>(i));
  // As learn() accepts them: finite, positive mass and inertias and noise.
  if (!theta.allFinite() || theta[0] <= 0 || theta[1] <= 0 || theta[2] <= 0 || !noise.allFinite() ||
      (noise.array() <= 0).any() || !std::isfinite(in.warp_mean_m())) {
    why = "the references are not finite, or a mass, inertia or noise level is not positive";
    return false;
  }
  start_learning();
  theta_ = theta;
  theta_sd_.setZero();  // a saved reference is one identification's verdict already
  admit_nominal();      // what an older file absorbed, or another tolerance allowed, is not taken either
  noise_var_ = noise;
  noise_now_ = noise_var_;
  warp_mean_ = in.warp_mean_m();
  relearns_ = in.relearns();
  learned_ = true;
  learn_from_s_ = 0;
  next_test_s_ = t_s_;
  angles_from_raw_ = true;
  return true;
}

void VehicleParity::observe(const double* body_accel_mps2, const double* deflection_m,
                            const double* damping_demand_nspm, double ax, double ay, double speed_mps, bool hold,
                            double t_s) {
  if (!params_.enabled) return;
  t_s_ = t_s;
  // A valve whose demands have not been heard for its command timeout is
  // not known: the actuator went to its fail-safe, or takes demands this
  // reader has not matched yet (a restarted corner's writer, discovered by
  // the vehicle first). Nothing is tested until its demands come again.
  // Counted on every sample, usable or not: counted on usable ones only, a
  // valve unheard while its corner's samples were missing never timed out,
  // and was modelled at its last demand while the car's was at its
  // fail-safe.
  bool valve_unknown = false;
  for (int i = 0; i < n_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double timeout_s = params_.valves[k].command_timeout_s;
    const bool was_unknown = demand_unheard_s_[k] > timeout_s;
    if (std::isfinite(damping_demand_nspm[i])) {
      last_demand_nspm_[k] = damping_demand_nspm[i];
      demand_unheard_s_[k] = 0.0;
    } else {
      demand_unheard_s_[k] += params_.model.dt_s;
    }
    const bool unknown = demand_unheard_s_[k] > timeout_s;
    // Heard again after its timeout: the valve model starts from the
    // fail-safe damping while the car's valve may have taken the corner's
    // demands for a while already (the vehicle matched the restarted
    // corner's writer first). Until the model, the alignment and the 15 Hz
    // filters have forgotten that start, the damper force is not known.
    if (was_unknown && !unknown) resume_tests_at(t_s + params_.valve_settle_s, /*memory_restarts=*/false);
    valve_unknown = valve_unknown || unknown;
  }
  for (int i = 0; i < n_; ++i) {
    if (!std::isfinite(body_accel_mps2[i]) || !std::isfinite(deflection_m[i])) {
      // A sample it cannot use (a corner's missing beyond the supervisor's
      // holds, or invalid) is an outside hold: a confirmed fault stays, a
      // suspicion is withdrawn, and the tests start again once it is over.
      if (unobserved_since_s_ < 0) unobserved_since_s_ = t_s;
      if (!held_outside_) held_outside_since_s_ = t_s;
      held_outside_ = true;
      held_for_samples_ = true;
      hold_tests();
      return;
    }
  }
  // After such a gap the filters go on from states as old as it, the jump
  // detector from a deflection as old; after a longer one, the angles start
  // from the deflections (angle_restart_gap_s).
  if (unobserved_since_s_ >= 0) {
    for (auto& jump : jumps_) jump.have_last = false;
    if (t_s - unobserved_since_s_ > params_.angle_restart_gap_s) angles_from_raw_ = true;
    unobserved_since_s_ = -1;
  }
  // Whatever held the tests (a corner out, an accelerometer suspected) was
  // known only after its first samples had been tested: they start again,
  // after a settling time, once it is over. (The van 10 % heavier in a
  // lane change while braking: FR's deflection clipping at its 0.12 m gave
  // a residual of 40 times the noise in the last tests before SIGNAL_RANGE
  // put the corner in fail-safe; 6.6 s later the tests resumed with it in
  // their memory, and VEHICLE_PARITY followed 1 s after.)
  if (held_outside_ && !hold) {
    restart_tests(t_s, held_for_samples_ ? RestartCause::kSamplesBack : RestartCause::kOutsideHoldOver,
                  t_s - held_outside_since_s_);
    held_for_samples_ = false;
  }
  if (hold && !held_outside_) held_outside_since_s_ = t_s;
  held_outside_ = hold;
  hold = hold || valve_unknown;
  // Held: what the last test saw is not a symptom either (it may be the
  // accelerometer's fault, seen before its own check spoke: an offset
  // present at a start with restored references raised VEHICLE_PARITY
  // 1 s later and UNKNOWN_FAULT 10 s after that, on the van).
  held_ = false;
  if (hold) hold_tests();
  for (int i = 0; i < n_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const auto& v = params_.valves[k];
    // The valve realises the clamped demand after its dead time and lag. No
    // new demand (NaN) holds the last, as the actuator does, until its
    // command timeout; then its fail-safe, the best guess of where the lag
    // starts from when demands come again. Held for good instead, a killed
    // corner's valve was modelled at its last demand while the car's went
    // to its fail-safe damping, for the 0.2 s until the corner was declared
    // lost: false VEHICLE_PARITY and isolations in 7 of 7 runs with ten
    // restarts (2-4 each).
    const double realised = demand_unheard_s_[k] > v.command_timeout_s ? v.fail_safe_nspm : last_demand_nspm_[k];
    const double clamped = std::clamp(realised, v.damping_min_nspm, v.damping_max_nspm);
    const double damping = align_[k].step(valve_lag_[k].step(valve_delay_[k].step(clamped)));
    // A step of the sensor: the second difference of the raw deflection
    // far beyond what the wheel's acceleration allows (0.1 mm per sample
    // squared at 100 m/s^2) and the noise (0.5 mm for 0.2 mm white).
    auto& jump = jumps_[k];
    const double step_m = deflection_m[i] - jump.last_m;
    // (The sample after a step differs back by as much: not a second one.)
    if (jump.have_last && std::abs(step_m - jump.last_step_m) > params_.jump_threshold_m &&
        t_s - jump.at_s > 2.5 * params_.model.dt_s) {
      jump.at_s = t_s;
      jump.size_m = step_m - jump.last_step_m;
    }
    jump.last_step_m = jump.have_last ? step_m : 0.0;
    jump.last_m = deflection_m[i];
    jump.have_last = true;
    auto& fd = fast_deflection_[k];
    fd.step(deflection_m[i]);
    fast_accel_[k].step(body_accel_mps2[i]);
    const double ddot = fd.derivative();
    const std::size_t base = kColumnsPerCorner * k;
    filters_[base].step(fd.value());
    filters_[base + 1].step(damping * ddot);
    filters_[base + 2].step(ddot >= 0 ? 1.0 : -1.0);
    filters_[base + 3].step(fast_accel_[k].value());
    d_[i] = filters_[base].value();
    damper_[i] = filters_[base + 1].value();
    sign_[i] = filters_[base + 2].value();
    accel_[i] = filters_[base + 3].value();
  }
  const std::size_t m = kColumnsPerCorner * static_cast<std::size_t>(n_);
  // The vehicle's accelerations as old as the corners' signals: those pass
  // their sensors' anti-aliasing lag and the fast filters (3.2 ms at
  // 100 Hz) before the common filters. Not delayed, M h ay led the
  // suspension's answer by that much: in a lane change on the van (jerk
  // about 7 m/s^3) a roll residual of 85 N m rms against 46 with it (36
  // once the simulator moved its manoeuvre through the step).
  const double motion[2] = {std::isfinite(ax) ? ax : 0.0, std::isfinite(ay) ? ay : 0.0};
  for (std::size_t j = 0; j < 2; ++j) {
    fast_motion_[j].step(motion_sensor_lag_[j].step(motion[j]));
    filters_[m + j].step(fast_motion_[j].value());
  }
  ax_ = filters_[m].value();
  ay_ = filters_[m + 1].value();
  estimation::spring_and_bar_forces(params_.model, d_, spring_force_);
  warp_ = warp_weights_.dot(d_);
  // The body's angles for the gravity terms: relative to the wheels
  // (D = zW - zB) and from the angular accelerations; of every corner's
  // accelerometer, and (four corners or more) of all but each one, so that
  // the angles without a faulty one are at hand, clean, when it is found:
  // reset from the deflections instead, they came back biased by 50-90 N m
  // of roll for seconds and raised VEHICLE_PARITY.
  // Relative to the road, not to the wheels: the tyres compress under the
  // spring, bar and damper forces (quasi-static: the wheel's own inertia
  // is left out). Without it the angle missed the tyres' roll in a lane
  // change (the van at 5 m/s^2: 0.003-0.007 rad, 100-225 N m through
  // M g h ph; docs/diagnosis.md) and each of the 7 lane changes of a quarter hour at 40 m/s
  // raised VEHICLE_PARITY (3 of 7 with it; 0 once the simulator's valve
  // moved through the step).
  to_road_ = d_ + (spring_force_ + damper_).cwiseProduct(tyre_compliance_);
  const Eigen::Vector3d relative = -(accel_fit_ * to_road_);
  if (angles_from_raw_) {
    // From the raw deflections: after a restore the filtered ones are still
    // rising from rest; after samples it could not use, the angles'
    // integrators are as old as the gap (2 and 5 s gaps of one corner's
    // samples, class C at 20 m/s: VEHICLE_PARITY 2.5-3 s after them in 12
    // and 11 of 28 runs with the tests restarted and the angles not; 1 and
    // 8 with them; docs/robustness.md).
    const Eigen::Map<const Eigen::VectorXd> raw(deflection_m, n_);
    estimation::spring_and_bar_forces(params_.model, raw, raw_force_);
    const Eigen::Vector3d at_rest = -(accel_fit_ * (raw + raw_force_.cwiseProduct(tyre_compliance_)));
    pitch_.reset(at_rest[1]);
    roll_.reset(at_rest[2]);
    for (auto& a : pitch_without_) a.reset(at_rest[1]);
    for (auto& a : roll_without_) a.reset(at_rest[2]);
    resume_tests_at(t_s + params_.restart_settle_s, /*memory_restarts=*/true);
    // The first test starts the angle rows' high-pass filters at the slow
    // parts they remove: from zero, the road's grade and cross-slope at
    // the restart rose as a step and decayed over seconds, a static moment
    // that a load explained better than the worn damper there (learned
    // again, 1 of 20 restarts). The heave's settling filters stay at zero,
    // the restored model's mean: started at one sample's noise (100-300 N)
    // they took 5 s and more to agree within settling_n, and nothing was
    // decided meanwhile (3 of 12 restarts).
    prime_ = true;
    angles_from_raw_ = false;
  }
  Eigen::Vector3d modal = accel_fit_ * accel_;
  pitch_rad_ = pitch_.step(modal[1], relative[1]);
  roll_rad_ = roll_.step(modal[2], relative[2]);
  for (std::size_t i = 0; i < accel_fit_without_.size(); ++i) {
    const Eigen::Vector3d modal_without = accel_fit_without_[i] * accel_;
    const double pitch = pitch_without_[i].step(modal_without[1], relative[1]);
    const double roll = roll_without_[i].step(modal_without[2], relative[2]);
    if (static_cast<int>(i) == faulty_accel_corner_) {
      modal = modal_without;
      pitch_rad_ = pitch;
      roll_rad_ = roll;
    }
  }
  const int fit_without =
      static_cast<std::size_t>(faulty_accel_corner_) < accel_fit_without_.size() ? faulty_accel_corner_ : -1;
  if (fit_without != fit_without_in_use_) {
    // Back to every accelerometer: the angles of all of them carried the
    // faulty one; those without it go on.
    if (fit_without < 0) {
      pitch_ = pitch_without_[static_cast<std::size_t>(fit_without_in_use_)];
      roll_ = roll_without_[static_cast<std::size_t>(fit_without_in_use_)];
    }
    // The tests' memories hold residuals of the other fit, and the faulty
    // accelerometer's first samples, before its own check held this one (an
    // offset's onset alone raised VEHICLE_PARITY as the tests resumed, and
    // UNKNOWN_FAULT 10 s later, in 24 of 60 runs): they start again, after
    // a settling time.
    restart_tests(t_s, RestartCause::kAccelerometersChanged, 0.0);
    // Three accelerometers average less than four: the residual's noise
    // now starts from the bound the fits give (the accelerometers' share
    // of each row as if it were all of it) and learns down from there.
    const auto& before = fit_without_in_use_ < 0 ? accel_fit_ : fit_for(fit_without_in_use_);
    const auto& after = fit_without < 0 ? accel_fit_ : fit_for(fit_without);
    const Eigen::Vector3d gain =
        (after * after.transpose()).diagonal().cwiseQuotient((before * before.transpose()).diagonal());
    noise_now_.head<3>() = noise_now_.head<3>().cwiseProduct(gain).cwiseMax(noise_var_.head<3>());
    fit_without_in_use_ = fit_without;
  }
  // The equations themselves only where they are used: every sample while
  // learning, every decimation_s after.
  const bool moving = !std::isfinite(speed_mps) || speed_mps >= params_.model.min_speed_mps;
  if (!learned_) {
    if (hold || !moving || t_s < learn_from_s_) return;
    rows(modal, phi_, y_);
    learn(phi_, y_);
    return;
  }
  // Identified, and refined on the samples the tests find quiet until the
  // second learning period is full.
  const bool refine = refining_ && quiet_ && !hold && moving;
  const bool tested = !hold && moving && t_s >= next_test_s_ && t_s >= test_from_s_;
  if (!refine && !tested) return;
  rows(modal, phi_, y_);
  if (refine) learn(phi_, y_);
  if (!tested) return;
  next_test_s_ = t_s + params_.decimation_s;
  last_test_s_ = t_s;
  residual_ = y_ - phi_ * theta_;
  test();
}

void VehicleParity::hold_tests() {
  held_ = true;
  symptom_ = candidate_ = symptom2_ = candidate2_ = false;
  candidate_since_s_ = candidate2_since_s_ = -1;
}

void VehicleParity::restart_tests(double t_s, RestartCause cause, double hold_s) {
  resume_tests_at(t_s + params_.restart_settle_s, /*memory_restarts=*/true);
  reset_tests(/*prime=*/true);
  ++restarts_.count;
  restarts_.last_cause = cause;
  restarts_.last_at_s = t_s;
  restarts_.last_hold_s = hold_s;
  restarts_.tests_from_s = test_from_s_;
  restarts_.conclusive_from_s = conclusive_from_s_;
}

void VehicleParity::resume_tests_at(double t_s, bool memory_restarts) {
  test_from_s_ = std::max(test_from_s_, t_s);
  if (memory_restarts) conclusive_from_s_ = test_from_s_ + params_.memory_s;
}

bool VehicleParity::conclusive() const {
  if (!params_.enabled || !learned_ || held_ || settling_) return false;
  // Recent: within five test samples (0.1 s), so that a test skipped for a
  // held sample now and then does not make the tests inconclusive.
  const double recent_s = 5 * params_.decimation_s;
  if (last_test_s_ < 0 || t_s_ - last_test_s_ > recent_s || last_test_s_ < conclusive_from_s_) return false;
  const auto phase = fault_.phase();
  const bool suspected = phase != diagnosis::FaultPhase::kNone && phase != diagnosis::FaultPhase::kHealed;
  return !suspected || corner_ >= 0;
}

void VehicleParity::test() {
  const TestRows rows = test_rows();
  const HypothesisScores faults = score_hypotheses(rows);
  const LoadScore load = score_load(rows);
  decide(faults, load);
  decide_second(score_second(rows));
  prime_ = prime_heave_ = false;
}

VehicleParity::TestRows VehicleParity::test_rows() {
  TestRows rows;
  // The rows the tests read: heave as it is; pitch and roll without their
  // slow parts (below angle_highpass_hz), which the road's own grade and
  // cross-slope fill through M g h th and M g h ph and which no sensor
  // here sees (measured on the simulator's roads: tens to hundreds of N m,
  // drifting over minutes); and the warp of the deflections about its
  // learned mean, where a deflection offset shows and a load (a rigid body
  // on its springs) does not.
  Row4& e = rows.e;
  if (prime_) {
    pitch_residual_.prime(residual_[1]);
    roll_residual_.prime(residual_[2]);
    if (prime_heave_) heave_fast_ = heave_slow_ = residual_[0];
  }
  e << residual_[0], pitch_residual_.step(residual_[1]), roll_residual_.step(residual_[2]), warp_ - warp_mean_;
  // A static force still moving (a load being placed, the first seconds
  // of an offset): what it is is decided once it has settled.
  heave_fast_ += settle_fast_alpha_ * (residual_[0] - heave_fast_);
  heave_slow_ += settle_slow_alpha_ * (residual_[0] - heave_slow_);
  settling_ = std::abs(heave_fast_ - heave_slow_) > params_.settling_n;
  // Weights from the learned noise, so that magnitudes are fitted alike
  // over the memory; the statistics are read against the noise the
  // residual has now, which a rougher road or a lower speed raises (model
  // errors grow with excitation, docs/diagnosis.md): its level while nothing is
  // suspected, each sample clipped at three of its deviations (an onset
  // must not teach it), never below the learned level.
  if (quiet_) {
    const Row4 clipped = e.cwiseAbs2().cwiseMin(9.0 * noise_now_);
    noise_now_ += noise_alpha_ * (clipped - noise_now_);
  }
  rows.noise_ratio = std::max(1.0, noise_now_.head<3>().cwiseQuotient(noise_var_.head<3>()).maxCoeff());
  // The parity residual's own power over the memory against its noise:
  // what no hypothesis explains is still a symptom (then UNKNOWN_FAULT).
  energy_ = lambda_ * energy_ + (1.0 - lambda_) * e.head<3>().cwiseAbs2();
  rows.energy = energy_;
  rows.energy_noise = noise_now_.head<3>().cwiseMax(noise_var_.head<3>());
  rows.w = noise_var_.cwiseInverse();
  rows.we = rows.w.cwiseProduct(e);
  return rows;
}

VehicleParity::HypothesisScores VehicleParity::score_hypotheses(const TestRows& rows) {
  HypothesisScores out;
  const Row4& w = rows.w;
  const Row4& we = rows.we;
  const double ratio = rows.noise_ratio;
  const double minimum[kParityKinds] = {params_.min_offset_m, params_.min_gain, params_.min_damping_change,
                                        params_.min_friction_n, params_.min_spring_change};
  const double penalty = params_.penalty_per_parameter;
  out.energy_ratio_left =
      rows.energy.cwiseQuotient(rows.energy_noise).maxCoeff();  // all of it, until a part takes some
  for (int i = 0; i < n_; ++i) {
    const double scale = theta_[kBody + kPerCorner * i];
    const Eigen::Vector3d lever = levers_.col(i);
    const Eigen::Vector3d damper = lever * (scale * damper_[i]);
    const Eigen::Vector3d force_pattern[kParityKinds] = {
        offset_pattern_.col(i),                   // offset: constant
        offset_pattern_.col(i) * d_[i] + damper,  // gain: every force D_i makes
        -damper,                                  // damping scale
        -lever * sign_[i],                        // friction
        -lever * (params_.model.corners[static_cast<std::size_t>(i)].spring_stiffness_npm * d_[i]),  // spring
    };
    for (int k = 0; k < kParityKinds; ++k) {
      const auto h = static_cast<std::size_t>(hypothesis(i, static_cast<ParityKind>(k)));
      if (prime_) {
        pitch_pattern_[h].prime(force_pattern[k][1]);
        roll_pattern_[h].prime(force_pattern[k][2]);
      }
      Row4 pattern;
      pattern << force_pattern[k][0], pitch_pattern_[h].step(force_pattern[k][1]),
          roll_pattern_[h].step(force_pattern[k][2]),
          k == static_cast<int>(ParityKind::kDeflectionOffset) ? warp_weights_[i] : 0.0;
      patterns_.col(static_cast<Eigen::Index>(h)) = pattern;
      s_[h] = lambda_ * s_[h] + pattern.dot(we);
      q_[h] = lambda_ * q_[h] + pattern.dot(w.cwiseProduct(pattern));
      const auto column = static_cast<Eigen::Index>(h);
      row_s_.col(column) = lambda_ * row_s_.col(column) + pattern.head<3>().cwiseProduct(rows.e.head<3>());
      row_q_.col(column) = lambda_ * row_q_.col(column) + pattern.head<3>().cwiseAbs2();
      const double t = q_[h] > 0 ? s_[h] * s_[h] / q_[h] / ratio : 0.0;
      const double magnitude = q_[h] > 0 ? s_[h] / q_[h] : 0.0;
      if (!admissible(i, static_cast<ParityKind>(k), magnitude)) continue;
      const bool significant = t > params_.threshold && std::abs(magnitude) > minimum[k];
      out.any = out.any || significant;
      const double score = t - penalty;
      if (std::abs(magnitude) <= minimum[k]) {
        out.within_tolerance = std::max(out.within_tolerance, score);
        // The residual less this part's fit, e - a p, row by row over the
        // memory: what of its power the part within its tolerance leaves.
        const Eigen::Vector3d left = rows.energy - (1.0 - lambda_) * (2.0 * magnitude * row_s_.col(column) -
                                                                      magnitude * magnitude * row_q_.col(column));
        out.energy_ratio_left = std::min(out.energy_ratio_left, left.cwiseQuotient(rows.energy_noise).maxCoeff());
      }
      if (significant && score > out.best) {
        out.second = std::max(out.second, out.best);
        out.best = score;
        out.hypothesis = static_cast<int>(h);
      } else {
        out.second = std::max(out.second, score);
      }
    }
  }
  // The cross products over the memory, every pair: what the parts fit
  // together (against_tolerance(), score_second()).
  cross_ = lambda_ * cross_ + patterns_.transpose() * rows.w.asDiagonal() * patterns_;
  against_tolerance(out, ratio);
  return out;
}

void VehicleParity::against_tolerance(HypothesisScores& scores, double noise_ratio) {
  // The parts are known to their tolerance, not exactly: a residual one
  // part within it explains as well is the car (the van's spring -4 % in
  // a minute's curve at 4 m/s^2: 100 N of heave, fitted as another
  // corner's spring 6 % off, as a deflection gain of 3 % or as that
  // spring's 3.4 %, scores within 6 of each other; VEHICLE_PARITY, and
  // UNKNOWN_FAULT 10 s later).
  if (scores.hypothesis < 0) return;
  const bool beyond_one_part = scores.best - scores.within_tolerance >= params_.isolation_margin;
  if (beyond_one_part && beyond_other_springs(scores.hypothesis, scores.best, noise_ratio)) return;
  scores.hypothesis = -1;
  scores.any = false;
}

bool VehicleParity::beyond_other_springs(int best, double best_score, double noise_ratio) {
  // And every part is off at once, not one. The springs are not learned
  // (the configured rate is the reference), so theirs is the tolerance
  // left on the car: the other springs, each within its tolerance and
  // together within their root-sum-square (stacked_tolerance_fit.h),
  // explain what they can, and a fault must explain clearly more
  // (isolation_margin). (The van 10 % heavier, its RR spring 4 % soft,
  // every damper 6 % strong: in each 5 m/s^2 lane change at 40 m/s the ML
  // spring fitted alone at +11 % scored 26-156 above the best single part
  // within its tolerance, and SPRING_STIFFNESS_CHANGE with VEHICLE_PARITY
  // followed; the other five springs stacked explain 5-212 more than it.
  // A roll moves the springs of both sides alike: one spring's pattern is
  // nearly a combination of the others'.) The best's own spring is left
  // out: a spring out of its tolerance is mostly explained by itself at
  // its edge (the van's RR -10 % on the car within its tolerance scores at
  // least 131 above the other five; what it adds released from a stack of
  // all six was 1-19, and it was never found).
  const bool best_is_spring = best % kParityKinds == static_cast<int>(ParityKind::kSpring);
  const int own = best_is_spring ? best / kParityKinds : -1;
  stacked_cross_.setZero();
  stacked_s_.setZero();
  for (int u = 0; u < n_; ++u) {
    if (u == own) continue;
    const int hu = hypothesis(u, ParityKind::kSpring);
    stacked_s_[u] = s_[static_cast<std::size_t>(hu)];
    for (int v = 0; v < n_; ++v) {
      if (v != own) stacked_cross_(u, v) = cross_(hu, hypothesis(v, ParityKind::kSpring));
    }
  }
  const double others = stacked_fit_.fit(stacked_cross_, stacked_s_, stacked_tolerance_) / noise_ratio;
  // Against the best's statistic (its score is less its penalty).
  return best_score + params_.penalty_per_parameter - others >= params_.isolation_margin;
}

bool VehicleParity::admissible(int corner, ParityKind kind, double magnitude) const {
  // Beyond these a hypothesis no longer means what it says (a spring at
  // half its rate is broken, not changed; a load sinking a corner reads as
  // its spring going soft by 100 %).
  const double maximum[kParityKinds] = {params_.max_offset_m, params_.max_gain, params_.max_damping_change,
                                        params_.max_friction_n, params_.max_spring_change};
  // What the evidence rules out does not compete: a magnitude the
  // hypothesis cannot mean, an offset without its step (its corner's
  // deflection jumped, with the same sign, faster than any suspension
  // moves).
  if (std::abs(magnitude) >= maximum[static_cast<int>(kind)]) return false;
  if (kind != ParityKind::kDeflectionOffset) return true;
  const auto& jump = jumps_[static_cast<std::size_t>(corner)];
  const bool isolated_here = (corner_ == corner && kind_ == ParityKind::kDeflectionOffset) ||
                             (corner2_ == corner && kind2_ == ParityKind::kDeflectionOffset);
  return (t_s_ - jump.at_s <= params_.jump_memory_s || isolated_here) && jump.size_m * magnitude > 0;
}

VehicleParity::HypothesisScores VehicleParity::score_second(const TestRows& rows) {
  HypothesisScores out;
  if (corner_ < 0 || !isolated_fault_.active()) return out;
  const double minimum[kParityKinds] = {params_.min_offset_m, params_.min_gain, params_.min_damping_change,
                                        params_.min_friction_n, params_.min_spring_change};
  const int first = hypothesis(corner_, kind_);
  const auto f = static_cast<std::size_t>(first);
  const double q1 = cross_(first, first);
  if (!(q1 > 0)) return out;
  for (int i = 0; i < n_; ++i) {
    // At the first one's own corner its fit leaves what its pattern does
    // not quite make (a friction is not exactly sign(Ddot) through the
    // filters), which the corner's other patterns partly fit.
    if (i == corner_) continue;
    for (int k = 0; k < kParityKinds; ++k) {
      const int h = hypothesis(i, static_cast<ParityKind>(k));
      const auto hh = static_cast<std::size_t>(h);
      // Both magnitudes at once: [q1 c; c q][a1; a] = [s1; s]. The
      // statistic of the second is what it adds to the first's fit.
      const double c = cross_(h, first);
      const double conditional_q = cross_(h, h) - c * c / q1;
      if (!(conditional_q > 1e-12 * cross_(h, h))) continue;  // the same pattern as the first
      const double conditional_s = s_[hh] - c * s_[f] / q1;
      const double magnitude = conditional_s / conditional_q;
      const double t = conditional_s * conditional_s / conditional_q / rows.noise_ratio;
      if (!admissible(i, static_cast<ParityKind>(k), magnitude)) continue;
      const bool significant = t > params_.threshold && std::abs(magnitude) > minimum[k];
      out.any = out.any || significant;
      const double score = t - params_.penalty_per_parameter;
      if (significant && score > out.best) {
        out.second = std::max(out.second, out.best);
        out.best = score;
        out.hypothesis = h;
      } else {
        out.second = std::max(out.second, score);
      }
    }
  }
  return out;
}

void VehicleParity::decide_second(const HypothesisScores& second) {
  const int best_corner = second.hypothesis >= 0 ? second.hypothesis / kParityKinds : -1;
  const auto best_kind = second.hypothesis >= 0 ? static_cast<ParityKind>(second.hypothesis % kParityKinds)
                                                : ParityKind::kDeflectionOffset;
  symptom2_ = second.any && !settling_;
  candidate2_ = second.hypothesis >= 0 && !settling_ && second.best - second.second >= params_.isolation_margin;
  if (!candidate2_ || best_corner != candidate2_corner_ || best_kind != candidate2_kind_) {
    candidate2_since_s_ = candidate2_ ? t_s_ : -1;
    candidate2_corner_ = candidate2_ ? best_corner : -1;
    candidate2_kind_ = best_kind;
  }
}

VehicleParity::LoadScore VehicleParity::score_load(const TestRows& rows) {
  const Row4& w = rows.w;
  const Row4& we = rows.we;
  const double penalty = params_.penalty_per_parameter;
  // A load: the body's own parameters moved (mass, inertias, the weight
  // and its pitch moment), at once, with the body's columns as regressors.
  // (Its roll moment is constant, which the high-passed roll row cannot
  // see: a load's side is not known, and need not be.)
  Eigen::Matrix<double, 4, kLoad> body = Eigen::Matrix<double, 4, kLoad>::Zero();
  body.topRows<3>() = phi_.leftCols<kLoad>();
  for (int j = 0; j < kLoad; ++j) {
    if (prime_) {
      pitch_load_[static_cast<std::size_t>(j)].prime(body(1, j));
      roll_load_[static_cast<std::size_t>(j)].prime(body(2, j));
    }
    body(1, j) = pitch_load_[static_cast<std::size_t>(j)].step(body(1, j));
    body(2, j) = roll_load_[static_cast<std::size_t>(j)].step(body(2, j));
  }
  load_s_ = lambda_ * load_s_ + body.transpose() * we;
  load_q_ = lambda_ * load_q_ + body.transpose() * w.asDiagonal() * body;
  const Eigen::LDLT<Eigen::Matrix<double, kLoad, kLoad>> ldlt(load_q_);
  const Eigen::Matrix<double, kLoad, 1> change = ldlt.solve(load_s_);
  const double load_statistic =
      ldlt.info() == Eigen::Success && change.allFinite() ? load_s_.dot(change) / rows.noise_ratio : 0.0;
  LoadScore out;
  out.score = load_statistic - kLoad * penalty;
  // A load has weight and mass alike: its static force (the residual it
  // leaves in heave; the constant column is -1) and its inertia agree in
  // sign and, loosely, in size (the mass is the less sure of the two over
  // a few seconds).
  const double weight_n = -change[3], mass_change_kg = change[0];
  const double weight_as_mass_kg = weight_n / kGravity;
  out.significant = load_statistic > params_.threshold && std::abs(weight_n) > params_.min_load_n &&
                    mass_change_kg * weight_as_mass_kg > 0 &&
                    std::abs(mass_change_kg) > params_.load_mass_share * std::abs(weight_as_mass_kg);
  return out;
}

void VehicleParity::decide(const HypothesisScores& faults, const LoadScore& load) {
  const int best_corner = faults.hypothesis >= 0 ? faults.hypothesis / kParityKinds : -1;
  const auto best_kind = faults.hypothesis >= 0 ? static_cast<ParityKind>(faults.hypothesis % kParityKinds)
                                                : ParityKind::kDeflectionOffset;
  // Decided on a full memory only (conclusive_from_s_): in the tests'
  // first seconds the filters' start explains as much as any load does.
  if (load.significant && !settling_ && t_s_ >= conclusive_from_s_ &&
      load.score - std::max(faults.best, faults.second) >= params_.isolation_margin) {
    // A load (placed, moved or taken off) explains it better than any
    // fault: the fault-free state changed. Learn it again once it has
    // settled; faults keep their states.
    ++relearns_;
    start_learning();
    learn_from_s_ = t_s_ + params_.load_settle_s;
    return;
  }
  // While a static force still moves, nothing is decided, not even that
  // something is wrong: a load being placed looks like a fault until it
  // has settled.
  // The residual's own power is a symptom only where no part within its
  // tolerance explains it (the van loaded with 100 kg, the RR spring 4 %
  // soft, a 6 m/s^2 lane change: 5.7 times the noise, within-tolerance
  // fits scoring 1295, nothing beyond a tolerance significant; VEHICLE_PARITY).
  const double energy_ratio = faults.energy_ratio_left;
  symptom_ = (faults.any || energy_ratio > params_.energy_ratio) && !settling_;
  quiet_ = !faults.any && energy_ratio <= params_.energy_ratio && !settling_;
  candidate_ = faults.hypothesis >= 0 && !settling_ &&
               faults.best - std::max(faults.second, load.score) >= params_.isolation_margin;
  if (!candidate_ || best_corner != candidate_corner_ || best_kind != candidate_kind_) {
    candidate_since_s_ = candidate_ ? t_s_ : -1;
    candidate_corner_ = candidate_ ? best_corner : -1;
    candidate_kind_ = best_kind;
  }
}

bool VehicleParity::evaluate(double t_s) {
  if (!params_.enabled) return false;
  // A confirmed fault stays as it is while the equations cannot be tested
  // (held: a sensor or a corner out, see observe(); a static force still
  // moving, when nothing is decided): not that something is wrong, nor
  // that it is right. (A worn damper found at 6 s healed at 28 s once a
  // stuck deflection sensor at another corner spoilt the equations from
  // 15 s.) Nor before the tests resume after a hold, a restore or a
  // change of accelerometers, nor while a load is learned again (decide():
  // faults keep their states; a worn RR damper from 0 s healed while 80 kg
  // at FR was learned, and was found again only at 43 s). A suspicion is
  // withdrawn, as before.
  const auto phase = fault_.phase();
  if ((held_ || settling_ || !learned_ || t_s < test_from_s_) &&
      (phase == diagnosis::FaultPhase::kConfirmed || phase == diagnosis::FaultPhase::kLatched)) {
    return false;
  }
  bool changed = fault_.update(symptom_, t_s);
  if (fault_.phase() == diagnosis::FaultPhase::kNone || fault_.phase() == diagnosis::FaultPhase::kHealed) {
    if (corner_ >= 0 || corner2_ >= 0) changed = true;
    corner_ = corner2_ = -1;
    return changed;
  }
  const bool held = candidate_ && candidate_since_s_ >= 0 && t_s - candidate_since_s_ >= params_.confirm_time_s;
  if (corner_ < 0 && held) {
    corner_ = candidate_corner_;
    kind_ = candidate_kind_;
    isolated_fault_ = diagnosis::FaultState(fault_type(kind_), 0.0, params_.heal_time_s);
    changed = true;
  }
  if (corner_ >= 0) changed = isolated_fault_.update(symptom_ || fault_.active(), t_s) || changed;
  // A second fault at another corner, fitted with the first (score_second),
  // isolated as the first is; it heals on its own, when what it adds to the
  // first's fit is no longer significant.
  const bool held2 = candidate2_ && candidate2_since_s_ >= 0 && t_s - candidate2_since_s_ >= params_.confirm_time_s;
  if (corner2_ < 0 && held2 && corner_ >= 0 && isolated_fault_.active()) {
    corner2_ = candidate2_corner_;
    kind2_ = candidate2_kind_;
    second_fault_ = diagnosis::FaultState(fault_type(kind2_), 0.0, params_.heal_time_s);
    changed = true;
  }
  if (corner2_ >= 0) {
    changed = second_fault_.update(symptom2_, t_s) || changed;
    if (second_fault_.phase() == diagnosis::FaultPhase::kHealed) {
      corner2_ = -1;
      changed = true;
    }
  }
  // Detected, and no hypothesis has won for this long: unknown (a fault
  // none of the patterns is, or two at once).
  const bool unknown = corner_ < 0 && fault_.active() && t_s - fault_.confirmed_at_s() >= params_.unknown_after_s;
  changed = unknown_fault_.update(unknown, t_s) || changed;
  return changed;
}

std::array<int, 2> VehicleParity::faulty_sensor_corners() const {
  auto sensor = [](int corner, ParityKind kind, const diagnosis::FaultState& state) {
    const bool deflection = kind == ParityKind::kDeflectionOffset || kind == ParityKind::kDeflectionGain;
    return corner >= 0 && state.active() && deflection ? corner : -1;
  };
  return {sensor(corner_, kind_, isolated_fault_), sensor(corner2_, kind2_, second_fault_)};
}

void VehicleParity::append_entries(std::vector<std::pair<int, diagnosis::FaultEntry>>& out) const {
  const auto phase = fault_.phase();
  if (phase == diagnosis::FaultPhase::kNone || phase == diagnosis::FaultPhase::kHealed) return;
  // Severities as a corner gives them for the same types.
  auto entry = [&](const diagnosis::FaultState& state, int corner) {
    return diagnosis::fault_entry(state, corner, diagnosis::severity_value(diagnosis::severity_of(state.type())));
  };
  out.emplace_back(corner_, entry(fault_, corner_));
  if (corner_ >= 0) out.emplace_back(corner_, entry(isolated_fault_, corner_));
  if (corner2_ >= 0) out.emplace_back(corner2_, entry(second_fault_, corner2_));
  const auto unknown = unknown_fault_.phase();
  if (unknown != diagnosis::FaultPhase::kNone && unknown != diagnosis::FaultPhase::kHealed) {
    out.emplace_back(-1, entry(unknown_fault_, -1));
  }
}

}  // namespace suspension::supervisor
