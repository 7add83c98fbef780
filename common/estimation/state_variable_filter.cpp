#include "estimation/state_variable_filter.h"

#include <unsupported/Eigen/MatrixFunctions>

#include <numbers>

namespace suspension::estimation {

StateVariableFilter::StateVariableFilter(double cutoff_hz, double dt_s) {
  const double w = 2.0 * std::numbers::pi * cutoff_hz;
  // Zero-order-hold discretisation: exp([[A, B], [0, 0]] dt) = [[Phi, Gamma], [0, 1]].
  Eigen::Matrix4d augmented = Eigen::Matrix4d::Zero();
  augmented(0, 1) = 1.0;
  augmented(1, 2) = 1.0;
  augmented(2, 0) = -w * w * w;
  augmented(2, 1) = -2.0 * w * w;
  augmented(2, 2) = -2.0 * w;
  augmented(2, 3) = w * w * w;
  const Eigen::Matrix4d e = (augmented * dt_s).exp();
  phi_ = e.topLeftCorner<3, 3>();
  gamma_ = e.topRightCorner<3, 1>();
}

}  // namespace suspension::estimation
