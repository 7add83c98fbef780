#pragma once
// Recursive least squares with exponential forgetting (docs/equations.md
// section 4):
//   k = P psi / (lambda + psi^T P psi),  theta += k (y - psi^T theta),
//   P = (P - k psi^T P) / lambda
// Plain form, kept as the reference the square-root filter (dsfi.h) is
// compared against; it loses symmetry and definiteness on ill-conditioned
// data with forgetting. Fixed size, no allocation.

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

namespace suspension::estimation {

template <int N>
class Rls {
 public:
  using Vector = Eigen::Matrix<double, N, 1>;
  using Matrix = Eigen::Matrix<double, N, N>;

  // P0 = initial_covariance * I.
  explicit Rls(double forgetting = 1.0, double initial_covariance = 1e6) : lambda_(forgetting) {
    reset(initial_covariance);
  }

  void reset(double initial_covariance) {
    theta_.setZero();
    p_ = Matrix::Identity() * initial_covariance;
  }

  // One sample; returns the a priori error y - psi^T theta.
  double update(const Vector& psi, double y, double forgetting) {
    const Vector p_psi = p_ * psi;
    const double denominator = forgetting + psi.dot(p_psi);
    const Vector gain = p_psi / denominator;
    const double error = y - psi.dot(theta_);
    theta_ += gain * error;
    p_ = (p_ - gain * p_psi.transpose()) / forgetting;
    return error;
  }
  double update(const Vector& psi, double y) { return update(psi, y, lambda_); }

  const Vector& estimate() const { return theta_; }
  const Matrix& covariance() const { return p_; }
  Matrix information() const { return p_.inverse(); }
  Vector covariance_times(const Vector& g) const { return p_ * g; }
  // Eigenvalues of the (symmetrised) covariance, ascending.
  Vector covariance_eigenvalues() const {
    const Matrix symmetric = 0.5 * (p_ + p_.transpose());
    return Eigen::SelfAdjointEigenSolver<Matrix>(symmetric, Eigen::EigenvaluesOnly).eigenvalues();
  }
  double condition() const {
    const Vector e = covariance_eigenvalues();
    return e[N - 1] / e[0];
  }
  double forgetting() const { return lambda_; }
  double last_parameter_covariance() const { return p_(N - 1, N - 1); }

  void set_state(const Vector& theta, const Matrix& p) {
    theta_ = theta;
    p_ = p;
  }

 private:
  double lambda_;
  Vector theta_;
  Matrix p_;
};

}  // namespace suspension::estimation
