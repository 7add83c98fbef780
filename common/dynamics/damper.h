#pragma once
// Damper characteristics of the paper, as force on the body (up positive)
// for a deflection velocity Ddot (> 0 compression, docs/equations.md section 1).

#include <array>
#include <cmath>

namespace suspension::dynamics {

// Coulomb friction is smoothed over this deflection velocity so that the
// integrator does not meet a discontinuity at Ddot = 0 (tanh(Ddot/v)).
inline constexpr double kFrictionSmoothingMps = 1e-3;

inline double smooth_sign(double ddot_mps) {
  return std::tanh(ddot_mps / kFrictionSmoothingMps);
}

// (3.3): FD = dBl*Ddot + dBnl*|Ddot|^(1/2)*sign(Ddot) + F0*sign(Ddot), with
// its own coefficients for compression and rebound (n = 1.5, so the
// exponent 2/(1+2n) is 1/2; docs/equations.md section 2 fixes the paper's typo).
struct NonlinearDamper {
  double linear_compression_nspm = 0;
  double linear_rebound_nspm = 0;
  double sqrt_compression = 0;        // N/(m/s)^0.5
  double sqrt_rebound = 0;            // N/(m/s)^0.5
  double friction_compression_n = 0;  // F0 magnitude
  double friction_rebound_n = 0;

  double force(double ddot_mps) const { return viscous_force(ddot_mps) + friction_force(ddot_mps); }

  // The velocity-dependent part (what wears).
  double viscous_force(double ddot_mps) const {
    const bool compression = ddot_mps >= 0.0;
    const double linear = compression ? linear_compression_nspm : linear_rebound_nspm;
    const double root = compression ? sqrt_compression : sqrt_rebound;
    return linear * ddot_mps + root * std::sqrt(std::abs(ddot_mps)) * (compression ? 1.0 : -1.0);
  }
  double friction_force(double ddot_mps) const {
    return (ddot_mps >= 0.0 ? friction_compression_n : friction_rebound_n) * smooth_sign(ddot_mps);
  }
};

// (3.4): FD_i = dB_i * Ddot + Fgl_i on segment i, continuous ("bumpless").
// Three segments per side with breakpoints 0 < v13 < v35 (compression) and
// v46 < v24 < 0 (rebound), as the estimator's (4.12)-(4.14).
struct PiecewiseLinearDamper {
  // Slopes: [0] dB1 (0..v13), [1] dB3 (v13..v35), [2] dB5 (> v35) on
  // compression; [3] dB2 (v24..0), [4] dB4 (v46..v24), [5] dB6 (< v46).
  std::array<double, 6> slope_nspm{};
  double v13_mps = 0.1, v35_mps = 0.3, v24_mps = -0.1, v46_mps = -0.3;
  double friction_compression_n = 0;  // Fgl1: force at Ddot -> 0+
  double friction_rebound_n = 0;      // Fgl2 magnitude: force at Ddot -> 0- is -Fgl2

  double force(double ddot_mps) const {
    if (ddot_mps >= 0.0) {
      double f = friction_compression_n * smooth_sign(ddot_mps);
      f += slope_nspm[0] * std::min(ddot_mps, v13_mps);
      if (ddot_mps > v13_mps) f += slope_nspm[1] * (std::min(ddot_mps, v35_mps) - v13_mps);
      if (ddot_mps > v35_mps) f += slope_nspm[2] * (ddot_mps - v35_mps);
      return f;
    }
    double f = friction_rebound_n * smooth_sign(ddot_mps);
    f += slope_nspm[3] * std::max(ddot_mps, v24_mps);
    if (ddot_mps < v24_mps) f += slope_nspm[4] * (std::max(ddot_mps, v46_mps) - v24_mps);
    if (ddot_mps < v46_mps) f += slope_nspm[5] * (ddot_mps - v46_mps);
    return f;
  }
};

}  // namespace suspension::dynamics
