#pragma once
// Bias-compensated least squares for the sensors' noise in the regressor
// (Sagara & Wada 1977; Soederstroem, "Errors-in-variables methods in system
// identification", Automatica 2007). With the expected noise moments of
// every sample accumulated beside the information, with the same
// forgetting,
//   Q = sum lambda^(n-k) E[psi_n psi_n^T],  q = sum lambda^(n-k) E[psi_n y_n],
// the estimate solves (R - Q) theta = r - q. It is iterated as
//   theta_c = theta_LS + R^-1 (Q theta_c - q)
// on the algorithm's own R^-1 (DSFI: two triangular solves; RLS: P), so
// the square-root recursion itself is untouched.
//
// The moments of a sample come from regressor_noise.h for the deflection's
// noise, with the model's sensitivities to D, D' and D'' taken by central
// differences (the side held: a side flip is not what this models), and
// from the accelerometer's noise, which enters zB'' independently and
// through a constant sensitivity. Both scale with variances measured by
// white_noise_variance.h.

#include "estimation/regressor_noise.h"
#include "estimation/regressors.h"
#include "estimation/state_variable_filter.h"

#include <Eigen/Core>

#include <algorithm>
#include <array>

namespace suspension::estimation {

template <typename Model>
class NoiseCompensation {
 public:
  static constexpr int N = Model::kParams;
  using Vector = Eigen::Matrix<double, N, 1>;
  using Matrix = Eigen::Matrix<double, N, N>;
  // E[psi_n psi_n^T] and E[psi_n y_n] of one sample.
  struct Moments {
    Matrix psi = Matrix::Zero();
    Vector cross = Vector::Zero();
  };

  NoiseCompensation() = default;
  // The fast state-variable filter the signals came through, and the
  // regression filter every channel then passes (phi = 0, gamma = e1: none).
  NoiseCompensation(const Model& model, double fast_cutoff_hz, double dt_s, const Eigen::Matrix3d& regression_phi,
                    const Eigen::Vector3d& regression_gamma)
      : model_(model) {
    const StateVariableFilter fast(fast_cutoff_hz, dt_s);
    deflection_noise_ = RegressorNoise<N>(fast.phi(), fast.gamma(), regression_phi, regression_gamma);
    // The accelerometer's noise through its fast filter (the value) and the
    // regression filter, stationary: state (fast, regression).
    Eigen::Matrix<double, 6, 6> cascade = Eigen::Matrix<double, 6, 6>::Zero();
    cascade.topLeftCorner<3, 3>() = fast.phi();
    cascade.bottomLeftCorner<3, 3>() = regression_gamma * fast.phi().row(0);
    cascade.bottomRightCorner<3, 3>() = regression_phi;
    Eigen::Matrix<double, 6, 1> input;
    input << fast.gamma(), regression_gamma * fast.gamma()[0];
    accel_noise_gain_ = stationary_covariance<6>(cascade, input)(3, 3);
    // zB'' enters every model linearly, with the same coefficient on either
    // side of the characteristic: its sensitivity is taken once.
    RegressionSignals up, down;
    constexpr double kAccelStep = 1e-4;
    up.body_accel_mps2 = kAccelStep;
    down.body_accel_mps2 = -kAccelStep;
    accel_sensitivity_ = (channels(up) - channels(down)) / (2.0 * kAccelStep);
  }

  void set_variances(double deflection_m2, double accel_m2ps4) {
    deflection_variance_ = std::max(deflection_m2, 0.0);
    accel_variance_ = std::max(accel_m2ps4, 0.0);
  }

  // The expected noise moments of this sample; every sample, in order (the
  // noise's memory is the filters').
  Moments sample(const RegressionSignals& signals) {
    RegressionSignals held = signals;
    held.side_velocity_mps = signals.side_velocity();
    typename RegressorNoise<N>::Sensitivity a;
    constexpr std::array<double, 3> kStep{1e-6, 1e-6, 1e-4};  // m, m/s, m/s^2
    for (int state = 0; state < 3; ++state) {
      const double h = kStep[static_cast<std::size_t>(state)];
      RegressionSignals up = held, down = held;
      field(up, state) += h;
      field(down, state) -= h;
      if (state == 2) {  // zB'' rebuilt from D'' for (4.4)
        up.body_accel_mps2 += held.body_accel_per_deflection_accel * h;
        down.body_accel_mps2 -= held.body_accel_per_deflection_accel * h;
      }
      a.col(state) = (channels(up) - channels(down)) / (2.0 * h);
    }
    deflection_noise_.step(a);
    const auto unit = deflection_noise_.value_covariance();
    Moments m;
    m.psi = deflection_variance_ * unit.template topLeftCorner<N, N>();
    m.cross = deflection_variance_ * unit.template topRightCorner<N, 1>();

    const auto& b = accel_sensitivity_;
    const double accel = accel_variance_ * accel_noise_gain_;
    m.psi += accel * b.template head<N>() * b.template head<N>().transpose();
    m.cross += accel * b.template head<N>() * b[N];
    return m;
  }

  // With the update the sample went into, and its forgetting.
  void accumulate(const Moments& m, double forgetting) {
    information_ = forgetting * information_ + m.psi;
    rhs_ = forgetting * rhs_ + m.cross;
  }

  // theta_c from the least-squares estimate, `solve(g)` giving R^-1 g; two
  // steps. Withheld (false, `out` untouched) when the second step moves it
  // by more than half the first: R^-1 Q is then not small, too little
  // information yet for the correction to be trusted.
  template <typename Solve>
  bool correct(const Vector& theta, Solve&& solve, Vector& out) const {
    const Vector first = solve(Vector(information_ * theta - rhs_));
    const Vector second = solve(Vector(information_ * (theta + first) - rhs_));
    if (!first.allFinite() || !second.allFinite() || (second - first).norm() > 0.5 * first.norm()) return false;
    out = theta + second;
    return true;
  }

  const Matrix& information() const { return information_; }
  const Vector& rhs() const { return rhs_; }
  void set_state(const Matrix& information, const Vector& rhs) {
    information_ = information;
    rhs_ = rhs;
  }

 private:
  static double& field(RegressionSignals& s, int state) {
    return state == 0 ? s.deflection_m : state == 1 ? s.deflection_velocity_mps : s.deflection_accel_mps2;
  }
  // The channels of a sample: psi, then y.
  Eigen::Matrix<double, N + 1, 1> channels(const RegressionSignals& s) const {
    Eigen::Matrix<double, N + 1, 1> c;
    c.template head<N>() = model_.regressor(s);
    c[N] = model_.output(s);
    return c;
  }

  Model model_{};
  RegressorNoise<N> deflection_noise_;
  double accel_noise_gain_ = 0;  // variance through the filters per unit noise variance
  Eigen::Matrix<double, N + 1, 1> accel_sensitivity_ = Eigen::Matrix<double, N + 1, 1>::Zero();  // d(psi, y) / d zB''
  double deflection_variance_ = 0, accel_variance_ = 0;
  Matrix information_ = Matrix::Zero();  // Q
  Vector rhs_ = Vector::Zero();          // q
};

}  // namespace suspension::estimation
