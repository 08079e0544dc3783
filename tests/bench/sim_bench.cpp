// Simulation speed, as simulated seconds per second of computing (counter sim_s_per_s):
//  * the row-2 loop of Table 1 (Y_c = K/s with K = 0.5, random switch P1 = 0.05, remnant) at a
//    1 ms step: the baseline (the scenario's K = 1 makes the loop unstable: locus margins);
//  * the same pilot with vehicles of order 2, 10 and 50 (K/s times a real lag and lightly
//    damped pairs on a circle of radius 300 rad/s, so that dt |lambda| = 0.3 at 1 ms), showing
//    how the cost grows with the vehicle's order (dense state update: O(n^2) per step);
//  * the set-up alone (realisation and matrix exponentials) for the order-50 vehicle.
// Every one of these loops is stable (locus margins with P1 = 0: GM 5.5, 5.4, 4.9, 2.4 dB for
// vehicle orders 1, 2, 10, 50); a run that diverges is reported as an error.
// Each iteration simulates 10 s (10 000 steps).
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include "locus/pilot/scenarios.hpp"
#include "locus/sim/sim.hpp"

namespace {

using locus::Complex;

locus::TransferFunction Vehicle(int order) {
  // K/s with K = 0.5, then one real pole at -300 when needed, then pairs 300 exp(+-j theta).
  std::vector<Complex> poles{0.0};
  const double r = 300.0;
  const int pairs = (order - 1) / 2;
  if ((order - 1) % 2 == 1) poles.push_back(-r);
  for (int i = 0; i < pairs; ++i) {
    const double theta = (10.0 + 70.0 * (i + 0.5) / pairs) * std::numbers::pi / 180.0;
    poles.push_back(std::polar(r, std::numbers::pi - theta));
    poles.push_back(std::polar(r, -std::numbers::pi + theta));
  }
  // Unit DC gain of the lags: gain 0.5 r^(order - 1).
  return locus::TransferFunction::FromZpk({}, poles, 0.5 * std::pow(r, order - 1));
}

void RunLoop(benchmark::State& state, const locus::pilot::PilotVehicleModel& model) {
  locus::sim::SimulationOptions o;
  o.step_s = 1e-3;
  o.duration_s = 10.0;
  o.warmup_s = 0.0;
  o.remnant.rms = 0.1;
  locus::sim::Forcing f;
  f.sines = locus::sim::DesignSumOfSines({}, o.duration_s);
  bool diverged = false;
  for (auto _ : state) {
    const locus::sim::SimulationResult r = locus::sim::Simulate(model, f, o);
    diverged = diverged || r.diverged;
    benchmark::DoNotOptimize(r.history.output.data());
  }
  if (diverged) state.SkipWithError("the loop diverged: the timing would not be of a full run");
  // Per CPU second of this thread (Google Benchmark's rate); equal to wall seconds on an idle core.
  state.counters["sim_s_per_s"] = benchmark::Counter(
      o.duration_s * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_Row2Loop(benchmark::State& state) {
  RunLoop(state, locus::pilot::FindBuiltinScenario("hess-row2")->Build({{"K", 0.5}}));
}
BENCHMARK(BM_Row2Loop)->Unit(benchmark::kMillisecond);

void BM_Row2PilotVehicleOrder(benchmark::State& state) {
  locus::pilot::PilotVehicleModel model =
      locus::pilot::FindBuiltinScenario("hess-row2")->Build({{"K", 0.5}});
  model.vehicle = Vehicle(static_cast<int>(state.range(0)));
  RunLoop(state, model);
}
BENCHMARK(BM_Row2PilotVehicleOrder)->Arg(2)->Arg(10)->Arg(50)->Unit(benchmark::kMillisecond);

void BM_SetUpOrder50(benchmark::State& state) {
  locus::pilot::PilotVehicleModel model = locus::pilot::FindBuiltinScenario("hess-row2")->Build();
  model.vehicle = Vehicle(50);
  locus::sim::SimulationOptions o;
  o.duration_s = 0.01;
  o.warmup_s = 0.0;
  locus::sim::Forcing f;
  f.sines = {{1, 0.0, 0.0}};
  for (auto _ : state) benchmark::DoNotOptimize(locus::sim::Simulate(model, f, o));
}
BENCHMARK(BM_SetUpOrder50)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
