#pragma once
// The loop's latencies as a histogram of whole microseconds: percentiles to
// 1 us in a fixed 160 kB, however long the run. A value per command grew
// the simulator by 2.8 GB a day (issue 22).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace suspension::sim {

class LatencyHistogram {
 public:
  static constexpr std::size_t kBins = 20000;  // 0 .. 19999 us; above: the last bin, max kept exactly

  LatencyHistogram() : bins_(kBins, 0) {}

  void add(double latency_us) {
    if (!std::isfinite(latency_us) || latency_us < 0) latency_us = 0;
    const auto bin = static_cast<std::size_t>(std::min<double>(latency_us, static_cast<double>(kBins - 1)));
    ++bins_[bin];
    ++count_;
    max_us_ = std::max(max_us_, latency_us);
  }

  std::uint64_t count() const { return count_; }
  bool empty() const { return count_ == 0; }
  double max() const { return max_us_; }

  // The p-quantile (0..1), to the bin: the value below which a share p of
  // the latencies lie, as the sorted vector's element at round(p (n - 1)).
  double percentile(double p) const {
    if (count_ == 0) return 0;
    const auto rank = static_cast<std::uint64_t>(std::llround(p * static_cast<double>(count_ - 1)));
    std::uint64_t seen = 0;
    for (std::size_t i = 0; i < kBins; ++i) {
      seen += bins_[i];
      if (seen > rank) return i == kBins - 1 ? max_us_ : static_cast<double>(i);
    }
    return max_us_;
  }

 private:
  std::vector<std::uint64_t> bins_;
  std::uint64_t count_ = 0;
  double max_us_ = 0;
};

}  // namespace suspension::sim
