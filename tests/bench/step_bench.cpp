// Step response of Hess's row 6 (built-in scenario hess-row6: the outer loop Y_de Y_p Y_c at its
// nominal K_e = 0.77, order 4 and the exact delay 0.5 s) closed by unity feedback, over 30 s,
// with locus::sim::StepResponse (the exact method-of-steps chain: no Pade, no discretisation
// error; the automatic grid). tests/bench/step_bench.sh runs python-control's step_response on
// the same loop with the delay as its [4/4] Pade approximant, on the same time grid, in the same
// run, and prints both times, the ratio and the two responses' largest difference.
//
//   BM_StepRow6        the whole StepResponse (grid, chain, samples, stepinfo refinement)
//
// `step_bench --loop` prints the loop and the grid for the peer, one line each:
//   num <coefficients, highest power first>
//   den <coefficients, highest power first>
//   delay <T>
//   times <t_0> <t_1> ...       (the grid i h, then the end 30 s)
//   response <y_0> <y_1> ...    (locus's samples)
// Any other arguments go to Google Benchmark. Counters: samples, levels (delay levels kept).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>

#include "locus/pilot/scenarios.hpp"
#include "locus/sim/time_response.hpp"

namespace {

locus::TransferFunction Row6() {
  return locus::pilot::FindBuiltinScenario("hess-row6")->Build().OuterLoop().ToTransferFunction();
}

locus::sim::TimeResponseOptions Options() {
  locus::sim::TimeResponseOptions o;
  o.duration_s = 30.0;
  o.closed_loop = true;
  o.steady_state = 1.0;  // a stable loop with an integrator: T(0) = 1 (locus margins: stable)
  return o;
}

void BM_StepRow6(benchmark::State& state) {
  const locus::TransferFunction loop = Row6();
  locus::sim::TimeResponse r;
  for (auto _ : state) {
    r = locus::sim::StepResponse(loop, Options());
    benchmark::DoNotOptimize(r.response.data());
  }
  state.counters["samples"] = static_cast<double>(r.time_s.size());
  state.counters["levels"] = r.history_levels;
  state.counters["overshoot_pct"] = r.info.overshoot_pct;
}
BENCHMARK(BM_StepRow6)->Unit(benchmark::kMillisecond);

void PrintPolynomial(const char* name, const locus::Polynomial& p) {
  std::printf("%s", name);
  for (int k = p.Degree(); k >= 0; --k) std::printf(" %.17g", p[k]);
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "--loop") == 0) {
    const locus::TransferFunction loop = Row6();
    const locus::sim::TimeResponse r = locus::sim::StepResponse(loop, Options());
    PrintPolynomial("num", loop.Num());
    PrintPolynomial("den", loop.Den());
    std::printf("delay %.17g\ntimes", loop.Delay());
    for (double t : r.time_s) std::printf(" %.17g", t);
    std::printf("\nresponse");
    for (double y : r.response) std::printf(" %.17g", y);
    std::printf("\n");
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
