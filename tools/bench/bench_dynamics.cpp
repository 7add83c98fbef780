// Plant and simulator speed: full-car steps per second (4 and 6 corners),
// quarter car, road generation, and the whole in-process passive loop as a
// real-time factor.
//   build/default/tools/bench/bench_dynamics [--benchmark_filter=...]

#include "config/scenario_config.h"
#include "config/vehicle_config.h"
#include "dynamics/full_car.h"
#include "dynamics/quarter_car.h"
#include "dynamics/road.h"
#include "sim/plant_builder.h"
#include "sim/simulation.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace {

using namespace suspension;
const std::string kDeploy = SUSPENSION_DEPLOY_DIR;

config::VehicleConfig load_vehicle(const std::string& name) {
  auto loaded = config::load_vehicle_config(kDeploy + "/config/" + name + ".pb.txt");
  if (!loaded.ok()) throw std::runtime_error(config::to_string(loaded.errors));
  return loaded.value;
}

void BM_FullCarStep(benchmark::State& state) {
  const auto vehicle = load_vehicle(state.range(0) == 4 ? "sedan" : "van6");
  dynamics::FullCar car(sim::full_car_params(vehicle), 0.001);
  double t0 = 0;
  for (auto _ : state) {
    car.step(
        [&](double t, int i) {
          return dynamics::RoadInput{0.01 * std::sin(10.0 * t + i), 0.0};
        },
        dynamics::BodyLoads{-1.0, 2.0});
    t0 += 0.001;
    benchmark::DoNotOptimize(car.body());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["corners"] = static_cast<double>(vehicle.corner_size());
}
BENCHMARK(BM_FullCarStep)->Arg(4)->Arg(6);

void BM_QuarterCarStep(benchmark::State& state) {
  dynamics::QuarterCarParams p;
  dynamics::QuarterCar car(p, 0.001);
  for (auto _ : state) {
    car.step([](double t) { return dynamics::RoadInput{0.01 * std::sin(10.0 * t), 0.1 * std::cos(10.0 * t)}; });
    benchmark::DoNotOptimize(car.state());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_QuarterCarStep);

void BM_RandomRoadGeneration(benchmark::State& state) {
  dynamics::Iso8608Params p;
  const double length = static_cast<double>(state.range(0));
  for (auto _ : state) {
    dynamics::RandomRoad road(p, length, 1);
    benchmark::DoNotOptimize(road.samples(dynamics::Track::kLeft).data());
  }
  state.counters["km"] = length / 1000.0;
}
BENCHMARK(BM_RandomRoadGeneration)->Arg(1000)->Arg(20000)->Unit(benchmark::kMillisecond);

// The whole in-process loop (plant, road, sensors, corner and supervisor
// cores, metrics) on a class C road: samples per second, and simulated
// seconds per wall second.
void BM_InProcessPassiveRun(benchmark::State& state) {
  const auto vehicle = load_vehicle(state.range(0) == 4 ? "sedan" : "van6");
  auto scenario = config::load_scenario(kDeploy + "/scenarios/iso_c_20mps.pb.txt", {"duration_s=10"}, &vehicle);
  if (!scenario.ok()) throw std::runtime_error(config::to_string(scenario.errors));
  for (auto _ : state) {
    sim::Simulation simulation(vehicle, scenario.value);
    auto report = simulation.run();
    benchmark::DoNotOptimize(report);
  }
  state.SetItemsProcessed(state.iterations() * 10000);
  state.counters["real_time_factor"] =
      benchmark::Counter(10.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_InProcessPassiveRun)->Arg(4)->Arg(6)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
