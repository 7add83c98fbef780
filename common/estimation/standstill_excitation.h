#pragma once
// Excitation of a standing car from below: a test rig (paper section 4's
// rig experiments, deploy/scenarios/prbs_rig.pb.txt).
//
// The speed gate of the excitation indicator keeps slow driving out:
// pulling away and stopping put the driver's longitudinal forces on the
// body, which neither the corner's (4.1) nor the body's equations hold. A
// car standing still has no such forces. When it moves, either its wheels
// are moved from below (a rig: the road input replaced by the rig's, the
// models hold) or its body is pushed from above (people getting in, a load,
// someone rocking it), a force on the body that no model holds. The second
// moves the body mode (1-2 Hz) and leaves the wheel on its tyre; the first
// moves the deflection in the wheel band, up to wheel hop (8-15 Hz). So a
// standing car is let through once it has stood for `settle_s` (a stop's
// pitch rock-back has died away) and while the deflection's content above
// `band_cutoff_hz` has a standard deviation of at least `min_std_m` over
// `window_s`, and at least `min_band_share` of the whole deviation.

#include "estimation/exponential_moments.h"

#include <cmath>

namespace suspension::estimation {

struct StandstillExcitationParams {
  double standstill_speed_mps = 0.1;  // 0: never let a standing car through
  double settle_s = 1.0;
  double band_cutoff_hz = 4.0;
  double window_s = 1.0;
  double min_std_m = 0.001;
  // ...and at least this share of the deflection's whole deviation: a load
  // shifts the level and rocks the body mode, a rig moves the wheel band.
  double min_band_share = 0.5;
};

class StandstillExcitation {
 public:
  StandstillExcitation() = default;
  StandstillExcitation(const StandstillExcitationParams& params, double dt_s)
      : params_(params),
        dt_s_(dt_s),
        low_alpha_(1.0 - std::exp(-2.0 * M_PI * params.band_cutoff_hz * dt_s)),
        alpha_(1.0 - std::exp(-dt_s / params.window_s)) {}

  // One sample (a NaN deflection leaves the deviations as they were);
  // true while the car stands, has settled, and its wheels move from below.
  bool update(double speed_mps, double deflection_m) {
    const bool standing = std::isfinite(speed_mps) && std::abs(speed_mps) < params_.standstill_speed_mps;
    standing_s_ = standing ? standing_s_ + dt_s_ : 0.0;
    if (std::isfinite(deflection_m)) {
      if (!primed_) {
        low1_ = low2_ = deflection_m;
        primed_ = true;
      }
      // Second-order high-pass (two first-order stages at band_cutoff_hz):
      // a load's ramp leaves a first-order stage a constant offset (slope
      // times its time constant), the second takes it out.
      low1_ += low_alpha_ * (deflection_m - low1_);
      const double first = deflection_m - low1_;
      low2_ += low_alpha_ * (first - low2_);
      band_.add(first - low2_, alpha_);
      all_.add(deflection_m, alpha_);
    }
    excited_ = standing && standing_s_ >= params_.settle_s && band_std_m() >= params_.min_std_m &&
               band_std_m() >= params_.min_band_share * all_std_m();
    return excited_;
  }

  bool excited() const { return excited_; }
  double band_std_m() const { return band_.std(); }
  double all_std_m() const { return all_.std(); }

 private:
  StandstillExcitationParams params_;
  double dt_s_ = 0.001;
  double low_alpha_ = 1.0, low1_ = 0, low2_ = 0;
  double alpha_ = 1.0;
  ExponentialMoments band_, all_;
  double standing_s_ = 0;
  bool primed_ = false;
  bool excited_ = false;
};

}  // namespace suspension::estimation
