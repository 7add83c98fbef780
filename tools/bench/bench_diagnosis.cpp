// Diagnosis cost per sample: the parity equation (6.3) with its evaluation
// (mean and variance tests), one corner's whole diagnosis (signal checks,
// parity, signature estimator, state machines), and the supervisor's
// vehicle-level accelerometer check over four corners, and its force
// balance (vehicle_parity.h) after learning: every sample's residual, every
// 20th the 20 fault hypotheses and the load, every 10th the fault states.

#include "config/vehicle_config.h"
#include "diagnosis/corner_diagnosis.h"
#include "diagnosis/parity_residual.h"
#include "diagnosis/residual_evaluator.h"
#include "supervisor/core/accel_consistency.h"
#include "supervisor/core/vehicle_parity.h"

#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <random>
#include <vector>

namespace {

using namespace suspension;

// A corner's signals on a rough road: deflection, body acceleration.
struct Signals {
  std::mt19937 rng{1};
  std::normal_distribution<double> n{0.0, 1.0};
  double t = 0;
  std::array<double, 2> next() {
    t += 1e-3;
    return {0.01 * std::sin(2 * M_PI * 1.4 * t) + 0.002 * n(rng), 0.8 * std::sin(2 * M_PI * 1.2 * t) + 0.05 * n(rng)};
  }
};

void BM_ParityAndEvaluation(benchmark::State& state) {
  diagnosis::ParityResidual parity(diagnosis::ParityParams{});
  diagnosis::ResidualEvaluator evaluator(diagnosis::EvaluatorParams{});
  Signals s;
  for (auto _ : state) {
    const auto [d, a] = s.next();
    const double r = parity.step(d, a, 1500.0);
    evaluator.update(r, 1.0, true);
    benchmark::DoNotOptimize(evaluator);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ParityAndEvaluation);

void BM_CornerDiagnosisUpdate(benchmark::State& state) {
  const auto vehicle = config::load_vehicle_config(SUSPENSION_DEPLOY_DIR "/config/sedan.pb.txt");
  if (!vehicle.ok()) {
    state.SkipWithError("sedan.pb.txt did not load");
    return;
  }
  diagnosis::CornerDiagnosis diag(diagnosis::corner_diagnosis_params(vehicle.value, 0, 389.0));
  Signals s;
  diagnosis::DiagnosisInputs in;
  for (auto _ : state) {
    const auto [d, a] = s.next();
    in.deflection_m = d;
    in.body_accel_mps2 = a;
    benchmark::DoNotOptimize(diag.update(in, s.t));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CornerDiagnosisUpdate);

void BM_AccelConsistencyObserve(benchmark::State& state) {
  supervisor::AccelConsistencyParams params;
  params.redundant_share.assign(4, 0.25);  // a rectangle of four: one combination, weights 0.5
  supervisor::AccelConsistencyCheck check(params, 4);
  Signals s;
  long k = 0;
  for (auto _ : state) {
    const auto [d, a] = s.next();
    const std::array<double, 4> accel{a, 0.9 * a, 1.1 * a + d, a - d};
    const double r = 0.5 * (accel[0] - accel[1] - accel[2] + accel[3]);
    const std::array<double, 4> part{0.5 * r, -0.5 * r, -0.5 * r, 0.5 * r};
    check.observe(part.data(), accel.data(), s.t);
    if (++k % 10 == 0) check.evaluate(s.t, -1);  // the supervisor's tick
    benchmark::DoNotOptimize(check);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_AccelConsistencyObserve);

void BM_VehicleParityObserve(benchmark::State& state) {
  const auto vehicle = config::load_vehicle_config(SUSPENSION_DEPLOY_DIR "/config/sedan.pb.txt");
  if (!vehicle.ok()) {
    state.SkipWithError("sedan.pb.txt did not load");
    return;
  }
  supervisor::VehicleParity parity(supervisor::vehicle_parity_params(vehicle.value));
  // A rigid body moved by its corners' springs and dampers (so that the
  // learning finds one): chosen deflections, the accelerations they make.
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  double t = 0;
  const std::array<double, 4> demand{1500, 1500, 1500, 1500};
  auto sample = [&] {
    t += 1e-3;
    std::array<double, 4> d{}, force{}, accel{};
    double heave = 0, pitch = 0, roll = 0;
    for (int i = 0; i < 4; ++i) {
      const auto& c = vehicle.value.corner(i);
      const double f = 1.1 + 2.3 * i;
      d[static_cast<std::size_t>(i)] = 0.01 * std::sin(2 * M_PI * f * t + i);
      force[static_cast<std::size_t>(i)] = c.spring_stiffness_npm() * d[static_cast<std::size_t>(i)] +
                                           1500 * 0.01 * 2 * M_PI * f * std::cos(2 * M_PI * f * t + i);
      heave += force[static_cast<std::size_t>(i)];
      pitch += -c.x_m() * force[static_cast<std::size_t>(i)];
      roll += c.y_m() * force[static_cast<std::size_t>(i)];
    }
    for (int i = 0; i < 4; ++i) {
      const auto& c = vehicle.value.corner(i);
      accel[static_cast<std::size_t>(i)] =
          heave / 1400 - c.x_m() * pitch / 2100 + c.y_m() * roll / 500 + 0.02 * noise(rng);
      d[static_cast<std::size_t>(i)] += 0.0002 * noise(rng);
    }
    parity.observe(accel.data(), d.data(), demand.data(), 0.0, 0.0, 20.0, false, t);
  };
  while (!parity.learned() && t < 120) sample();  // the learning period, untimed
  if (!parity.learned()) {
    state.SkipWithError("did not learn");
    return;
  }
  long k = 0;
  for (auto _ : state) {
    sample();
    if (++k % 10 == 0) parity.evaluate(t);
    benchmark::DoNotOptimize(parity);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_VehicleParityObserve);

}  // namespace

BENCHMARK_MAIN();
