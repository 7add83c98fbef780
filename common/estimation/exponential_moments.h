#pragma once
// Exponentially weighted mean and variance of a signal, alpha = 1 -
// exp(-dt / window): the windows of the excitation indicator (Fig. 5) and of
// the rig gate.

#include <cmath>

namespace suspension::estimation {

struct ExponentialMoments {
  double mean = 0, variance = 0;
  void add(double x, double alpha) {
    const double d = x - mean;
    mean += alpha * d;
    variance = (1.0 - alpha) * (variance + alpha * d * d);
  }
  double std() const { return std::sqrt(variance); }
};

}  // namespace suspension::estimation
