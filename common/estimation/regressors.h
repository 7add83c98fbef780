#pragma once
// Linear-in-parameters forms y = psi^T theta (4.9) of the paper's
// estimation equations, each with the conversion of the normalised vector
// back to physical parameters. Sign conventions: docs/equations.md section 1;
// Fgl1 (compression) and Fgl2 (rebound) are signed as in the paper
// (Fig. 7: +100 N / -50 N); PhysicalEstimate reports friction magnitudes.
//
// All of them come from (4.1), D = -(1/cB) FD(Ddot) + (mB/cB) zB'', except
// the diagnosis form, which is (3.1) solved for mB zB''. For (4.4) the
// signal conditioner passes zB'' rebuilt as zW'' - D''.

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace suspension::estimation {

// Filtered signals of one sample (state_variable_filter.h), SI units.
struct RegressionSignals {
  double deflection_m = 0;             // D
  double deflection_velocity_mps = 0;  // Ddot, > 0 compression
  double deflection_accel_mps2 = 0;    // D''
  double body_accel_mps2 = 0;          // zB'' (or zW'' - D'' for (4.4))
  // Commanded damping over the nominal one (the diagnosis form under a
  // semi-active controller; 1 for a fixed damper).
  double damping_ratio = 1;
  // The velocity that decides the side (compression or rebound, the sign of
  // Fgl) when it is not Ddot itself: a less noisy, zero-lag estimate
  // (corner_estimator.h). NaN: Ddot decides.
  double side_velocity_mps = std::numeric_limits<double>::quiet_NaN();
  // d zB'' / d D'': -1 when zB'' is rebuilt as zW'' - D'' for (4.4), so that
  // the deflection noise is followed into it (regressor_noise.h).
  double body_accel_per_deflection_accel = 0;
  double side_velocity() const { return std::isnan(side_velocity_mps) ? deflection_velocity_mps : side_velocity_mps; }
  bool compression() const { return side_velocity() >= 0; }
};

inline constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();

struct PhysicalEstimate {
  double body_mass_kg = kUnknown;
  double spring_stiffness_npm = kUnknown;
  double damping_compression_nspm = kUnknown;  // the first segment or the linear term
  double damping_rebound_nspm = kUnknown;
  double friction_compression_n = kUnknown;  // |Fgl1|
  double friction_rebound_n = kUnknown;      // |Fgl2|
  std::array<double, 6> segment_damping_nspm{kUnknown, kUnknown, kUnknown, kUnknown, kUnknown, kUnknown};
  double sqrt_compression = kUnknown;  // dBnl1, N/(m/s)^0.5
  double sqrt_rebound = kUnknown;      // dBnl2
};

// (4.1) with one linear segment per side: theta = (1/cB) [dB1 dB2 Fgl1 Fgl2 mB].
struct LinearDamperModel {
  static constexpr int kParams = 5;
  using Vector = Eigen::Matrix<double, kParams, 1>;
  double spring_stiffness_npm;  // cB, known

  double output(const RegressionSignals& s) const { return s.deflection_m; }
  Vector regressor(const RegressionSignals& s) const {
    const double v = s.deflection_velocity_mps;
    Vector psi;
    if (s.compression()) {
      psi << -v, 0, -1, 0, s.body_accel_mps2;
    } else {
      psi << 0, -v, 0, -1, s.body_accel_mps2;
    }
    return psi;
  }
  PhysicalEstimate physical(const Vector& theta) const {
    const Vector p = theta * spring_stiffness_npm;
    PhysicalEstimate e;
    e.damping_compression_nspm = p[0];
    e.damping_rebound_nspm = p[1];
    e.friction_compression_n = std::abs(p[2]);
    e.friction_rebound_n = std::abs(p[3]);
    e.body_mass_kg = p[4];
    e.spring_stiffness_npm = spring_stiffness_npm;
    return e;
  }
  double damper_force(const Vector& theta, double v) const {
    const Vector p = theta * spring_stiffness_npm;
    return v >= 0 ? p[0] * v + p[2] : p[1] * v + p[3];
  }
};

// Six-segment piecewise-linear damper (4.12)-(4.14):
// theta = (1/cB) [dB1 dB2 dB3 dB4 dB5 dB6 Fgl1 Fgl2 mB]; odd indices
// compression with 0 < v13 < v35, even rebound with v46 < v24 < 0.
struct PiecewiseDamperModel {
  static constexpr int kParams = 9;
  using Vector = Eigen::Matrix<double, kParams, 1>;
  double spring_stiffness_npm;
  double v13 = 0.1, v35 = 0.3, v24 = -0.1, v46 = -0.3;

  double output(const RegressionSignals& s) const { return s.deflection_m; }
  Vector regressor(const RegressionSignals& s) const {
    const double v = s.deflection_velocity_mps;
    Vector psi = Vector::Zero();
    psi[8] = s.body_accel_mps2;
    if (s.compression()) {
      psi[6] = -1;
      psi[0] = -std::min(v, v13);
      if (v > v13) psi[2] = -(std::min(v, v35) - v13);
      if (v > v35) psi[4] = -(v - v35);
    } else {
      psi[7] = -1;
      psi[1] = -std::max(v, v24);
      if (v < v24) psi[3] = -(std::max(v, v46) - v24);
      if (v < v46) psi[5] = -(v - v46);
    }
    return psi;
  }
  PhysicalEstimate physical(const Vector& theta) const {
    const Vector p = theta * spring_stiffness_npm;
    PhysicalEstimate e;
    for (int i = 0; i < 6; ++i) e.segment_damping_nspm[static_cast<std::size_t>(i)] = p[i];
    e.damping_compression_nspm = p[0];
    e.damping_rebound_nspm = p[1];
    e.friction_compression_n = std::abs(p[6]);
    e.friction_rebound_n = std::abs(p[7]);
    e.body_mass_kg = p[8];
    e.spring_stiffness_npm = spring_stiffness_npm;
    return e;
  }
  double damper_force(const Vector& theta, double v) const {
    RegressionSignals s;
    s.deflection_velocity_mps = v;
    const Vector psi = regressor(s);
    // D = psi^T theta with zB'' = 0 gives -FD / cB.
    return -psi.dot(theta) * spring_stiffness_npm;
  }
};

// Linear plus square-root damper (4.15)-(4.18):
// theta = (1/cB) [dBl1 dBnl1 dBl2 dBnl2 Fgl1 Fgl2 mB].
struct NonlinearDamperModel {
  static constexpr int kParams = 7;
  using Vector = Eigen::Matrix<double, kParams, 1>;
  double spring_stiffness_npm;

  double output(const RegressionSignals& s) const { return s.deflection_m; }
  Vector regressor(const RegressionSignals& s) const {
    const double v = s.deflection_velocity_mps;
    Vector psi;
    // Near a crossing the side and Ddot can disagree by a little; the root
    // then takes 0, not NaN.
    if (s.compression()) {
      psi << -v, -std::sqrt(std::max(v, 0.0)), 0, 0, -1, 0, s.body_accel_mps2;
    } else {
      psi << 0, 0, -v, std::sqrt(std::max(-v, 0.0)), 0, -1, s.body_accel_mps2;
    }
    return psi;
  }
  PhysicalEstimate physical(const Vector& theta) const {
    const Vector p = theta * spring_stiffness_npm;
    PhysicalEstimate e;
    e.damping_compression_nspm = p[0];
    e.sqrt_compression = p[1];
    e.damping_rebound_nspm = p[2];
    e.sqrt_rebound = p[3];
    e.friction_compression_n = std::abs(p[4]);
    e.friction_rebound_n = std::abs(p[5]);
    e.body_mass_kg = p[6];
    e.spring_stiffness_npm = spring_stiffness_npm;
    return e;
  }
  double damper_force(const Vector& theta, double v) const {
    const Vector p = theta * spring_stiffness_npm;
    return v >= 0 ? p[0] * v + p[1] * std::sqrt(v) + p[4] : p[2] * v - p[3] * std::sqrt(-v) + p[5];
  }
};

// Diagnosis form (Table 4): mB zB'' = cB D + dB_side Ddot + Fgl_side with
// mB known; theta = [cB dB1 dB2 Fgl1 Fgl2] in physical units already. Under
// a semi-active controller the valve's damping is known up to its scale:
// the Ddot column is weighted by damping_ratio (commanded / nominal), so
// dB_side is the damping the damper delivers at the nominal command.
struct DiagnosisModel {
  static constexpr int kParams = 5;
  using Vector = Eigen::Matrix<double, kParams, 1>;
  double body_mass_kg;

  double output(const RegressionSignals& s) const { return body_mass_kg * s.body_accel_mps2; }
  Vector regressor(const RegressionSignals& s) const {
    const double v = s.deflection_velocity_mps;
    const double weighted = v * s.damping_ratio;
    Vector psi;
    if (v >= 0) {
      psi << s.deflection_m, weighted, 0, 1, 0;
    } else {
      psi << s.deflection_m, 0, weighted, 0, 1;
    }
    return psi;
  }
  PhysicalEstimate physical(const Vector& theta) const {
    PhysicalEstimate e;
    e.spring_stiffness_npm = theta[0];
    e.damping_compression_nspm = theta[1];
    e.damping_rebound_nspm = theta[2];
    e.friction_compression_n = std::abs(theta[3]);
    e.friction_rebound_n = std::abs(theta[4]);
    e.body_mass_kg = body_mass_kg;
    return e;
  }
  double damper_force(const Vector& theta, double v) const {
    return v >= 0 ? theta[1] * v + theta[3] : theta[2] * v + theta[4];
  }
};

}  // namespace suspension::estimation
