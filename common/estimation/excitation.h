#pragma once
// Excitation indicator (paper Fig. 5): estimation runs only while the
// signals excite the model. Gates by vehicle speed and by the standard
// deviations of zB'' and D over a sliding window (exponentially weighted,
// time constant = the window), and reports why it gates.

#include "estimation/exponential_moments.h"
#include "estimation/standstill_excitation.h"

#include <cmath>
#include <cstdint>

namespace suspension::estimation {

struct ExcitationParams {
  double min_speed_mps = 2.0;  // NaN speed (unknown) is not gated
  double window_s = 1.0;
  double min_body_accel_std_mps2 = 0.1;
  double min_deflection_std_m = 0.001;
  StandstillExcitationParams standstill;  // a rig: a standing car moved from below
};

enum class Excitation : std::uint8_t {
  kLow,      // signals too quiet: estimator frozen
  kOk,       // updating
  kBlocked,  // withheld from outside (speed too low, fault suspected)
};

class ExcitationIndicator {
 public:
  ExcitationIndicator() = default;
  ExcitationIndicator(const ExcitationParams& params, double dt_s)
      : params_(params), standstill_(params.standstill, dt_s), alpha_(1.0 - std::exp(-dt_s / params.window_s)) {}

  // One sample; `blocked` withholds updates whatever the signals do.
  Excitation update(double body_accel_mps2, double deflection_m, double speed_mps, bool blocked = false) {
    accel_.add(body_accel_mps2, alpha_);
    deflection_.add(deflection_m, alpha_);
    const bool rig = standstill_.update(speed_mps, deflection_m);
    const bool slow = std::isfinite(speed_mps) && speed_mps < params_.min_speed_mps && !rig;
    excited_ =
        !slow && accel_.std() >= params_.min_body_accel_std_mps2 && deflection_.std() >= params_.min_deflection_std_m;
    if (blocked || slow) {
      state_ = Excitation::kBlocked;
    } else if (accel_.std() >= params_.min_body_accel_std_mps2 && deflection_.std() >= params_.min_deflection_std_m) {
      state_ = Excitation::kOk;
    } else {
      state_ = Excitation::kLow;
    }
    return state_;
  }

  Excitation state() const { return state_; }
  // Moving and excited, whether or not updates are withheld (diagnosis
  // learns and tests on this).
  bool excited() const { return excited_; }
  // Standing and moved from below (a rig): the speed gate is open.
  bool on_rig() const { return standstill_.excited(); }
  const StandstillExcitation& standstill() const { return standstill_; }
  double body_accel_std() const { return accel_.std(); }
  double deflection_std() const { return deflection_.std(); }

 private:
  ExcitationParams params_;
  StandstillExcitation standstill_;
  double alpha_ = 1.0;
  ExponentialMoments accel_, deflection_;
  Excitation state_ = Excitation::kLow;
  bool excited_ = false;
};

}  // namespace suspension::estimation
