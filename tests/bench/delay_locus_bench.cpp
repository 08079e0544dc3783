// The exact-delay root locus (DelayRootLocus) beside the Pade loci of the same loops.
//
//   BM_ExactDelayLocus/<loop>  locus::DelayRootLocus in its default window: boundary scan,
//                              continuation in ln K, breakaway crossings, argument-principle
//                              checkpoints, the closed-loop poles at the nominal gain
//   BM_PadeLocus/<loop>/<N>    locus::RootLocus of the [N/N] Pade model (N = 3, 8), its own
//                              automatic gain range
//
// Loops: 0, Hess row 6: (100 s + 500) e^(-0.5 s) / (s^4 + 19.14 s^3 + 1170.7 s^2 + 500 s), nominal
// K_e = 0.77; 1, order 10 with four zeros (root_locus_bench's order-10 loop) and e^(-0.3 s),
// nominal K = 1. Counters: branches, points, checkpoints (boundary counts for the exact locus).
#include <benchmark/benchmark.h>

#include "locus/core/transfer_function.hpp"
#include "locus/delay/pade.hpp"
#include "locus/rootlocus/delay_root_locus.hpp"
#include "locus/rootlocus/root_locus.hpp"

namespace {

using locus::Complex;
using locus::TransferFunction;

TransferFunction Loop(int which) {
  if (which == 0) {
    return TransferFunction(
        locus::Polynomial::FromDescending(std::vector<double>{100.0, 500.0}),
        locus::Polynomial::FromDescending(std::vector<double>{1.0, 19.14, 1170.7, 500.0, 0.0}),
        0.5);
  }
  const TransferFunction g = TransferFunction::FromZpk(
      {-1.5, {-0.8, 0.6}, {-0.8, -0.6}, -4.0},
      {0.0, -0.5, {-1, 2}, {-1, -2}, {-2, 0.5}, {-2, -0.5}, -3.0, {-0.2, 1}, {-0.2, -1}, -5.0},
      1.0);
  return TransferFunction(g.Num(), g.Den(), 0.3);
}

double Nominal(int which) {
  return which == 0 ? 0.77 : 1.0;
}

void BM_ExactDelayLocus(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  const TransferFunction g = Loop(which);
  locus::DelayRootLocusOptions o;
  o.at_gain = Nominal(which);
  locus::DelayRootLocusResult r;
  for (auto _ : state) {
    r = locus::DelayRootLocus(g, o);
    benchmark::DoNotOptimize(r);
  }
  state.counters["branches"] = static_cast<double>(r.locus.branches.size());
  state.counters["points"] = r.locus.diagnostics.points;
  state.counters["checkpoints"] = r.locus.diagnostics.checkpoints;
  state.counters["complete"] = r.locus.diagnostics.complete ? 1 : 0;
}
BENCHMARK(BM_ExactDelayLocus)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_PadeLocus(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  const int order = static_cast<int>(state.range(1));
  const TransferFunction g = locus::SubstitutePade(Loop(which), order);
  locus::RootLocusOptions o;
  o.at_gain = Nominal(which);
  locus::RootLocusResult r;
  for (auto _ : state) {
    r = locus::RootLocus(g, o);
    benchmark::DoNotOptimize(r);
  }
  state.counters["branches"] = static_cast<double>(r.branches.size());
  state.counters["points"] = r.diagnostics.points;
  state.counters["checkpoints"] = r.diagnostics.checkpoints;
}
BENCHMARK(BM_PadeLocus)
    ->Args({0, 3})
    ->Args({0, 8})
    ->Args({1, 3})
    ->Args({1, 8})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
