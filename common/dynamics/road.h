#pragma once
// Road surfaces: ISO 8608 random roads on a left and a right track,
// discrete obstacles (boards, bumps, potholes, steps) and test-rig
// excitation (PRBS, sine sweep). Heights in metres above the static
// equilibrium road.

#include <cstdint>
#include <vector>

namespace suspension::dynamics {

enum class Track { kLeft = 0, kRight = 1 };

struct Iso8608Params {
  int road_class = 2;                    // 0 = A ... 7 = H
  double waviness = 2.0;                 // w
  double left_right_coherence = 0;       // c0: coherence at short waves
  double coherence_cycles_per_m = 0.15;  // n_c: gamma(n) = c0 + (1 - c0) exp(-n / n_c)
  double min_cycles_per_m = 0.01;
  double max_cycles_per_m = 10.0;
};

// ISO 8608 displacement PSD Gd(n) = Gd(n0) (n/n0)^-w, n0 = 0.1 cycles/m,
// Gd(n0) = 16e-6 * 4^class m^3 (the geometric mean of each class).
double iso8608_psd(int road_class, double waviness, double cycles_per_m);

// A random road, generated once for `length_m` of travel (longer trips wrap
// round): each track is the inverse FFT of a spectrum with the class's
// amplitude and uniformly random phases; the right track's spectrum mixes
// the left's with an independent one by the coherence gamma(n), so both
// tracks keep the class PSD. Reproducible from the seed.
class RandomRoad {
 public:
  RandomRoad(const Iso8608Params& params, double length_m, std::uint64_t seed, double spacing_m = 0.02);

  double height_m(Track track, double distance_m) const;
  double slope(Track track, double distance_m) const;  // d(height)/d(distance)
  double spacing_m() const { return spacing_m_; }
  const std::vector<double>& samples(Track track) const { return track == Track::kLeft ? left_ : right_; }

 private:
  double spacing_m_;
  std::vector<double> left_, right_;
};

struct ObstacleParams {
  enum class Kind { kBoard, kBump, kPothole, kStep };
  enum class Where { kBoth, kLeft, kRight };
  Kind kind = Kind::kBoard;
  double position_m = 0;
  double height_m = 0.02;
  double length_m = 0.3;
  Where track = Where::kBoth;
  double spacing_m = 0;
  int count = 1;
};

// Discrete obstacles. A tyre envelops a sharp edge over its contact patch,
// (contact patch about 0.1-0.15 m for a car tyre), so board and step edges
// are (1 - cos) ramps over kEdgeLengthM rather
// than a jump that a point-contact tyre would turn into infinite force.
class Obstacles {
 public:
  static constexpr double kEdgeLengthM = 0.10;

  explicit Obstacles(std::vector<ObstacleParams> obstacles) : obstacles_(std::move(obstacles)) {}
  double height_m(Track track, double distance_m) const;
  double slope(Track track, double distance_m) const;

 private:
  std::vector<ObstacleParams> obstacles_;
};

struct RigParams {
  enum class Kind { kPrbs, kSineSweep };
  Kind kind = Kind::kPrbs;
  double amplitude_m = 0.01;
  double bit_time_s = 0.05;
  int register_bits = 11;
  double bandwidth_hz = 20;
  double start_hz = 0.5;
  double end_hz = 25;
  double sweep_time_s = 60;
};

// Test-rig excitation in time, the same under every wheel: a maximal-length
// PRBS of +-amplitude through the rig's first-order bandwidth (exact
// between bit edges), or a logarithmic sine sweep. Queries must not go back
// in time (the integrator's stages do not).
class RigExcitation {
 public:
  RigExcitation(const RigParams& params, std::uint64_t seed);
  double height_m(double t_s);
  double rate_mps(double t_s);

 private:
  void advance_to(double t_s);
  RigParams params_;
  std::uint32_t lfsr_;
  std::uint32_t taps_;
  long bit_index_ = -1;
  double bit_start_s_ = 0;
  double level_ = 0;            // PRBS value of the current bit
  double height_at_start_ = 0;  // filtered height at the bit's start
};

}  // namespace suspension::dynamics
