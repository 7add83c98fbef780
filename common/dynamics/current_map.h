#pragma once
// The valve-current-to-damping map of a continuously variable damper (paper
// Fig. 9): rising current opens the bypass and lowers damping. Piecewise
// linear between configured points; the inverse gives the current for a
// damping demand (the controller's realisation, (5.4) then Fig. 9).

#include <vector>

namespace suspension::dynamics {

class CurrentMap {
 public:
  struct Point {
    double current_a;
    double damping_nspm;
  };

  // Points sorted by rising current, damping not rising (validated by
  // common/config). Fewer than two points: the default map spanning
  // [damping_min, damping_max] over 0.2-1.2 A.
  CurrentMap(std::vector<Point> points, double damping_min_nspm, double damping_max_nspm);

  double damping_for_current(double current_a) const;
  // The current that gives this damping (clipped to the map's range); where
  // the map is flat, the lowest such current.
  double current_for_damping(double damping_nspm) const;

  double min_current_a() const { return points_.front().current_a; }
  double max_current_a() const { return points_.back().current_a; }

 private:
  std::vector<Point> points_;
};

}  // namespace suspension::dynamics
