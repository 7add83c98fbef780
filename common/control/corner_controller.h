#pragma once
// One corner's suspension controller (section 5, Fig. 12): every sample the
// observer (suspension_observer.h) gives the states, a feedback law gives
// the desired suspension force, the supervisor's demand is merged in, and
// the corner's actuator realises it (realisation.h). A slow adaptation level
// redesigns the LQ from the estimated body mass, and a parameter-feedback
// level compensates a fading damper (fade_estimator.h).
//
// Feedback laws, as the desired force F_des on the body (the spring's
// cB D excluded; Ddot = zW' - zB', compression positive):
//   PASSIVE         F_des = dB0 Ddot
//   SKYHOOK         F_des = -c_sky zB'                      (realisable while zB' Ddot <= 0)
//   SKYHOOK_ON_OFF  dB = dB_max while zB' Ddot < 0, else dB_min
//   GROUNDHOOK      F_des = c_gnd zW'                       (the wheel's sky damper)
//   HYBRID          F_des = a (-c_sky zB') + (1 - a) c_gnd zW'
//   LQ, ADAPTIVE_LQ F_des = dB0 Ddot + dFu,  dFu = -K x     (quarter_car_design.h)
//
// Merge with the supervisor (roll/pitch coordination): its force demand
// adds to F_des (its forces are body-mode, the local ones heave and wheel);
// its damping demand, when given, is a floor on the damping (manoeuvres ask
// for a firmer car, never a softer one); fail-safe overrides everything. A
// PASSIVE corner takes no force demand (it is the fixed reference).
//
// Realisation with the fitted actuators (Table 1, Fig. 10):
//   active actuator:    dFu = F_des - dB0 Ddot, damper held at dB0;
//   damper and spring:  the deflection part of -K x to the spring (5.3),
//                       the rest to the damper (5.4);
//   spring only:        dFu through (5.3);
//   damper only:        F_des through (5.4) over the valve's horizon
//                       (predictive_realisation.h; at one instant when
//                       realisation_horizon_s is 0, and for on-off skyhook).
// Bounded time, no allocation per sample (redesign included).

#include "control/controller_settings.h"
#include "control/fade_estimator.h"
#include "control/predictive_realisation.h"
#include "control/quarter_car_design.h"
#include "control/realisation.h"
#include "control/suspension_observer.h"
#include "dynamics/lag.h"

#include <cstdint>
#include <limits>

namespace suspension::control {

struct CornerControllerParams {
  ControllerSettings settings;
  QuarterCarDesignParams design;  // nominal; dB0 = passive_damping_nspm
  ObserverParams observer;
  double dt_s = 0.001;
  bool semi_active = true;
  SemiActiveRealisationParams damper;
  double valve_time_constant_s = 0.008, valve_dead_time_s = 0.002;
  bool active_fitted = false;
  double active_force_limit_n = 3000;
  bool spring_fitted = false;
  SpringRealisationParams spring;
};

struct ControlInputs {
  double deflection_m = 0;                                                  // measured D
  double body_accel_mps2 = 0;                                               // measured zB''
  double body_mass_estimate_kg = std::numeric_limits<double>::quiet_NaN();  // for adaptation
  double supervisor_force_n = 0;
  double supervisor_damping_nspm = std::numeric_limits<double>::quiet_NaN();
  bool fail_safe = false;
  double fail_safe_damping_nspm = 2000;
};

struct ControlOutputs {
  double desired_force_n = 0;  // F_des after the merge
  double damping_nspm = 0;     // valve demand
  double active_force_n = std::numeric_limits<double>::quiet_NaN();
  double spring_stiffness_npm = std::numeric_limits<double>::quiet_NaN();
  double fade = 1;  // realised / commanded damping, as used
};

struct AdaptationState {
  double design_body_mass_kg = 0;
  double design_damping_nspm = 0;
  std::uint64_t redesigns = 0;
  std::uint64_t failed_redesigns = 0;
  double last_redesign_s = -1;
};

class CornerController {
 public:
  explicit CornerController(const CornerControllerParams& params);

  ControlOutputs step(const ControlInputs& inputs, double t_s);

  const ObservedStates& states() const { return states_; }
  const LqDesign& design() const { return design_; }
  const AdaptationState& adaptation() const { return adaptation_; }
  const FadeEstimator& fade_estimator() const { return fade_; }
  const CornerControllerParams& params() const { return params_; }
  ControllerKind kind() const { return params_.settings.kind; }
  // The gain in use (blending from the previous design to the new one).
  Eigen::Matrix<double, 1, 4> gain(double t_s) const;
  // Changes the passive base setting dB0 (the conflict sweep).
  void set_base_damping(double damping_nspm);

 private:
  // The feedback law's desired force on states `s` (those predicted over
  // the lag, or each state of the predictive realisation's horizon).
  double feedback_force(const ObservedStates& s) const;
  void adapt(const ControlInputs& inputs, double t_s);
  bool redesign(double body_mass_kg, double damping_nspm, double t_s);

  CornerControllerParams params_;
  SuspensionObserver observer_;
  ObservedStates states_;
  LqDesign design_;
  Eigen::Matrix<double, 1, 4> previous_gain_ = Eigen::Matrix<double, 1, 4>::Zero();
  Eigen::Matrix<double, 1, 4> current_gain_ = Eigen::Matrix<double, 1, 4>::Zero();
  SemiActiveRealisation damper_;
  PredictiveRealisation predictive_;
  SpringRealisation spring_;
  dynamics::FirstOrderLag command_filter_;
  FadeEstimator fade_;
  AdaptationState adaptation_;
  double deflection_mean_m_ = 0;
  double deflection_mean_alpha_ = 0;
  bool deflection_mean_initialised_ = false;
  double next_adaptation_s_ = 0;
  double t_s_ = 0;
  bool adaptive_ = false;
};

}  // namespace suspension::control
