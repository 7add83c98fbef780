#include "sim/conflict.h"

#include "sim/simulation.h"

#include <algorithm>
#include <atomic>
#include <cmath>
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
  for (int k = 0; k < n; ++k) out.push_back(lo * std::pow(hi / lo, static_cast<double>(k) / (n - 1)));
  return out;
}

report::RunReport passive_conflict_curve(const config::VehicleConfig& vehicle, const config::Scenario& scenario,
                                         const ConflictOptions& options) {
  const std::vector<double> damping = conflict_damping_points(vehicle, options.points);
  std::vector<report::RunReport> runs(damping.size());
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t k = next++; k < damping.size(); k = next++) {
      SimOptions sim_options;
      sim_options.passive_damping_nspm = damping[k];
      Simulation simulation(vehicle, scenario, sim_options);
      runs[k] = simulation.run();
    }
  };
  const unsigned threads = options.threads > 0 ? static_cast<unsigned>(options.threads)
                                               : std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < std::min<unsigned>(threads, static_cast<unsigned>(damping.size())); ++t) {
    pool.emplace_back(worker);
  }
  for (auto& t : pool) t.join();

  report::RunReport result;
  result.set_scenario(scenario.name());
  result.set_vehicle_name(vehicle.name());
  result.set_seed(scenario.seed());
  result.set_duration_s(scenario.duration_s());
  result.set_sample_rate_hz(vehicle.sample_rate_hz());
  result.set_controller("PASSIVE");
  for (std::size_t k = 0; k < damping.size(); ++k) {
    auto* point = result.add_passive_curve();
    point->set_damping_nspm(damping[k]);
    point->set_comfort(runs[k].vehicle().comfort());
    point->set_safety(runs[k].vehicle().safety());
  }
  return result;
}

}  // namespace suspension::sim
