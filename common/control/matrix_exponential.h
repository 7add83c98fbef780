#pragma once
// Matrix exponential for the small fixed-size matrices of the design models
// (scaling and squaring of a Taylor series), and zero-order-hold
// discretisation of x' = A x + B u built on it. Design-time code: it runs
// when a controller is (re)designed, not every sample, but it allocates
// nothing either, so the slow adaptation level may call it.

#include <Eigen/Core>

#include <cmath>

namespace suspension::control {

template <int N>
Eigen::Matrix<double, N, N> matrix_exponential(const Eigen::Matrix<double, N, N>& a) {
  using Matrix = Eigen::Matrix<double, N, N>;
  const double norm = a.cwiseAbs().rowwise().sum().maxCoeff();
  int squarings = 0;
  if (norm > 0.5) squarings = static_cast<int>(std::ceil(std::log2(norm / 0.5)));
  const Matrix scaled = a / std::ldexp(1.0, squarings);
  // |scaled| <= 0.5: 14 terms of the series reach double precision.
  Matrix term = Matrix::Identity();
  Matrix sum = Matrix::Identity();
  for (int k = 1; k <= 14; ++k) {
    term = term * scaled / static_cast<double>(k);
    sum += term;
  }
  for (int s = 0; s < squarings; ++s) sum = sum * sum;
  return sum;
}

template <int N, int M>
struct DiscreteSystem {
  Eigen::Matrix<double, N, N> a;
  Eigen::Matrix<double, N, M> b;
};

// Exact for an input held over each sample: exp([[A B];[0 0]] dt).
template <int N, int M>
DiscreteSystem<N, M> discretize_zoh(const Eigen::Matrix<double, N, N>& a, const Eigen::Matrix<double, N, M>& b,
                                    double dt_s) {
  Eigen::Matrix<double, N + M, N + M> augmented = Eigen::Matrix<double, N + M, N + M>::Zero();
  augmented.template topLeftCorner<N, N>() = a * dt_s;
  augmented.template topRightCorner<N, M>() = b * dt_s;
  const Eigen::Matrix<double, N + M, N + M> e = matrix_exponential<N + M>(augmented);
  return {e.template topLeftCorner<N, N>(), e.template topRightCorner<N, M>()};
}

}  // namespace suspension::control
