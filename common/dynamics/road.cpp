#include "dynamics/road.h"

#include <unsupported/Eigen/FFT>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <random>

namespace suspension::dynamics {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

using Spectrum = std::vector<std::complex<double>>;

// One-sided PSD Gd(n): a cosine of amplitude sqrt(2 Gd dn) per bin; as the
// inverse FFT sums bins j and N-j, each gets half of it.
Spectrum random_spectrum(const Iso8608Params& p, std::size_t count, double spacing_m, std::mt19937_64& rng) {
  const double dn = 1.0 / (static_cast<double>(count) * spacing_m);
  std::uniform_real_distribution<double> phase(0.0, kTwoPi);
  Spectrum spectrum(count, {0.0, 0.0});
  for (std::size_t j = 1; j < count / 2; ++j) {
    const double n = static_cast<double>(j) * dn;
    const double ph = phase(rng);  // drawn for every bin: the road does not depend on the band edges
    if (n < p.min_cycles_per_m || n > p.max_cycles_per_m) continue;
    const double amplitude = std::sqrt(2.0 * iso8608_psd(p.road_class, p.waviness, n) * dn);
    spectrum[j] = std::polar(0.5 * amplitude * static_cast<double>(count), ph);
  }
  return spectrum;
}

std::vector<double> to_track(Spectrum spectrum) {
  const std::size_t count = spectrum.size();
  for (std::size_t j = 1; j < count / 2; ++j) spectrum[count - j] = std::conj(spectrum[j]);
  Eigen::FFT<double> fft;
  Spectrum profile;
  fft.inv(profile, spectrum);
  std::vector<double> heights(count);
  for (std::size_t i = 0; i < count; ++i) heights[i] = profile[i].real();
  return heights;
}

double interpolate(const std::vector<double>& samples, double spacing_m, double distance_m) {
  const double length = static_cast<double>(samples.size()) * spacing_m;
  double x = std::fmod(distance_m, length);
  if (x < 0) x += length;
  const double position = x / spacing_m;
  const auto i = static_cast<std::size_t>(position);
  const double a = position - static_cast<double>(i);
  const double y0 = samples[i % samples.size()];
  const double y1 = samples[(i + 1) % samples.size()];
  return y0 + a * (y1 - y0);
}

double gradient(const std::vector<double>& samples, double spacing_m, double distance_m) {
  const double length = static_cast<double>(samples.size()) * spacing_m;
  double x = std::fmod(distance_m, length);
  if (x < 0) x += length;
  const auto i = static_cast<std::size_t>(x / spacing_m);
  return (samples[(i + 1) % samples.size()] - samples[i % samples.size()]) / spacing_m;
}

// (1 - cos) ramp from 0 to 1 over [0, width], and its derivative.
double ramp(double s, double width) {
  if (s <= 0) return 0;
  if (s >= width) return 1;
  return 0.5 * (1.0 - std::cos(std::numbers::pi * s / width));
}
double ramp_slope(double s, double width) {
  if (s <= 0 || s >= width) return 0;
  return 0.5 * std::numbers::pi / width * std::sin(std::numbers::pi * s / width);
}

bool on_track(ObstacleParams::Where where, Track track) {
  return where == ObstacleParams::Where::kBoth || (where == ObstacleParams::Where::kLeft && track == Track::kLeft) ||
         (where == ObstacleParams::Where::kRight && track == Track::kRight);
}

// Shape of one obstacle at s metres from its start: height, slope.
std::pair<double, double> shape(const ObstacleParams& o, double s) {
  const double len = o.length_m;
  switch (o.kind) {
    case ObstacleParams::Kind::kBoard: {
      if (s <= 0 || s >= len) return {0, 0};
      const double edge = std::min(Obstacles::kEdgeLengthM, 0.5 * len);
      if (s < edge) return {o.height_m * ramp(s, edge), o.height_m * ramp_slope(s, edge)};
      if (s > len - edge) return {o.height_m * ramp(len - s, edge), -o.height_m * ramp_slope(len - s, edge)};
      return {o.height_m, 0};
    }
    case ObstacleParams::Kind::kBump:
    case ObstacleParams::Kind::kPothole: {
      if (s <= 0 || s >= len) return {0, 0};
      const double sign = o.kind == ObstacleParams::Kind::kBump ? 1.0 : -1.0;
      const double w = kTwoPi / len;
      return {sign * 0.5 * o.height_m * (1.0 - std::cos(w * s)), sign * 0.5 * o.height_m * w * std::sin(w * s)};
    }
    case ObstacleParams::Kind::kStep:
      return {o.height_m * ramp(s, len), o.height_m * ramp_slope(s, len)};
  }
  return {0, 0};
}

template <typename Pick>
double sum_obstacles(const std::vector<ObstacleParams>& obstacles, Track track, double x, Pick pick) {
  double total = 0;
  for (const auto& o : obstacles) {
    if (!on_track(o.track, track)) continue;
    const int count = std::max(1, o.count);
    if (o.kind == ObstacleParams::Kind::kStep) {
      // Steps add up: every one passed stays.
      for (int k = 0; k < count; ++k) total += pick(shape(o, x - o.position_m - k * o.spacing_m));
      continue;
    }
    const double s = x - o.position_m;
    if (s < 0) continue;
    int k = 0;
    if (count > 1 && o.spacing_m > 0) k = std::min(count - 1, static_cast<int>(s / o.spacing_m));
    total += pick(shape(o, s - k * o.spacing_m));
  }
  return total;
}

// Feedback taps of maximal-length Fibonacci LFSRs, register lengths 3-31.
std::uint32_t lfsr_taps(int bits) {
  static constexpr std::uint32_t kTaps[32] = {
      0,        0,         0,         0x6,       0xC,       0x14,       0x30,       0x60,
      0xB8,     0x110,     0x240,     0x500,     0x829,     0x100D,     0x2015,     0x6000,
      0xD008,   0x12000,   0x20400,   0x40023,   0x90000,   0x140000,   0x300000,   0x420000,
      0xE10000, 0x1200000, 0x2000023, 0x4000013, 0x9000000, 0x14000000, 0x20000029, 0x48000000};
  return kTaps[std::clamp(bits, 3, 31)];
}

}  // namespace

double iso8608_psd(int road_class, double waviness, double cycles_per_m) {
  const double gd_n0 = 16e-6 * std::pow(4.0, road_class);
  return gd_n0 * std::pow(cycles_per_m / 0.1, -waviness);
}

RandomRoad::RandomRoad(const Iso8608Params& params, double length_m, std::uint64_t seed, double spacing_m)
    : spacing_m_(spacing_m) {
  // Long enough for the lowest wavelength ten times over, and a power of two.
  const double wanted = std::max(length_m, 10.0 / params.min_cycles_per_m);
  std::size_t count = 1024;
  while (static_cast<double>(count) * spacing_m < wanted && count < (std::size_t{1} << 24)) count <<= 1;
  std::mt19937_64 rng(seed);
  const Spectrum left = random_spectrum(params, count, spacing_m, rng);
  const Spectrum independent = random_spectrum(params, count, spacing_m, rng);
  Spectrum right(count, {0.0, 0.0});
  const double dn = 1.0 / (static_cast<double>(count) * spacing_m);
  const double c0 = std::clamp(params.left_right_coherence, 0.0, 1.0);
  for (std::size_t j = 1; j < count / 2; ++j) {
    const double n = static_cast<double>(j) * dn;
    const double gamma =
        params.coherence_cycles_per_m > 0 ? c0 + (1.0 - c0) * std::exp(-n / params.coherence_cycles_per_m) : c0;
    right[j] = gamma * left[j] + std::sqrt(1.0 - gamma * gamma) * independent[j];
  }
  left_ = to_track(left);
  right_ = to_track(right);
}

double RandomRoad::height_m(Track track, double distance_m) const {
  return interpolate(samples(track), spacing_m_, distance_m);
}

double RandomRoad::slope(Track track, double distance_m) const {
  return gradient(samples(track), spacing_m_, distance_m);
}

double Obstacles::height_m(Track track, double distance_m) const {
  return sum_obstacles(obstacles_, track, distance_m, [](std::pair<double, double> hs) { return hs.first; });
}

double Obstacles::slope(Track track, double distance_m) const {
  return sum_obstacles(obstacles_, track, distance_m, [](std::pair<double, double> hs) { return hs.second; });
}

RigExcitation::RigExcitation(const RigParams& params, std::uint64_t seed)
    : params_(params),
      lfsr_(static_cast<std::uint32_t>(seed % ((1u << std::clamp(params.register_bits, 3, 31)) - 1)) + 1),
      taps_(lfsr_taps(params.register_bits)) {}

void RigExcitation::advance_to(double t_s) {
  const long bit = static_cast<long>(std::floor(t_s / params_.bit_time_s));
  const double tau = 1.0 / (kTwoPi * params_.bandwidth_hz);
  while (bit_index_ < bit) {
    // Height at the end of the current bit becomes the start of the next.
    if (bit_index_ >= 0) {
      height_at_start_ = level_ + (height_at_start_ - level_) * std::exp(-params_.bit_time_s / tau);
    }
    ++bit_index_;
    bit_start_s_ = static_cast<double>(bit_index_) * params_.bit_time_s;
    const std::uint32_t feedback = static_cast<std::uint32_t>(__builtin_parity(lfsr_ & taps_));
    lfsr_ = ((lfsr_ << 1) | feedback) & ((1u << params_.register_bits) - 1u);
    if (lfsr_ == 0) lfsr_ = 1;
    level_ = (lfsr_ & 1u) != 0 ? params_.amplitude_m : -params_.amplitude_m;
  }
}

double RigExcitation::height_m(double t_s) {
  if (params_.kind == RigParams::Kind::kSineSweep) {
    const double k = params_.end_hz / params_.start_hz;
    const double big_t = params_.sweep_time_s;
    const double phase = kTwoPi * params_.start_hz * big_t / std::log(k) * (std::pow(k, t_s / big_t) - 1.0);
    return params_.amplitude_m * std::sin(phase);
  }
  advance_to(t_s);
  const double tau = 1.0 / (kTwoPi * params_.bandwidth_hz);
  return level_ + (height_at_start_ - level_) * std::exp(-(t_s - bit_start_s_) / tau);
}

double RigExcitation::rate_mps(double t_s) {
  if (params_.kind == RigParams::Kind::kSineSweep) {
    const double k = params_.end_hz / params_.start_hz;
    const double big_t = params_.sweep_time_s;
    const double phase = kTwoPi * params_.start_hz * big_t / std::log(k) * (std::pow(k, t_s / big_t) - 1.0);
    const double frequency = params_.start_hz * std::pow(k, t_s / big_t);
    return params_.amplitude_m * kTwoPi * frequency * std::cos(phase);
  }
  const double tau = 1.0 / (kTwoPi * params_.bandwidth_hz);
  return (level_ - height_m(t_s)) / tau;
}

}  // namespace suspension::dynamics
