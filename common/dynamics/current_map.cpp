#include "dynamics/current_map.h"

#include <algorithm>

namespace suspension::dynamics {

CurrentMap::CurrentMap(std::vector<Point> points, double damping_min_nspm, double damping_max_nspm)
    : points_(std::move(points)) {
  if (points_.size() < 2) points_ = {{0.2, damping_max_nspm}, {1.2, damping_min_nspm}};
}

double CurrentMap::damping_for_current(double current_a) const {
  if (current_a <= points_.front().current_a) return points_.front().damping_nspm;
  if (current_a >= points_.back().current_a) return points_.back().damping_nspm;
  for (std::size_t i = 1; i < points_.size(); ++i) {
    if (current_a <= points_[i].current_a) {
      const Point& a = points_[i - 1];
      const Point& b = points_[i];
      const double s = (current_a - a.current_a) / (b.current_a - a.current_a);
      return a.damping_nspm + s * (b.damping_nspm - a.damping_nspm);
    }
  }
  return points_.back().damping_nspm;
}

double CurrentMap::current_for_damping(double damping_nspm) const {
  // Damping falls with current: walk from the low-current (high-damping) end.
  if (damping_nspm >= points_.front().damping_nspm) return points_.front().current_a;
  if (damping_nspm <= points_.back().damping_nspm) {
    // The lowest current that reaches the minimum.
    for (const Point& p : points_) {
      if (p.damping_nspm <= damping_nspm) return p.current_a;
    }
  }
  for (std::size_t i = 1; i < points_.size(); ++i) {
    const Point& a = points_[i - 1];
    const Point& b = points_[i];
    if (damping_nspm >= b.damping_nspm && a.damping_nspm > b.damping_nspm) {
      const double s = (a.damping_nspm - damping_nspm) / (a.damping_nspm - b.damping_nspm);
      return a.current_a + s * (b.current_a - a.current_a);
    }
  }
  return points_.back().current_a;
}

}  // namespace suspension::dynamics
