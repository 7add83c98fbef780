#pragma once
// Realising a force demand with the corner's actuator (Table 1, section 5).
//
// Every feedback law produces the desired suspension force F_des on the
// body (up positive, the spring's cB D excluded). With the base damping
// dB0 the extra force is dFu = F_des - dB0 Ddot, and
//   semi-active damper (5.4):  dB = dB0 + dFDu / Ddot = F_des / Ddot,
//     clipped to [dB_min, dB_max]; a damper only dissipates, so a demand
//     against Ddot gets dB_min; near Ddot = 0 the division is meaningless
//     and the last setting is held;
//   variable spring (5.3):     cB = cB0 + dFSu / D, clipped, held near D = 0;
//   active actuator:           dFu itself, within its force limit (the
//     passive damper stays at dB0).
// Fade compensation (parameter feedback, Fig. 12) divides the damping
// demand by the estimated ratio of realised to commanded damping.

#include <algorithm>
#include <cmath>

namespace suspension::control {

struct SemiActiveRealisationParams {
  double damping_min_nspm = 100;
  double damping_max_nspm = 5000;
  double min_deflection_velocity_mps = 0.005;  // division guard
};

class SemiActiveRealisation {
 public:
  SemiActiveRealisation() = default;
  SemiActiveRealisation(const SemiActiveRealisationParams& params, double initial_damping_nspm)
      : params_(params), last_nspm_(clip(initial_damping_nspm)) {}

  // (5.4): the damping that produces `desired_force_n` at `ddot_mps`;
  // `fade` is the realised/commanded ratio (1: a healthy damper).
  double damping_for_force(double desired_force_n, double ddot_mps, double fade = 1.0) {
    if (std::abs(ddot_mps) < params_.min_deflection_velocity_mps) return last_nspm_;
    double wanted = desired_force_n / ddot_mps;  // < 0: the force would have to be active
    if (fade > 0) wanted /= fade;
    last_nspm_ = clip(wanted);
    return last_nspm_;
  }
  // A damping demand straight through (passive, on-off skyhook, fail-safe).
  double damping(double damping_nspm, double fade = 1.0) {
    last_nspm_ = clip(fade > 0 ? damping_nspm / fade : damping_nspm);
    return last_nspm_;
  }
  double clip(double damping_nspm) const {
    return std::clamp(damping_nspm, params_.damping_min_nspm, params_.damping_max_nspm);
  }
  double last_damping_nspm() const { return last_nspm_; }
  const SemiActiveRealisationParams& params() const { return params_; }

 private:
  SemiActiveRealisationParams params_;
  double last_nspm_ = 1500;
};

struct SpringRealisationParams {
  double nominal_npm = 22000;  // cB0
  double min_npm = 15000;
  double max_npm = 35000;
  double min_deflection_m = 0.002;  // division guard of (5.3)
};

class SpringRealisation {
 public:
  SpringRealisation() = default;
  explicit SpringRealisation(const SpringRealisationParams& params) : params_(params), last_npm_(params.nominal_npm) {}

  // (5.3): cB = cB0 + dFSu / D.
  double stiffness_for_force(double extra_force_n, double deflection_m) {
    if (std::abs(deflection_m) < params_.min_deflection_m) return last_npm_;
    last_npm_ = clip(params_.nominal_npm + extra_force_n / deflection_m);
    return last_npm_;
  }
  // The same for a force proportional to D (dFSu = k D): cB = cB0 + k.
  double stiffness_for_gain(double extra_stiffness_npm) {
    last_npm_ = clip(params_.nominal_npm + extra_stiffness_npm);
    return last_npm_;
  }
  double clip(double stiffness_npm) const { return std::clamp(stiffness_npm, params_.min_npm, params_.max_npm); }
  double last_stiffness_npm() const { return last_npm_; }

 private:
  SpringRealisationParams params_;
  double last_npm_ = 22000;
};

inline double clip_active_force(double force_n, double limit_n) {
  return std::clamp(force_n, -limit_n, limit_n);
}

}  // namespace suspension::control
