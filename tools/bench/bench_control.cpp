// Controller cost: one corner controller step (observer, feedback law,
// realisation, fade estimator) for each feedback law; the Riccati solves
// of the LQ design (4 states) and the observer (5 states), which the
// adaptation level runs when the estimated parameters move; and the
// whole corner core step (estimator + controller).

#include "config/vehicle_config.h"
#include "control/corner_controller.h"
#include "control/quarter_car_design.h"
#include "control/suspension_observer.h"
#include "corner/core/corner_core.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace suspension;

struct Signals {
  std::vector<double> deflection, accel;
};

// A plausible corner signal: body and wheel modes plus noise.
Signals signals() {
  Signals s;
  std::mt19937_64 rng(1);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (int k = 0; k < 4096; ++k) {
    const double t = k * 1e-3;
    s.deflection.push_back(0.01 * std::sin(2 * M_PI * 1.2 * t) + 0.003 * std::sin(2 * M_PI * 11 * t) +
                           2e-4 * noise(rng));
    s.accel.push_back(0.8 * std::sin(2 * M_PI * 1.2 * t + 0.3) + 0.5 * std::sin(2 * M_PI * 11 * t) + 0.02 * noise(rng));
  }
  return s;
}

void BM_ControllerStep(benchmark::State& state) {
  control::CornerControllerParams p;
  p.settings.kind = static_cast<control::ControllerKind>(state.range(0));
  // range(1): the damping realised over the valve's 10 ms horizon
  // (predictive_realisation.h) instead of (5.4) at one instant.
  if (state.range(1) != 0) p.settings.realisation_horizon_s = 0.01;
  control::CornerController controller(p);
  const Signals s = signals();
  control::ControlInputs in;
  in.body_mass_estimate_kg = 350;
  std::size_t k = 0;
  double t = 0;
  for (auto _ : state) {
    in.deflection_m = s.deflection[k & 4095];
    in.body_accel_mps2 = s.accel[k & 4095];
    ++k;
    t += 1e-3;
    benchmark::DoNotOptimize(controller.step(in, t));
  }
  state.SetLabel(std::string(control::controller_kind_name(p.settings.kind)) +
                 (state.range(1) != 0 ? ", over the valve's horizon" : ""));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ControllerStep)->ArgsProduct({benchmark::CreateDenseRange(0, 6, 1), {0}});
BENCHMARK(BM_ControllerStep)->ArgsProduct({{1, 3, 4, 5, 6}, {1}});

void BM_LqDesign(benchmark::State& state) {
  control::QuarterCarDesignParams p;
  const control::LqWeights w{1, 3e-7, 1000, 1e-8};
  for (auto _ : state) {
    p.body_mass_kg = p.body_mass_kg > 400 ? 350 : p.body_mass_kg + 1;
    benchmark::DoNotOptimize(control::design_lq(p, w, 1e-3));
  }
}
BENCHMARK(BM_LqDesign);

void BM_ObserverDesign(benchmark::State& state) {
  control::ObserverParams p;
  control::SuspensionObserver observer(p);
  for (auto _ : state) {
    p.body_mass_kg = p.body_mass_kg > 400 ? 350 : p.body_mass_kg + 1;
    benchmark::DoNotOptimize(observer.redesign(p));
  }
}
BENCHMARK(BM_ObserverDesign);

// Arg 0: the shipped sedan (ADAPTIVE_LQ moves the valve, so the corner's
// (4.1) estimator is withheld and idle); arg 1: a passive damper, the
// estimator filtering and updating every sample it may.
void BM_CornerCoreStep(benchmark::State& state) {
  std::vector<std::string> overrides;
  if (state.range(0) == 1) overrides.emplace_back("controller.kind=PASSIVE");
  const auto vehicle =
      config::load_vehicle_config(std::string(SUSPENSION_DEPLOY_DIR) + "/config/sedan.pb.txt", overrides);
  if (!vehicle.ok()) {
    state.SkipWithError("cannot load sedan.pb.txt");
    return;
  }
  corner::CornerCore core(vehicle.value, 0);
  const Signals s = signals();
  corner::SensorReading r;
  r.validity = corner::kBodyAccelValid | corner::kDeflectionValid;
  const corner::SupervisorDemand demand;
  std::size_t k = 0;
  for (auto _ : state) {
    r.sequence_number = k + 1;
    r.sample_time_ns = static_cast<std::int64_t>(k) * 1000000;
    r.deflection_m = s.deflection[k & 4095];
    r.body_accel_mps2 = s.accel[k & 4095];
    ++k;
    benchmark::DoNotOptimize(core.step(r, demand, {20.0, 0.0, 0.0}));
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(state.range(0) == 1 ? "passive, estimator updating" : "ADAPTIVE_LQ, estimator idle");
}
BENCHMARK(BM_CornerCoreStep)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
