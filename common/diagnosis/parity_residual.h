#pragma once
// Parity equation (6.2)/(6.3): with a linearised damper, (4.1) makes the
// deflection a first-order lag of the body acceleration,
//   D(s) / zB''(s) = K / (1 + T s),  K = mB / cB,  T = dB / cB,
// discretised for the sample time Ts:
//   a1 = -exp(-Ts/T),  b1 = K (1 - exp(-Ts/T)),
//   r(k) = D(k) + a1 D(k-1) - b1 zB''(k-1).
// Under a semi-active controller dB is the damping the valve realises (the
// corner knows what it commanded), so a1, b1 follow it every sample. Both
// signals pass the same low-pass first, which the linear model commutes
// with, so sensor noise does not drown the residual. The residual is
// returned divided by b1, in m/s^2: an accelerometer offset of a shows as
// -a whatever the damping, which keeps one threshold for every valve
// setting.

#include "estimation/state_variable_filter.h"

#include <cmath>

namespace suspension::diagnosis {

struct ParityParams {
  double body_mass_kg = 350;  // mB, from the fault-free identification
  double spring_npm = 22000;  // cB
  double dt_s = 0.001;
  double filter_cutoff_hz = 15;
};

class ParityResidual {
 public:
  ParityResidual() = default;
  explicit ParityResidual(const ParityParams& p)
      : p_(p), deflection_(p.filter_cutoff_hz, p.dt_s), accel_(p.filter_cutoff_hz, p.dt_s) {}

  // One sample; `damping_nspm` is the damping over the last sample.
  double step(double deflection_m, double body_accel_mps2, double damping_nspm) {
    deflection_.step(deflection_m);
    accel_.step(body_accel_mps2);
    const double d = deflection_.value(), a = accel_.value();
    double r = 0;
    if (have_last_) {
      const double t = std::max(damping_nspm, 1.0) / p_.spring_npm;
      const double e = std::exp(-p_.dt_s / t);
      const double a1 = -e;
      const double b1 = p_.body_mass_kg / p_.spring_npm * (1.0 - e);
      r = (d + a1 * last_deflection_ - b1 * last_accel_) / b1;  // (6.3), in m/s^2
    }
    last_deflection_ = d;
    last_accel_ = a;
    have_last_ = true;
    return r;
  }
  double filtered_deflection_velocity_mps() const { return deflection_.derivative(); }
  const ParityParams& params() const { return p_; }

 private:
  ParityParams p_;
  estimation::StateVariableFilter deflection_, accel_;
  double last_deflection_ = 0, last_accel_ = 0;
  bool have_last_ = false;
};

}  // namespace suspension::diagnosis
