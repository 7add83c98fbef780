#include "estimation/stacked_tolerance_fit.h"

#include <algorithm>
#include <cmath>

namespace suspension::estimation {

StackedToleranceFit::StackedToleranceFit(Eigen::Index size)
    : scaled_(Eigen::MatrixXd::Zero(size, size)),
      scaled_s_(Eigen::VectorXd::Zero(size)),
      rotated_(Eigen::VectorXd::Zero(size)),
      b_(Eigen::VectorXd::Zero(size)),
      a_(Eigen::VectorXd::Zero(size)),
      eigen_(size) {}

double StackedToleranceFit::fit(const Eigen::MatrixXd& cross, const Eigen::VectorXd& s,
                                const Eigen::VectorXd& tolerance) {
  scaled_.noalias() = tolerance.asDiagonal() * cross * tolerance.asDiagonal();
  scaled_s_ = tolerance.cwiseProduct(s);
  eigen_.compute(scaled_);
  const auto& lambda = eigen_.eigenvalues();
  const auto& vectors = eigen_.eigenvectors();
  rotated_.noalias() = vectors.transpose() * scaled_s_;  // g in M's eigenvectors
  const double zero = 1e-12 * std::max(lambda.cwiseAbs().maxCoeff(), 1e-300);
  const double g_norm = rotated_.norm();
  // |b(mu)|^2 = sum g_i^2 / (lambda_i + mu)^2. A direction M does not see
  // and g has nothing in is left at 0 (the least-norm solution); one that
  // g has something in and M does not see has no finite solution at mu = 0.
  const auto norm_sq = [&](double mu) {
    double sum = 0;
    for (Eigen::Index i = 0; i < rotated_.size(); ++i) {
      const double l = std::max(lambda[i], 0.0) + mu;
      if (l > zero) {
        sum += rotated_[i] * rotated_[i] / (l * l);
      } else if (std::abs(rotated_[i]) > 1e-12 * g_norm) {
        return HUGE_VAL;
      }
    }
    return sum;
  };
  double mu = 0;
  if (norm_sq(0) > 1.0) {
    // |b(mu)| falls with mu and is below 1 at mu = |g|.
    double lo = 0, hi = std::max(g_norm, 1e-300);
    for (int k = 0; k < 200 && hi - lo > 1e-14 * hi; ++k) {
      const double mid = 0.5 * (lo + hi);
      (norm_sq(mid) > 1.0 ? lo : hi) = mid;
    }
    mu = hi;  // the side with |b| <= 1
  }
  double explained = 0;
  for (Eigen::Index i = 0; i < rotated_.size(); ++i) {
    const double l = std::max(lambda[i], 0.0);
    const double b = l + mu > zero ? rotated_[i] / (l + mu) : 0.0;
    explained += b * (2.0 * rotated_[i] - l * b);  // 2 g'b - b'Mb, per direction
    rotated_[i] = b;
  }
  b_.noalias() = vectors * rotated_;
  a_ = tolerance.cwiseProduct(b_);
  return std::max(explained, 0.0);
}

}  // namespace suspension::estimation
