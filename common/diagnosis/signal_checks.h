#pragma once
// Signal-level checks of one sensor channel, every sample (section 6,
// ARCHITECTURE.md rule 3): non-finite or flagged invalid, at the end of its
// range (saturated), moving faster than physics allows between two
// samples, stuck at one value. And the sample stream's timing: gaps,
// repeated or old sequence numbers. Each returns symptoms for the fault
// state machines; nothing here allocates.

#include <cmath>
#include <cstdint>

namespace suspension::diagnosis {

struct ChannelSymptoms {
  bool non_finite = false;
  bool out_of_range = false;
  bool rate = false;
  bool stuck = false;
  bool any() const { return non_finite || out_of_range || rate || stuck; }
};

struct ChannelLimits {
  double full_scale = 20;  // |x| at or beyond 99.5 % of it: saturated
  double max_step = 1e9;   // largest plausible change between two samples
  std::uint32_t stuck_samples = 50;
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
      return s;
    }
    s.out_of_range = std::abs(value) >= 0.995 * limits_.full_scale;
    if (have_last_) {
      s.rate = std::abs(value - last_) > limits_.max_step;
      repeats_ = value == last_ ? repeats_ + 1 : 0;
      s.stuck = repeats_ + 1 >= limits_.stuck_samples;
    }
    last_ = value;
    have_last_ = true;
    return s;
  }

 private:
  ChannelLimits limits_;
  double last_ = 0;
  bool have_last_ = false;
  std::uint32_t repeats_ = 0;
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
