#pragma once
// Errors in variables. The deflection sensor's white noise reaches (4.1)
// twice: in the output D and, differentiated, in the regressor's Ddot
// columns (and through D'' in (4.4)). Least squares on psi = psi0 + psi_n
// converges to (R0 + Q)^-1 r, so the Ddot coefficients shrink by about Q/R0:
// at 3000 N s/m over boards the body hardly moves, Ddot is small, and 0.2 mm
// of deflection noise held the rear corners' dB 6-12 % low.
//
// This class follows the noise through the chain the signals take: the fast
// state-variable filter x_f (value, D', D''), each column's dependence on
// those states at this sample (the regressor's sensitivity: -1 on Ddot for a
// linear segment on its side, 0 off it), and the regression filter z_j of
// every column and of y. With w white of unit variance:
//   x_f(k) = Pf x_f(k-1) + Gf w(k)            (stationary: Cff)
//   z_j(k) = P z_j(k-1) + G a_j(k)^T x_f(k)
// its second moments propagate exactly, as 3x3 blocks (Cjf = E[z_j x_f^T],
// Cjl = E[z_j z_l^T]), so the output is E[psi_n psi_n^T] and E[psi_n y_n]
// of this sample per unit noise variance. Exact for a regressor linear in
// the filter's states between side changes (the linear model), first order
// for the piecewise and root terms. The side itself is taken as given.
// Fixed size, no allocation: channels that never depended on the noise
// (friction, and zB'' from the body accelerometer) are skipped.

#include <Eigen/Core>

#include <array>

namespace suspension::estimation {

// Stationary covariance of x(k) = A x(k-1) + B w(k), w white with unit
// variance: the sum of A^k B B^T A^kT, by doubling.
template <int S>
Eigen::Matrix<double, S, S> stationary_covariance(const Eigen::Matrix<double, S, S>& a,
                                                  const Eigen::Matrix<double, S, 1>& b) {
  Eigen::Matrix<double, S, S> c = b * b.transpose(), power = a;
  for (int i = 0; i < 40; ++i) {  // covers A^(2^40): any pole inside the unit circle
    c += power * c * power.transpose();
    power = power * power;
  }
  return c;
}

// Channels: the N regressor columns, then the output (index N).
template <int N>
class RegressorNoise {
 public:
  static constexpr int kChannels = N + 1;
  using Matrix3 = Eigen::Matrix3d;
  using Vector3 = Eigen::Vector3d;
  // Row j: d(channel j) / d(fast filter's value, D', D'').
  using Sensitivity = Eigen::Matrix<double, kChannels, 3>;
  using Covariance = Eigen::Matrix<double, kChannels, kChannels>;

  RegressorNoise() = default;
  // The fast filter (the signal's own states) and the regression filter
  // (the same for every channel) as discretised, x(k) = phi x(k-1) + gamma u(k).
  RegressorNoise(const Matrix3& fast_phi, const Vector3& fast_gamma, const Matrix3& regression_phi,
                 const Vector3& regression_gamma)
      : fast_phi_(fast_phi),
        regression_phi_(regression_phi),
        regression_gamma_(regression_gamma),
        fast_covariance_(stationary_covariance<3>(fast_phi, fast_gamma)) {
    for (auto& c : cross_) c.setZero();
    for (auto& row : channel_) {
      for (auto& c : row) c.setZero();
    }
  }

  // One sample: the sensitivities of this sample's regressor and output to
  // the fast filter's states. Updates the second moments.
  void step(const Sensitivity& a) {
    for (int j = 0; j < kChannels; ++j) {
      if (!active_[j] && a.row(j).squaredNorm() > 0.0) active_[j] = true;
    }
    // E[z_j(k-1) x_f(k)^T] = Cjf(k-1) Pf^T, before anything is overwritten.
    std::array<Matrix3, kChannels> previous_cross;
    std::array<Vector3, kChannels> input_cross;  // E[x_f(k) u_j(k)] = Cff a_j
    for (int j = 0; j < kChannels; ++j) {
      if (!active_[j]) continue;
      previous_cross[j] = cross_[j] * fast_phi_.transpose();
      input_cross[j] = fast_covariance_ * a.row(j).transpose();
    }
    for (int j = 0; j < kChannels; ++j) {
      if (!active_[j]) continue;
      // E[z_j(k-1) u_l(k)] = E[z_j(k-1) x_f(k)^T] a_l.
      for (int l = j; l < kChannels; ++l) {
        if (!active_[l]) continue;
        const Vector3 jl = previous_cross[j] * a.row(l).transpose();
        const Vector3 lj = previous_cross[l] * a.row(j).transpose();
        const double inputs = a.row(j).dot(input_cross[l]);
        Matrix3 c = regression_phi_ * channel_[j][l] * regression_phi_.transpose();
        c += regression_phi_ * jl * regression_gamma_.transpose();
        c += regression_gamma_ * lj.transpose() * regression_phi_.transpose();
        c += inputs * regression_gamma_ * regression_gamma_.transpose();
        channel_[j][l] = c;
        if (l != j) channel_[l][j] = c.transpose();
      }
    }
    for (int j = 0; j < kChannels; ++j) {
      if (!active_[j]) continue;
      cross_[j] = regression_phi_ * previous_cross[j] + regression_gamma_ * input_cross[j].transpose();
    }
  }

  // E[channel_j channel_l] of the filtered values, per unit noise variance.
  Covariance value_covariance() const {
    Covariance c = Covariance::Zero();
    for (int j = 0; j < kChannels; ++j) {
      if (!active_[j]) continue;
      for (int l = 0; l < kChannels; ++l) {
        if (active_[l]) c(j, l) = channel_[j][l](0, 0);
      }
    }
    return c;
  }

 private:
  Matrix3 fast_phi_ = Matrix3::Zero(), regression_phi_ = Matrix3::Zero();
  Vector3 regression_gamma_ = Vector3::Zero();
  Matrix3 fast_covariance_ = Matrix3::Zero();
  std::array<bool, kChannels> active_{};
  std::array<Matrix3, kChannels> cross_{};                           // E[z_j x_f^T]
  std::array<std::array<Matrix3, kChannels>, kChannels> channel_{};  // E[z_j z_l^T]
};

}  // namespace suspension::estimation
