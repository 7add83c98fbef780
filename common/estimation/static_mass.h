#pragma once
// Body mass from static deflection: the deflection sensor is zeroed at the
// nominal load, so a load change shows as a shift of the mean deflection,
// m = m_nominal + cB * mean(D) / g (a slow second source beside the dynamic
// estimate). Low-passed with a long time constant so road motion averages
// out; fused with the dynamic estimate by inverse variance.

#include <cmath>

namespace suspension::estimation {

class StaticMassEstimator {
 public:
  StaticMassEstimator() = default;
  StaticMassEstimator(double nominal_mass_kg, double spring_stiffness_npm, double time_constant_s, double dt_s,
                      double relative_std = 0.03)
      : nominal_kg_(nominal_mass_kg),
        spring_npm_(spring_stiffness_npm),
        alpha_(1.0 - std::exp(-dt_s / time_constant_s)),
        relative_std_(relative_std) {}

  void update(double deflection_m) { mean_deflection_m_ += alpha_ * (deflection_m - mean_deflection_m_); }
  double mass_kg() const { return nominal_kg_ + spring_npm_ * mean_deflection_m_ / 9.81; }
  double std_kg() const { return relative_std_ * nominal_kg_; }
  double mean_deflection_m() const { return mean_deflection_m_; }
  void set_mean_deflection(double value_m) { mean_deflection_m_ = value_m; }

 private:
  double nominal_kg_ = 0, spring_npm_ = 0, alpha_ = 0, relative_std_ = 0.03;
  double mean_deflection_m_ = 0;
};

// Inverse-variance fusion of two estimates of one quantity.
inline double fuse(double a, double std_a, double b, double std_b) {
  if (!std::isfinite(a) || !(std_a > 0)) return b;
  if (!std::isfinite(b) || !(std_b > 0)) return a;
  const double wa = 1.0 / (std_a * std_a), wb = 1.0 / (std_b * std_b);
  return (wa * a + wb * b) / (wa + wb);
}

}  // namespace suspension::estimation
