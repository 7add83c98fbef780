#pragma once
// Discrete algebraic Riccati equation
//   P = A'PA - (A'PB + S)(R + B'PB)^-1 (B'PA + S') + Q
// solved by the structured doubling algorithm (Chu, Fan, Lin 2005): the
// cross term S is removed (A <- A - B R^-1 S', Q <- Q - S R^-1 S'), then
//   A_{k+1} = A_k (I + G_k H_k)^-1 A_k
//   G_{k+1} = G_k + A_k (I + G_k H_k)^-1 G_k A_k'
//   H_{k+1} = H_k + A_k' H_k (I + G_k H_k)^-1 A_k,   G_0 = B R^-1 B', H_0 = Q
// with H_k -> P quadratically. Doubling matters here: at 1 kHz the body
// mode's closed-loop pole sits near 1, where the plain Riccati iteration
// needs tens of thousands of steps. The same solver gives the LQ gain and,
// by duality, the steady-state Kalman gain of the observer. Fixed size, no
// allocation: the adaptation level may redesign while the loop runs.

#include <Eigen/Core>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>

namespace suspension::control {

template <int N, int M>
struct RiccatiSolution {
  Eigen::Matrix<double, N, N> p;
  Eigen::Matrix<double, M, N> gain;  // K = (R + B'PB)^-1 (B'PA + S'), u = -K x
  int iterations = 0;
  double residual = 0;  // max |P - riccati(P)| / max(1, max |P|)
  bool converged = false;
};

template <int N, int M>
RiccatiSolution<N, M> solve_dare(const Eigen::Matrix<double, N, N>& a, const Eigen::Matrix<double, N, M>& b,
                                 const Eigen::Matrix<double, N, N>& q, const Eigen::Matrix<double, M, M>& r,
                                 const Eigen::Matrix<double, N, M>& s = Eigen::Matrix<double, N, M>::Zero(),
                                 int max_iterations = 60, double tolerance = 1e-13) {
  using MatrixN = Eigen::Matrix<double, N, N>;
  using MatrixM = Eigen::Matrix<double, M, M>;
  const MatrixM r_inv = r.inverse();
  MatrixN ak = a - b * r_inv * s.transpose();
  MatrixN gk = b * r_inv * b.transpose();
  MatrixN hk = q - s * r_inv * s.transpose();
  hk = 0.5 * (hk + hk.transpose());
  RiccatiSolution<N, M> out;
  for (int k = 0; k < max_iterations; ++k) {
    const MatrixN w_inv = (MatrixN::Identity() + gk * hk).inverse();
    const MatrixN a_next = ak * w_inv * ak;
    const MatrixN g_next = gk + ak * w_inv * gk * ak.transpose();
    const MatrixN h_next = hk + ak.transpose() * hk * w_inv * ak;
    const double change = (h_next - hk).cwiseAbs().maxCoeff();
    ak = a_next;
    gk = 0.5 * (g_next + g_next.transpose());
    hk = 0.5 * (h_next + h_next.transpose());
    out.iterations = k + 1;
    if (change <= tolerance * std::max(1.0, hk.cwiseAbs().maxCoeff())) {
      out.converged = true;
      break;
    }
  }
  out.p = hk;
  const MatrixM denominator = r + b.transpose() * hk * b;
  out.gain = denominator.inverse() * (b.transpose() * hk * a + s.transpose());
  const MatrixN riccati = a.transpose() * hk * a - (a.transpose() * hk * b + s) * out.gain + q;
  out.residual = (riccati - hk).cwiseAbs().maxCoeff() / std::max(1.0, hk.cwiseAbs().maxCoeff());
  out.converged = out.converged && std::isfinite(out.residual) && out.residual < 1e-8;
  return out;
}

}  // namespace suspension::control
