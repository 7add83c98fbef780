#include "sim/conflict.h"

#include "sim/simulation.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <thread>

namespace suspension::sim {

std::vector<double> conflict_damping_points(const config::VehicleConfig& vehicle, int points) {
  double lo = 1e12, hi = 0;
  for (const auto& c : vehicle.corner()) {
    lo = std::min(lo, c.damper_actuator().damping_min_nspm());
    hi = std::max(hi, c.damper_actuator().damping_max_nspm());
  }
  std::vector<double> out;
  const int n = std::max(2, points);
  out.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) out.push_back(lo * std::pow(hi / lo, static_cast<double>(k) / (n - 1)));
  return out;
}

namespace {

// Best value of `value` over the curve where `limit` <= bound; false if the
// curve never gets there. Linear between consecutive points.
bool best_within(const std::vector<report::PassivePoint>& curve, double bound, bool comfort_value, double& best) {
  auto value = [&](const report::PassivePoint& p) { return comfort_value ? p.comfort() : p.safety(); };
  auto limit = [&](const report::PassivePoint& p) { return comfort_value ? p.safety() : p.comfort(); };
  bool found = false;
  best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < curve.size(); ++k) {
    if (limit(curve[k]) <= bound) {
      best = std::min(best, value(curve[k]));
      found = true;
    }
    if (k + 1 == curve.size()) break;
    const double l0 = limit(curve[k]), l1 = limit(curve[k + 1]);
    if ((l0 - bound) * (l1 - bound) < 0) {  // the segment crosses the bound
      const double share = (bound - l0) / (l1 - l0);
      best = std::min(best, value(curve[k]) + share * (value(curve[k + 1]) - value(curve[k])));
      found = true;
    }
  }
  return found;
}

// Runs each of `runs` (passive at a damping, or the configured controller
// when the damping is NaN) on a pool of threads.
std::vector<report::RunReport> run_all(const config::VehicleConfig& vehicle, const config::Scenario& scenario,
                                       const std::vector<double>& damping, int threads_wanted) {
  std::vector<report::RunReport> runs(damping.size());
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t k = next++; k < damping.size(); k = next++) {
      SimOptions sim_options;
      if (!std::isnan(damping[k])) sim_options.passive_damping_nspm = damping[k];
      Simulation simulation(vehicle, scenario, sim_options);
      runs[k] = simulation.run();
    }
  };
  const unsigned threads =
      threads_wanted > 0 ? static_cast<unsigned>(threads_wanted) : std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < std::min<unsigned>(threads, static_cast<unsigned>(damping.size())); ++t) {
    pool.emplace_back(worker);
  }
  for (auto& t : pool) t.join();
  return runs;
}

void add_curve(const std::vector<double>& damping, const std::vector<report::RunReport>& runs,
               report::RunReport& result) {
  for (std::size_t k = 0; k < damping.size(); ++k) {
    auto* point = result.add_passive_curve();
    point->set_damping_nspm(damping[k]);
    point->set_comfort(runs[k].vehicle().comfort());
    point->set_safety(runs[k].vehicle().safety());
  }
}

}  // namespace

void judge_controlled(report::RunReport& result);

PassiveComparison compare_with_passive(const std::vector<report::PassivePoint>& curve, double comfort, double safety) {
  PassiveComparison out;
  if (curve.empty()) return out;
  if (!best_within(curve, safety, true, out.passive_comfort_at_safety)) {
    out.safety_beyond_curve = true;
    const auto safest = std::min_element(curve.begin(), curve.end(),
                                         [](const auto& a, const auto& b) { return a.safety() < b.safety(); });
    out.passive_comfort_at_safety = safest->comfort();
  }
  if (!best_within(curve, comfort, false, out.passive_safety_at_comfort)) {
    out.comfort_beyond_curve = true;
    const auto softest = std::min_element(curve.begin(), curve.end(),
                                          [](const auto& a, const auto& b) { return a.comfort() < b.comfort(); });
    out.passive_safety_at_comfort = softest->safety();
  }
  out.less_safe_than_every_setting =
      std::all_of(curve.begin(), curve.end(), [&](const report::PassivePoint& p) { return p.safety() < safety; });
  out.comfort_improvement = 1.0 - comfort / out.passive_comfort_at_safety;
  out.safety_improvement = 1.0 - safety / out.passive_safety_at_comfort;
  return out;
}

report::RunReport controlled_conflict(const config::VehicleConfig& vehicle, const config::Scenario& scenario,
                                      const ConflictOptions& options) {
  std::vector<double> damping = conflict_damping_points(vehicle, options.points);
  damping.push_back(std::nan(""));  // the controlled run
  std::vector<report::RunReport> runs = run_all(vehicle, scenario, damping, options.threads);
  report::RunReport result = runs.back();
  damping.pop_back();
  runs.pop_back();
  add_curve(damping, runs, result);
  judge_controlled(result);
  return result;
}

report::RunReport controlled_against(const config::VehicleConfig& vehicle, const config::Scenario& scenario,
                                     const std::vector<report::PassivePoint>& passive_curve) {
  Simulation simulation(vehicle, scenario);
  report::RunReport result = simulation.run();
  for (const auto& p : passive_curve) *result.add_passive_curve() = p;
  judge_controlled(result);
  return result;
}

void judge_controlled(report::RunReport& result) {
  auto* point = result.mutable_controlled();
  point->set_controller(result.controller());
  point->set_comfort(result.vehicle().comfort());
  point->set_safety(result.vehicle().safety());
  const std::vector<report::PassivePoint> curve(result.passive_curve().begin(), result.passive_curve().end());
  const PassiveComparison c = compare_with_passive(curve, point->comfort(), point->safety());
  result.set_comfort_improvement_at_equal_safety(c.comfort_improvement);
  result.set_safety_improvement_at_equal_comfort(c.safety_improvement);
  result.set_safety_beyond_passive_curve(c.safety_beyond_curve);
  result.set_comfort_beyond_passive_curve(c.comfort_beyond_curve);
  result.set_safety_below_passive_curve(c.safety_below_curve());
  result.set_comfort_below_passive_curve(c.comfort_below_curve());
  result.set_less_safe_than_every_passive_setting(c.less_safe_than_every_setting);
  result.set_gain_over_passive_curve(c.gain());
}

report::RunReport passive_conflict_curve(const config::VehicleConfig& vehicle, const config::Scenario& scenario,
                                         const ConflictOptions& options) {
  const std::vector<double> damping = conflict_damping_points(vehicle, options.points);
  const std::vector<report::RunReport> runs = run_all(vehicle, scenario, damping, options.threads);
  report::RunReport result;
  result.set_scenario(scenario.name());
  result.set_vehicle_name(vehicle.name());
  result.set_seed(scenario.seed());
  result.set_duration_s(scenario.duration_s());
  result.set_sample_rate_hz(vehicle.sample_rate_hz());
  result.set_controller("PASSIVE");
  add_curve(damping, runs, result);
  return result;
}

}  // namespace suspension::sim
