#pragma once
// State-variable filter: a third-order Butterworth low-pass
//   G(s) = w^3 / (s^3 + 2 w s^2 + 2 w^2 s + w^3)
// whose states are the filtered signal and its first and second
// derivatives, all proper (docs/equations.md section 4, "Derivatives"). Third
// order because D'' of (4.4) must come from a state, not from the input
// (a second-order filter's D'' passes the sampled input straight through).
// Applied with identical dynamics to every signal of a regression so that
// the filter cancels in the linear equations (4.1)/(4.4). Discretised
// exactly for a sample-and-hold input.

#include <Eigen/Core>

namespace suspension::estimation {

class StateVariableFilter {
 public:
  StateVariableFilter() = default;
  StateVariableFilter(double cutoff_hz, double dt_s);

  void step(double input) { x_ = phi_ * x_ + gamma_ * input; }
  double value() const { return x_[0]; }
  double derivative() const { return x_[1]; }
  double second_derivative() const { return x_[2]; }
  void reset(double value) { x_ = Eigen::Vector3d(value, 0.0, 0.0); }
  // The discretisation, x(k) = phi x(k-1) + gamma u(k), for what follows
  // signals through it (regressor_noise.h).
  const Eigen::Matrix3d& phi() const { return phi_; }
  const Eigen::Vector3d& gamma() const { return gamma_; }

 private:
  Eigen::Matrix3d phi_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d gamma_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d x_ = Eigen::Vector3d::Zero();
};

}  // namespace suspension::estimation
