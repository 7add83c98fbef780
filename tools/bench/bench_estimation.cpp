// Estimator cost per sample: one DSFI / RLS update for 7 and 9 parameters
// (the nonlinear and the six-segment damper models), and the whole corner
// estimation step (filters, regressor, gating, update, fusion, settling).

#include "estimation/corner_estimator.h"
#include "estimation/dsfi.h"
#include "estimation/rls.h"

#include <benchmark/benchmark.h>

#include <random>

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
  p.config.set_damper_model(static_cast<suspension::config::EstimatorConfig::DamperModel>(state.range(0)));
  p.config.set_min_speed_mps(0);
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
  state.SetLabel(suspension::config::EstimatorConfig::DamperModel_Name(p.config.damper_model()));
}
BENCHMARK(BM_CornerEstimatorStep)->Arg(0)->Arg(1)->Arg(2);

}  // namespace

BENCHMARK_MAIN();
