#pragma once
// Evaluation of a residual (section 6): a mean test for offsets and a
// variance test for gain changes, each normalised by what the residual
// did in a fault-free learning period, and scaled with the excitation.
//
//   mean test:     m = EWMA(r, T_mean); score |m - m0| / s_m
//   variance test: v = EWMA((r - m0)^2, T_var); score (v / x^2 - v0) / s_v
//
// with m0, s_m, v0, s_v the mean and spread of m and v over the learning
// period, and x = max(1, E / E0) the excitation against its learned level
// (the model error of a quarter-car parity equation on a full car grows
// with road roughness; a rough road must not read as a fault). Plain
// exponentially weighted statistics rather than CUSUM / GLR: the offsets to
// catch are steps far above the noise (the mean test answers within a few
// of its time constants) and gain faults change a variance, which a CUSUM
// of squared residuals would also need thresholds learned like these.

#include <algorithm>
#include <cmath>

namespace suspension::diagnosis {

struct EvaluatorParams {
  double dt_s = 0.001;
  double learn_period_s = 5;  // of samples the caller lets it learn from
  double threshold_sigma = 6;
  double mean_time_constant_s = 0.01;
  double variance_time_constant_s = 0.5;
  double min_relative_spread = 0.1;  // s_v >= this * v0 (a short learning period)
};

// What an evaluator learned: enough to test again at once (a restart).
struct EvaluatorReference {
  double mean = 0, mean_spread = 1;
  double variance = 0, variance_spread = 1;
  double excitation = 1;
  bool usable() const {
    return std::isfinite(mean) && std::isfinite(variance) && variance >= 0 && std::isfinite(mean_spread) &&
           mean_spread > 0 && std::isfinite(variance_spread) && variance_spread > 0 && std::isfinite(excitation) &&
           excitation > 0;
  }
};

class ResidualEvaluator {
 public:
  ResidualEvaluator() = default;
  explicit ResidualEvaluator(const EvaluatorParams& p)
      : p_(p),
        mean_alpha_(1 - std::exp(-p.dt_s / p.mean_time_constant_s)),
        variance_alpha_(1 - std::exp(-p.dt_s / p.variance_time_constant_s)) {}

  // One residual sample; `learn` lets the sample count towards learning
  // (fault-free and excited); `excitation` is the current level.
  void update(double r, double excitation, bool learn) {
    if (!std::isfinite(r)) return;
    mean_ += mean_alpha_ * (r - mean_);
    const double centred = r - (learned_ ? m0_ : running_mean_);
    variance_ += variance_alpha_ * (centred * centred - variance_);
    if (!learned_) {
      if (!learn) return;
      ++count_;
      const double n = static_cast<double>(count_);
      running_mean_ += (r - running_mean_) / n;
      // Welford for the spread of the statistics themselves.
      const double dm = mean_ - mean_mean_;
      mean_mean_ += dm / n;
      mean_m2_ += dm * (mean_ - mean_mean_);
      const double dv = variance_ - variance_mean_;
      variance_mean_ += dv / n;
      variance_m2_ += dv * (variance_ - variance_mean_);
      excitation_mean_ += (excitation - excitation_mean_) / n;
      if (n * p_.dt_s >= p_.learn_period_s) {
        m0_ = running_mean_;
        s_m_ = std::sqrt(mean_m2_ / (n - 1));
        v0_ = variance_mean_;
        s_v_ = std::max(std::sqrt(variance_m2_ / (n - 1)), p_.min_relative_spread * v0_);
        e0_ = std::max(excitation_mean_, 1e-12);
        learned_ = true;
      }
      return;
    }
    const double x = std::max(1.0, excitation / e0_);
    mean_score_ = std::abs(mean_ - m0_) / (s_m_ * x);
    variance_score_ = (variance_ / (x * x) - v0_) / s_v_;
  }

  bool learned() const { return learned_; }
  EvaluatorReference reference() const { return {m0_, s_m_, v0_, s_v_, e0_}; }
  // Learned from `r` (the caller checked r.usable()): the statistics start
  // at the reference, so that the first scores are not a jump from zero.
  void restore(const EvaluatorReference& r) {
    m0_ = r.mean;
    s_m_ = r.mean_spread;
    v0_ = r.variance;
    s_v_ = r.variance_spread;
    e0_ = r.excitation;
    mean_ = m0_;
    variance_ = v0_;
    learned_ = true;
  }
  double mean_score() const { return mean_score_; }
  double variance_score() const { return variance_score_; }
  bool mean_alarm() const { return learned_ && mean_score_ > p_.threshold_sigma; }
  bool variance_alarm() const { return learned_ && variance_score_ > p_.threshold_sigma; }
  double mean() const { return mean_; }
  double reference_mean() const { return m0_; }
  double threshold() const { return p_.threshold_sigma; }

 private:
  EvaluatorParams p_;
  double mean_alpha_ = 0, variance_alpha_ = 0;
  double mean_ = 0, variance_ = 0;
  bool learned_ = false;
  long count_ = 0;
  double running_mean_ = 0, mean_mean_ = 0, mean_m2_ = 0, variance_mean_ = 0, variance_m2_ = 0, excitation_mean_ = 0;
  double m0_ = 0, s_m_ = 1, v0_ = 0, s_v_ = 1, e0_ = 1;
  double mean_score_ = 0, variance_score_ = 0;
};

}  // namespace suspension::diagnosis
