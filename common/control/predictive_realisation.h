#pragma once
// Realising a force demand with a valve that lags: (5.4) over a horizon.
//
// (5.4) divides the desired force by Ddot of one instant. The valve
// realises a command only after its dead time Td and then with its lag T,
// and near Ddot = 0 the division is mostly noise: the command jumped
// between its limits about 190 times a second, 60 % of its variance above
// what the valve follows. Here the command u is chosen for the damping the
// valve will realise over the next horizon instead. With a = exp(-dt/T),
// nd = Td/dt samples, r0 the damping realised now and u0 the last command,
// j samples ahead the valve realises
//   dB(j) = b_j + g_j (u - u0),   b_j = a^j r0 + (1 - a^j) u0  (free response),
//                                 g_j = 1 - a^(j - nd) for j > nd, else 0,
// the quarter car is predicted over the horizon with the free response
// (suspension_observer.h), the feedback law gives F_des,j on each predicted
// state, and
//   u = u0 + argmin_du  sum_j (dB(j) Ddot_j - F_des,j)^2 + rho du^2
//     = u0 + sum_j g_j Ddot_j (F_des,j - b_j Ddot_j) / (sum_j g_j^2 Ddot_j^2 + rho).
// The sum spans Ddot's zero crossings where (5.4) divided by noise, g_j
// anticipates the lag (the command leads where the valve is behind), and
// rho, in (m/s)^2, prices a step of the valve like a force error of
// sqrt(rho) times that step. The caller clips u to the valve's range
// (realisation.h), which also keeps the passivity constraint. A fixed
// number of steps, no allocation.

#include "control/suspension_observer.h"

#include <cmath>

namespace suspension::control {

struct PredictiveRealisationParams {
  double horizon_s = 0.01;         // 0: off, (5.4) at one instant
  double rate_weight_m2ps2 = 0.1;  // rho, as the schema's default
  double valve_time_constant_s = 0.008;
  double valve_dead_time_s = 0.002;
  double dt_s = 0.001;
};

class PredictiveRealisation {
 public:
  PredictiveRealisation() = default;
  explicit PredictiveRealisation(const PredictiveRealisationParams& params)
      : params_(params),
        steps_(static_cast<int>(std::lround(params.horizon_s / params.dt_s))),
        dead_steps_(static_cast<int>(std::lround(params.valve_dead_time_s / params.dt_s))),
        decay_(params.valve_time_constant_s > 0 ? std::exp(-params.dt_s / params.valve_time_constant_s) : 0.0) {}

  // Whether the horizon reaches past the valve's dead time.
  bool enabled() const { return steps_ > dead_steps_; }

  // The damping to command (realised units: the caller divides by a fade
  // and clips), given the observer's model and states now, the damping the
  // valve realises now, the last command, and the feedback law
  // `desired_force(const ObservedStates&)` in N. Holds the last command
  // while nothing moves.
  template <typename Law>
  double damping(const ObserverParams& model, const ObservedStates& now, double realised_nspm, double last_command_nspm,
                 Law&& desired_force) const {
    // What is not this damper's viscous force (friction, the rest of the
    // body, an active force) is held over the horizon.
    const double rest_n = now.suspension_force_n - realised_nspm * now.deflection_velocity_mps;
    double numerator = 0, denominator = params_.rate_weight_m2ps2;
    double free_decay = 1, step_decay = 1;
    ObservedStates s = now;
    double free_nspm = realised_nspm;
    for (int j = 1; j <= steps_; ++j) {
      s = advance(model, s, rest_n, free_nspm, params_.dt_s);
      free_decay *= decay_;
      free_nspm = free_decay * realised_nspm + (1 - free_decay) * last_command_nspm;
      if (j <= dead_steps_) continue;
      step_decay *= decay_;
      const double gain = 1 - step_decay;
      const double v = s.deflection_velocity_mps;
      numerator += gain * v * (desired_force(s) - free_nspm * v);
      denominator += gain * gain * v * v;
    }
    if (!(denominator > 0)) return last_command_nspm;
    return last_command_nspm + numerator / denominator;
  }

 private:
  PredictiveRealisationParams params_;
  int steps_ = 0, dead_steps_ = 0;
  double decay_ = 0;
};

}  // namespace suspension::control
