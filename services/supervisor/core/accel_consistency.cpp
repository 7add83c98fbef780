#include "supervisor/core/accel_consistency.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace suspension::supervisor {
namespace {

// Index of the largest and the second largest of |values|.
std::pair<int, int> two_largest(const std::vector<double>& values) {
  int best = -1, second = -1;
  for (int i = 0; i < static_cast<int>(values.size()); ++i) {
    const double v = std::abs(values[static_cast<std::size_t>(i)]);
    if (best < 0 || v > std::abs(values[static_cast<std::size_t>(best)])) {
      second = best;
      best = i;
    } else if (second < 0 || v > std::abs(values[static_cast<std::size_t>(second)])) {
      second = i;
    }
  }
  return {best, second};
}

}  // namespace

AccelConsistencyCheck::AccelConsistencyCheck(const AccelConsistencyParams& params, int corners)
    : params_(params),
      corners_(corners),
      alpha_(1.0 - std::exp(-params.dt_s / params.time_constant_s)),
      rms_alpha_(1.0 - std::exp(-params.dt_s / (10 * params.time_constant_s))),
      threshold_(params.floor_mps2),
      fault_(config::ACCEL_CONSISTENCY, params.confirm_time_s, params.heal_time_s),
      sum_a_(static_cast<std::size_t>(corners), 0.0),
      sum_aa_(static_cast<std::size_t>(corners), 0.0),
      sum_ra_(static_cast<std::size_t>(corners), 0.0),
      sum_r_(static_cast<std::size_t>(corners), 0.0),
      sum_rr_(static_cast<std::size_t>(corners), 0.0),
      mean_(static_cast<std::size_t>(corners), 0.0),
      correlation_(static_cast<std::size_t>(corners), 0.0),
      filtered_(static_cast<std::size_t>(corners), 0.0) {
  params_.redundant_share.resize(static_cast<std::size_t>(corners), 0.0);
  for (const double share : params_.redundant_share)
    column_scale_.push_back(share > 1e-9 ? 1.0 / std::sqrt(share) : 0.0);
}

bool AccelConsistencyCheck::save_references(AccelConsistencyReferences& out) const {
  if (!learned()) return false;
  out.Clear();
  out.set_threshold_mps2(threshold_);
  out.set_sample_period_s(params_.dt_s);
  return true;
}

bool AccelConsistencyCheck::restore_references(const AccelConsistencyReferences& in, std::string& why) {
  if (!(std::abs(in.sample_period_s() - params_.dt_s) <= 1e-12)) {
    why = "learned at a sample period of " + std::to_string(in.sample_period_s()) + " s";
    return false;
  }
  if (!std::isfinite(in.threshold_mps2()) || in.threshold_mps2() < params_.floor_mps2 ||
      in.threshold_mps2() > std::max(params_.floor_mps2, params_.max_threshold_mps2)) {
    why = "threshold " + std::to_string(in.threshold_mps2()) + " m/s^2 is not finite or outside the configured " +
          std::to_string(params_.floor_mps2) + " to " + std::to_string(params_.max_threshold_mps2);
    return false;
  }
  threshold_ = in.threshold_mps2();
  // Past the learning period: the threshold stays as restored.
  learned_s_ = params_.learn_period_s + params_.dt_s;
  return true;
}

void AccelConsistencyCheck::observe(const double* redundant_mps2, const double* accel_mps2, double t_s) {
  if (!params_.enabled) return;
  observed_ = true;
  // The redundant part filtered per corner; its norm is the filtered
  // combinations' (orthonormal), so every combination counts, not one:
  // with six corners the first alone did not see the middle axle.
  double norm_sq = 0;
  for (std::size_t i = 0; i < filtered_.size(); ++i) {
    filtered_[i] += alpha_ * (redundant_mps2[i] - filtered_[i]);
    norm_sq += filtered_[i] * filtered_[i];
  }
  residual_ = std::sqrt(norm_sq);
  mean_square_ += rms_alpha_ * (norm_sq - mean_square_);
  if (learned_s_ < params_.learn_period_s) {
    // The filtered combination's RMS about zero (a rigid body puts no mean
    // in it), over fault-free driving. What is over the threshold is not
    // learned as normal (a fault during learning stays a fault); the
    // threshold still grows to a noisier car's spread, sample by sample.
    learned_s_ += params_.dt_s;
    if (residual_ <= threshold_) {
      sum_sq_ += norm_sq;
      ++learned_count_;
    }
  }
  if (learned_count_ > 0 && learned_s_ <= params_.learn_period_s) {
    threshold_ = std::clamp(params_.threshold_sigma * std::sqrt(sum_sq_ / static_cast<double>(learned_count_)),
                            params_.floor_mps2, std::max(params_.floor_mps2, params_.max_threshold_mps2));
  }
  const bool symptom = residual_ > threshold_ || mean_square_ > threshold_ * threshold_;
  if (!isolating_ && symptom && !fault_.active()) start_isolation(t_s);
  if (!isolating_) return;
  ++samples_;
  for (std::size_t i = 0; i < sum_a_.size(); ++i) {
    // What corner i's own error would put in the redundant part, per unit
    // of that error: its column of N N^T, whose component here is the
    // part at i over sqrt(share_i) (with one combination: the combination,
    // up to its sign).
    const double r = redundant_mps2[i] * column_scale_[i];
    sum_r_[i] += r;
    sum_rr_[i] += r * r;
    sum_a_[i] += accel_mps2[i];
    sum_aa_[i] += accel_mps2[i] * accel_mps2[i];
    sum_ra_[i] += r * accel_mps2[i];
  }
}

void AccelConsistencyCheck::start_isolation(double t_s) {
  isolating_ = true;
  onset_s_ = t_s;
  samples_ = 0;
  std::fill(sum_r_.begin(), sum_r_.end(), 0.0);
  std::fill(sum_rr_.begin(), sum_rr_.end(), 0.0);
  std::fill(sum_a_.begin(), sum_a_.end(), 0.0);
  std::fill(sum_aa_.begin(), sum_aa_.end(), 0.0);
  std::fill(sum_ra_.begin(), sum_ra_.end(), 0.0);
}

void AccelConsistencyCheck::try_isolation(double t_s) {
  if (!isolating_ || isolated()) return;
  if (t_s - onset_s_ < params_.isolate_after_s || samples_ == 0 || corners_ < 2) return;
  const double n = static_cast<double>(samples_);
  auto& mean = mean_;
  auto& correlation = correlation_;
  // Correlation about the means: an offset moves a mean and the
  // combination's level, and must not pass for a waveform that matches.
  // The redundant part's variance over every corner (about its means),
  // and per corner the share of it that its own reading, along its own
  // column, explains: for the faulty sensor nearly all of it; for another
  // one only what its column shares with the faulty one's. (With one
  // combination this is the correlation with the combination; a
  // correlation along each column alone named a neighbour of the faulty
  // sensor on a six-wheeler, whose column carries part of its error.)
  double var_total = 0;
  for (std::size_t i = 0; i < sum_a_.size(); ++i) {
    const double mean_r = sum_r_[i] / n;
    var_total += params_.redundant_share[i] * (sum_rr_[i] / n - mean_r * mean_r);
  }
  for (std::size_t i = 0; i < sum_a_.size(); ++i) {
    const double mean_r = sum_r_[i] / n;
    mean[i] = sum_a_[i] / n;
    const double var_a = sum_aa_[i] / n - mean[i] * mean[i];
    const double covariance = sum_ra_[i] / n - mean_r * mean[i];
    correlation[i] = var_a > 0 && var_total > 0 ? covariance / std::sqrt(var_a * var_total) : 0.0;
  }
  const auto [m1, m2] = two_largest(mean);
  const double mean1 = std::abs(mean[static_cast<std::size_t>(m1)]),
               mean2 = std::abs(mean[static_cast<std::size_t>(m2)]);
  if (mean1 > 2 * params_.floor_mps2 && mean1 > params_.mean_ratio * mean2) {
    corner_ = m1;
    kind_ = config::BODY_ACCEL_OFFSET;
  } else {
    const auto [c1, c2] = two_largest(correlation);
    const double corr1 = std::abs(correlation[static_cast<std::size_t>(c1)]);
    const double corr2 = std::abs(correlation[static_cast<std::size_t>(c2)]);
    if (corr1 >= 0.8 && corr1 - corr2 >= params_.correlation_margin) {
      corner_ = c1;
      kind_ = config::BODY_ACCEL_GAIN;
    }
  }
  if (isolated()) {
    isolated_at_s_ = t_s;
    isolated_fault_ = diagnosis::FaultState(kind_, 0.0, params_.heal_time_s);
  }
}

bool AccelConsistencyCheck::evaluate(double t_s, int hint) {
  if (!params_.enabled || !std::exchange(observed_, false)) return false;
  const bool symptom = residual_ > threshold_ || mean_square_ > threshold_ * threshold_;
  bool changed = fault_.update(symptom, t_s);
  if (fault_.phase() == diagnosis::FaultPhase::kNone || fault_.phase() == diagnosis::FaultPhase::kHealed) {
    // At rest: the next onset starts a new isolation.
    if (!symptom) {
      isolating_ = false;
      if (kind_ != config::FAULT_NONE) changed = true;
      corner_ = -1;
      kind_ = config::FAULT_NONE;
    }
    return changed;
  }
  const int before = corner_;
  const auto kind_before = kind_;
  try_isolation(t_s);
  if (kind_ == config::FAULT_NONE && hint >= 0) {
    corner_ = hint;
    kind_ = config::ACCEL_CONSISTENCY;
  }
  if (isolated()) {
    changed = isolated_fault_.update(symptom || fault_.active(), t_s) || changed;
  }
  return changed || corner_ != before || kind_ != kind_before;
}

void AccelConsistencyCheck::append_entries(std::vector<std::pair<int, diagnosis::FaultEntry>>& out) const {
  const auto phase = fault_.phase();
  if (phase == diagnosis::FaultPhase::kNone || phase == diagnosis::FaultPhase::kHealed) return;
  out.emplace_back(corner_, diagnosis::fault_entry(fault_, corner_, 1.0));
  if (isolated()) {
    out.emplace_back(corner_, diagnosis::fault_entry(isolated_fault_, corner_, 1.0));
  }
}

}  // namespace suspension::supervisor
