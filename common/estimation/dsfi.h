#pragma once
// DSFI: discrete square-root filtering in information form (Isermann;
// docs/equations.md section 4). Keeps an upper-triangular S with S^T S = P^-1
// (the information matrix) and b = S theta. Each sample stacks
//   [sqrt(lambda) S ; psi^T],  [sqrt(lambda) b ; y]
// restores the triangle with Givens rotations and solves S theta = b by back
// substitution. The information matrix is never formed while updating, so it
// stays symmetric positive definite by construction where plain RLS
// (rls.h) degrades. Fixed size (or Eigen::Dynamic with the size given once
// at construction); no allocation per update.

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <cmath>

namespace suspension::estimation {

template <int N>
class Dsfi {
 public:
  using Vector = Eigen::Matrix<double, N, 1>;
  using Matrix = Eigen::Matrix<double, N, N>;

  // P0 = initial_covariance * I, i.e. S0 = I / sqrt(initial_covariance).
  // `size` is only read for N = Eigen::Dynamic.
  explicit Dsfi(double forgetting = 1.0, double initial_covariance = 1e6, int size = N < 0 ? 0 : N)
      : lambda_(forgetting), n_(N < 0 ? size : N), s_(n_, n_), b_(n_), theta_(n_), row_(n_) {
    reset(initial_covariance);
  }

  void reset(double initial_covariance) {
    s_ = Matrix::Identity(n_, n_) / std::sqrt(initial_covariance);
    b_.setZero();
    theta_.setZero();
  }
  int size() const { return n_; }

  // One sample with forgetting factor `forgetting`; returns the a priori
  // error y - psi^T theta.
  double update(const Vector& psi, double y, double forgetting) {
    const double error = y - psi.dot(theta_);
    const double root = std::sqrt(forgetting);
    s_ *= root;
    b_ *= root;
    Vector& row = row_;
    row = psi;
    double row_y = y;
    for (int k = 0; k < n_; ++k) {
      const double below = row[k];
      if (below == 0.0) continue;
      const double diagonal = s_(k, k);
      const double rho = std::hypot(diagonal, below);
      const double c = diagonal / rho;
      const double s = below / rho;
      for (int j = k; j < n_; ++j) {
        const double upper = s_(k, j);
        s_(k, j) = c * upper + s * row[j];
        row[j] = -s * upper + c * row[j];
      }
      const double upper_b = b_[k];
      b_[k] = c * upper_b + s * row_y;
      row_y = -s * upper_b + c * row_y;
    }
    posterior_residual_ = row_y;
    solve();
    return error;
  }
  double update(const Vector& psi, double y) { return update(psi, y, lambda_); }

  const Vector& estimate() const { return theta_; }
  const Matrix& root_information() const { return s_; }
  Matrix information() const { return s_.transpose() * s_; }
  Matrix covariance() const {
    const Matrix s_inverse = s_.template triangularView<Eigen::Upper>().solve(Matrix::Identity(n_, n_));
    return s_inverse * s_inverse.transpose();
  }
  // P g = S^-1 S^-T g, by two triangular solves (P is never formed).
  Vector covariance_times(const Vector& g) const {
    const auto s = s_.template triangularView<Eigen::Upper>();
    return s.solve(s.transpose().solve(g));
  }
  // Eigenvalues of the information matrix, ascending (the estimate's
  // quality: a small one is a direction the data did not excite).
  Vector information_eigenvalues() const {
    return Eigen::SelfAdjointEigenSolver<Matrix>(information(), Eigen::EigenvaluesOnly).eigenvalues();
  }
  double condition() const {
    const Vector e = information_eigenvalues();
    return e[n_ - 1] / e[0];
  }
  // Variance factor of the last parameter, P(N-1, N-1): the last row of the
  // inverse of an upper-triangular S holds only 1 / S(N-1, N-1). O(1), for
  // the per-sample path.
  double last_parameter_covariance() const {
    const double d = s_(n_ - 1, n_ - 1);
    return 1.0 / (d * d);
  }
  // Smallest diagonal of S squared: a cheap lower bound proxy of the
  // information in the least excited direction, for the wind-up guard.
  double min_information_diagonal() const { return s_.diagonal().array().square().minCoeff(); }
  double posterior_residual() const { return posterior_residual_; }
  double forgetting() const { return lambda_; }

  void set_state(const Matrix& s, const Vector& b) {
    s_ = s.template triangularView<Eigen::Upper>();
    b_ = b;
    solve();
  }
  const Vector& rhs() const { return b_; }

 private:
  void solve() {
    // Back substitution; a direction with no information keeps its value.
    for (int k = n_ - 1; k >= 0; --k) {
      double sum = b_[k];
      for (int j = k + 1; j < n_; ++j) sum -= s_(k, j) * theta_[j];
      if (std::abs(s_(k, k)) > 1e-300) theta_[k] = sum / s_(k, k);
    }
  }

  double lambda_;
  int n_;
  Matrix s_;
  Vector b_;
  Vector theta_;
  Vector row_;  // scratch of update()
  double posterior_residual_ = 0;
};

}  // namespace suspension::estimation
