#pragma once
// Classical fourth-order Runge-Kutta with storage allocated once, for a
// state of fixed size known at construction (the number of corners comes
// from configuration).

#include <Eigen/Core>

namespace suspension::dynamics {

class Rk4 {
 public:
  explicit Rk4(Eigen::Index size) : k1_(size), k2_(size), k3_(size), k4_(size), tmp_(size) {}

  // x(t+h) from x(t); f(t, x, dx) writes dx/dt into dx.
  template <typename Derivative>
  void step(double t, double h, Eigen::VectorXd& x, Derivative&& f) {
    f(t, x, k1_);
    tmp_ = x + (0.5 * h) * k1_;
    f(t + 0.5 * h, tmp_, k2_);
    tmp_ = x + (0.5 * h) * k2_;
    f(t + 0.5 * h, tmp_, k3_);
    tmp_ = x + h * k3_;
    f(t + h, tmp_, k4_);
    x += (h / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
  }

 private:
  Eigen::VectorXd k1_, k2_, k3_, k4_, tmp_;
};

}  // namespace suspension::dynamics
