#pragma once
// Signal-level checks of one sensor channel, every sample (section 6,
// docs/architecture.md rule 3): non-finite or flagged invalid, at the end of its
// range (saturated), moving faster than physics allows between two
// samples, holding one value. And the sample stream's timing: gaps,
// repeated or old sequence numbers. Each returns symptoms for the fault
// state machines; nothing here allocates.
//
// Holding one value is stuck for a channel whose noise dithers its steps
// (noise at least half a step): live, it cannot repeat stuck_samples times.
// One whose noise lies below half its step reads one quantised value while
// the body is still (a 0.005 m/s^2 step over 0.001 m/s^2 of noise does, on
// a smooth road). Such a channel is stuck only if the corner's other
// channel, band-passed against its own noise, moved meanwhile by more than
// the repeating channel would have resolved (MotionWitness), and it may be
// asked to hold longer (quiet_stuck_samples; corner_diagnosis_params says
// which and why).

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace suspension::diagnosis {

struct ChannelSymptoms {
  bool non_finite = false;
  bool out_of_range = false;
  bool rate = false;
  bool repeating = false;  // one value stuck_samples in a row (ChannelCheck::stuck decides)
  bool any() const { return non_finite || out_of_range || rate || repeating; }
};

struct ChannelLimits {
  double full_scale = 20;  // |x| at or beyond 99.5 % of it: saturated
  double max_step = 1e9;   // largest plausible change between two samples
  std::uint32_t stuck_samples = 50;
  // Whether the sensor's noise dithers its steps; if not, a repeat must
  // last quiet_stuck_samples and be witnessed: the other channel's
  // band-passed range, in its own units, that shows the corner moved
  // (corner_diagnosis_params).
  bool dithered = true;
  std::uint32_t quiet_stuck_samples = 50;
  double stuck_witness_range = 0;
};

class ChannelCheck {
 public:
  ChannelCheck() = default;
  explicit ChannelCheck(const ChannelLimits& limits) : limits_(limits) {}

  ChannelSymptoms check(double value, bool valid) {
    ChannelSymptoms s;
    if (!valid || !std::isfinite(value)) {
      s.non_finite = true;
      have_last_ = false;
      repeats_ = 0;
      return s;
    }
    s.out_of_range = std::abs(value) >= 0.995 * limits_.full_scale;
    if (have_last_) {
      s.rate = std::abs(value - last_) > limits_.max_step;
      // A sensor at its full scale repeats the value it clips to: that is
      // out of range (said above), not stuck (the loaded van through a
      // 6 m/s^2 lane change swings its deflections past 0.12 m).
      repeats_ = value == last_ && !s.out_of_range ? repeats_ + 1 : 0;
      s.repeating = repeats_ + 1 >= limits_.stuck_samples;
    }
    last_ = value;
    have_last_ = true;
    return s;
  }
  // Samples the current value has been repeated (0: it just changed).
  std::uint32_t repeats() const { return repeats_; }
  // Whether a repeat needs the other channel as witness at all.
  bool needs_witness() const { return !limits_.dithered; }
  // Whether the repeat so far is a stuck sensor, given whether the other
  // channel moved since it began.
  bool stuck(bool witness_moved) const {
    const std::uint32_t held = repeats_ + 1;
    if (!have_last_ || held < limits_.stuck_samples) return false;
    return limits_.dithered || (held >= limits_.quiet_stuck_samples && witness_moved);
  }

 private:
  ChannelLimits limits_;
  double last_ = 0;
  bool have_last_ = false;
  std::uint32_t repeats_ = 0;
};

// The witness of one repeating channel: the other channel band-passed (a
// first-order low-pass against its noise, less a slow mean so that a load
// creeping in, which moves the deflection but not the body's acceleration,
// witnesses nothing), and its range since the repeating channel last
// changed value.
class MotionWitness {
 public:
  static constexpr double kCutoffHz = 10, kSlowTimeConstantS = 0.3;

  MotionWitness() = default;
  MotionWitness(double range_threshold, double dt_s)
      : threshold_(range_threshold),
        fast_alpha_(fast_alpha(dt_s)),
        slow_alpha_(1.0 - std::exp(-dt_s / kSlowTimeConstantS)) {}

  // One sample of the witness; `restart` when the watched channel took a
  // new value. True when the witness moved by more than the threshold
  // since then. An invalid witness witnesses nothing.
  bool moved(double witness, bool witness_valid, bool restart) {
    if (!witness_valid || !std::isfinite(witness)) {
      have_ = false;
      return false;
    }
    if (!have_) fast_ = slow_ = witness;
    fast_ += fast_alpha_ * (witness - fast_);
    slow_ += slow_alpha_ * (witness - slow_);
    const double band = fast_ - slow_;
    if (restart || !have_) low_ = high_ = band;
    have_ = true;
    low_ = std::min(low_, band);
    high_ = std::max(high_, band);
    return high_ - low_ > threshold_;
  }
  // The low-pass's share of white noise's standard deviation (the band's
  // is a little less: the slow mean takes out its share), to set a
  // threshold above what the witness's own noise moves it.
  static double noise_gain(double dt_s) {
    const double a = fast_alpha(dt_s);
    return std::sqrt(a / (2.0 - a));
  }

 private:
  static constexpr double kPi = 3.14159265358979323846;
  static double fast_alpha(double dt_s) { return 1.0 - std::exp(-2.0 * kPi * kCutoffHz * dt_s); }
  double threshold_ = 0, fast_alpha_ = 1, slow_alpha_ = 1;
  double fast_ = 0, slow_ = 0, low_ = 0, high_ = 0;
  bool have_ = false;
};

enum class SampleOrder : std::uint8_t { kNext, kGap, kRepeated, kOld, kFirst };

// Sequence numbers of the sensor stream: the next one, a gap (samples
// missing or late), or a repeated / old one (to be rejected).
class SampleTimingCheck {
 public:
  SampleOrder check(std::uint64_t sequence) {
    if (!have_last_) {
      have_last_ = true;
      last_ = sequence;
      return SampleOrder::kFirst;
    }
    if (sequence == last_) return SampleOrder::kRepeated;
    if (sequence < last_) return SampleOrder::kOld;
    const bool gap = sequence > last_ + 1;
    last_ = sequence;
    return gap ? SampleOrder::kGap : SampleOrder::kNext;
  }
  std::uint64_t last() const { return last_; }

 private:
  std::uint64_t last_ = 0;
  bool have_last_ = false;
};

}  // namespace suspension::diagnosis
