// Estimator cost per sample: one DSFI / RLS update for 7 and 9 parameters
// (the nonlinear and the six-segment damper models), and the whole corner
// estimation step (filters, regressor, gating, update, fusion, settling).

#include "estimation/corner_estimator.h"
#include "estimation/dsfi.h"
#include "estimation/rls.h"
#include "estimation/vehicle_estimator.h"

#include <benchmark/benchmark.h>

#include <random>
#include <string>

namespace {

using namespace suspension::estimation;

template <template <int> class Algorithm, int N>
void BM_Update(benchmark::State& state) {
  Algorithm<N> algorithm(0.999, 1e3);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Eigen::Matrix<double, N, 1>> rows(1024);
  for (auto& r : rows) {
    for (int i = 0; i < N; ++i) r[i] = normal(rng);
  }
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& psi = rows[k++ & 1023];
    algorithm.update(psi, psi.sum());
    benchmark::DoNotOptimize(algorithm.estimate());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Update<Dsfi, 7>)->Name("BM_DsfiUpdate/7");
BENCHMARK(BM_Update<Dsfi, 9>)->Name("BM_DsfiUpdate/9");
BENCHMARK(BM_Update<Rls, 7>)->Name("BM_RlsUpdate/7");
BENCHMARK(BM_Update<Rls, 9>)->Name("BM_RlsUpdate/9");

void BM_CornerEstimatorStep(benchmark::State& state) {
  CornerEstimatorParams p;
  p.settings.damper_model = static_cast<DamperModelKind>(state.range(0));
  p.settings.min_speed_mps = 0;
  // Second argument 0: without the side fit and the look-ahead (the fast
  // Ddot decides, updates on the latest sample), to show what they cost.
  if (state.range(1) == 0) {
    p.settings.side_velocity_half_window_s = 0;
    p.settings.excitation_lookahead_s = 0;
  }
  // Third argument 0: without the errors-in-variables compensation (the
  // noise moments propagated per sample, the correction per update).
  p.settings.noise_compensation = state.range(2) != 0;
  p.corner_id = "FL";
  CornerEstimator estimator(p);
  std::mt19937_64 rng(2);
  std::normal_distribution<double> normal(0.0, 1.0);
  double t = 0;
  for (auto _ : state) {
    estimator.step(2.0 * normal(rng), NAN, 0.01 * normal(rng), 20.0, t);
    t += 0.001;
    benchmark::DoNotOptimize(estimator.estimates());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["update_share"] =
      static_cast<double>(estimator.estimates().updates) / static_cast<double>(state.iterations());
  state.SetLabel(std::string(damper_model_name(p.settings.damper_model)) +
                 (state.range(1) ? "" : ", no side fit or look-ahead") +
                 (state.range(2) ? "" : ", no noise compensation"));
}
BENCHMARK(BM_CornerEstimatorStep)->ArgsProduct({{0, 1, 2}, {1}, {1, 0}});
BENCHMARK(BM_CornerEstimatorStep)->ArgsProduct({{0, 1, 2}, {0}, {0}});

// The supervisor's vehicle-level step: 4 or 6 corners (18 or 24 parameters,
// three DSFI rows per sample).
void BM_VehicleEstimatorStep(benchmark::State& state) {
  VehicleEstimatorParams p;
  const int n = static_cast<int>(state.range(0));
  for (int i = 0; i < n; ++i) {
    const int axle = i / 2;  // corners in pairs, front to back
    p.corners.push_back({1.5 - 3.0 * axle / std::max(1, n / 2 - 1), i % 2 ? -0.8 : 0.8, 20000});
  }
  p.min_speed_mps = 0;
  p.stick_velocity_mps = 0;  // always update: the worst case
  VehicleEstimator estimator(p);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> accel(static_cast<std::size_t>(n)), deflection(static_cast<std::size_t>(n));
  double t = 0;
  for (auto _ : state) {
    for (int i = 0; i < n; ++i) {
      accel[static_cast<std::size_t>(i)] = normal(rng);
      deflection[static_cast<std::size_t>(i)] = 0.01 * normal(rng);
    }
    estimator.step(accel.data(), deflection.data(), 0.0, 0.0, 20.0, t);
    t += 0.001;
    benchmark::DoNotOptimize(estimator.estimates());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["parameters"] = estimator.parameter_count();
}
BENCHMARK(BM_VehicleEstimatorStep)->Arg(4)->Arg(6);

}  // namespace

BENCHMARK_MAIN();
