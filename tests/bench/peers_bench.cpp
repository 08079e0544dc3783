// The loops of the peer comparison (tests/bench/peers_bench.sh runs python-control and Octave on
// the same loops in the same run and prints the ratios), timed with the public API:
//
//   BM_PeerMargins/<loop>  the peers' query, control.margin(G): locus::Margins as locus.margin
//                          (python) calls it, the delay exact, MarginOptions::closed_loop_poles
//                          false (every crossover, certified search, Nyquist stability verdict;
//                          python-control's margin and Octave's compute no closed-loop poles)
//   BM_PeerMarginsFull/<loop>  the full report of `locus margins` and locus.stability_margins:
//                          the same with the closed-loop-pole second opinion (default options)
//   BM_PeerLocus/<loop>    locus::RootLocus on the loop with the delay replaced by its [4/4] Pade
//                          approximant (SubstitutePade), default options (chord tolerance,
//                          checkpoints, special points)
//
// Loops (index: name):
//   0 row6    Hess's Table 1 row 6 (built-in scenario hess-row6: Y_de Y_p Y_c, order 4 and a
//             delay), as OuterLoop() gives it
//   1 order3  1/(s (s+1)(s+2))
//   2 order10 864/(s (s+0.5)(s+2)(s+5)) times three lightly damped pairs w^2/(s^2 + 2 z w s +
//             w^2) with (w, z) = (1, 0.05), (3, 0.08), (8, 0.1) (also normalised to 1 at DC)
//   3 order30 1.5/s * 20/(s+20) * 14 pairs w_i^2/(s^2 + 2 z_i w_i s + w_i^2), w_i = 0.5 *
//             1000^(i/13) rad/s (three decades), z_i = 0.05 + 0.02 i (0.05 .. 0.31), i = 0..13
//
// `peers_bench --loops` prints each loop as one line, `name|gain|delay|zeros|poles` (roots as
// re,im separated by ';', the transfer function gain * prod(s - z) / prod(s - p) exp(-delay s)),
// for the peers; any other arguments go to Google Benchmark. Counters: gm, pm_deg (the headline
// margins, to check against the peers'), points (root-locus points over all branches), and the
// tracer's diagnostics: accepted and rejected steps, checkpoints, of which certified by
// inclusion discs, and full re-solves.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "locus/core/transfer_function.hpp"
#include "locus/delay/pade.hpp"
#include "locus/frequency/margins.hpp"
#include "locus/pilot/scenarios.hpp"
#include "locus/rootlocus/root_locus.hpp"

namespace {

using locus::Complex;
using locus::TransferFunction;

struct PeerLoop {
  const char* name;
  TransferFunction loop;
};

std::vector<Complex> Pair(double w, double zeta) {
  const Complex p(-zeta * w, w * std::sqrt(1.0 - zeta * zeta));
  return {p, std::conj(p)};
}

const std::vector<PeerLoop>& Loops() {
  static const std::vector<PeerLoop> loops = [] {
    std::vector<PeerLoop> out;
    const locus::pilot::BuiltinScenario* row6 = locus::pilot::FindBuiltinScenario("hess-row6");
    out.push_back({"row6", row6->Build().OuterLoop().ToTransferFunction()});
    out.push_back({"order3", TransferFunction::FromZpk({}, {0.0, -1.0, -2.0}, 1.0)});
    {
      std::vector<Complex> poles = {0.0, -0.5, -2.0, -5.0};
      double k = 864.0;
      for (const auto& [w, z] : {std::pair{1.0, 0.05}, {3.0, 0.08}, {8.0, 0.1}}) {
        for (const Complex& p : Pair(w, z)) poles.push_back(p);
        k *= w * w;
      }
      out.push_back({"order10", TransferFunction::FromZpk({}, poles, k)});
    }
    {
      std::vector<Complex> poles = {0.0, -20.0};
      double k = 1.5 * 20.0;
      for (int i = 0; i < 14; ++i) {
        const double w = 0.5 * std::pow(1000.0, i / 13.0);
        for (const Complex& p : Pair(w, 0.05 + 0.02 * i)) poles.push_back(p);
        k *= w * w;
      }
      out.push_back({"order30", TransferFunction::FromZpk({}, poles, k)});
    }
    return out;
  }();
  return loops;
}

void PrintRoots(const std::vector<Complex>& roots) {
  for (std::size_t i = 0; i < roots.size(); ++i) {
    std::printf("%s%.17g,%.17g", i ? ";" : "", roots[i].real(), roots[i].imag());
  }
}

void TimeMargins(benchmark::State& state, const locus::MarginOptions& options) {
  const TransferFunction& g = Loops()[static_cast<std::size_t>(state.range(0))].loop;
  locus::MarginReport r;
  for (auto _ : state) {
    r = locus::Margins(g, options);
    benchmark::DoNotOptimize(r);  // the whole report: libbenchmark 1.7.1's "+m,r" on a double
                                  // member gave GCC 12 garbage (gm = 6.95e-310)
  }
  state.counters["gm"] = r.gain_margin;
  state.counters["pm_deg"] = r.phase_margin_deg;
  state.SetLabel(Loops()[static_cast<std::size_t>(state.range(0))].name);
}

void BM_PeerMargins(benchmark::State& state) {
  locus::MarginOptions o;
  o.closed_loop_poles = false;  // as python/src/bind_analyses.cpp's margin
  TimeMargins(state, o);
}

void BM_PeerMarginsFull(benchmark::State& state) {
  TimeMargins(state, locus::MarginOptions{});
}

void BM_PeerLocus(benchmark::State& state) {
  const TransferFunction g =
      locus::SubstitutePade(Loops()[static_cast<std::size_t>(state.range(0))].loop, 4);
  std::size_t points = 0;
  locus::RootLocusDiagnostics d;
  for (auto _ : state) {
    const locus::RootLocusResult r = locus::RootLocus(g);
    points = 0;
    for (const auto& b : r.branches) points += b.size();
    d = r.diagnostics;
    benchmark::DoNotOptimize(points);
  }
  state.counters["points"] = static_cast<double>(points);
  state.counters["accepted"] = d.steps_accepted;
  state.counters["rejected"] = d.steps_rejected;
  state.counters["checkpoints"] = d.checkpoints;
  state.counters["certified"] = d.certified;
  state.counters["resolves"] = d.resolves;
  state.SetLabel(Loops()[static_cast<std::size_t>(state.range(0))].name);
}

BENCHMARK(BM_PeerMargins)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PeerMarginsFull)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PeerLocus)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "--loops") == 0) {
    for (const PeerLoop& l : Loops()) {
      std::printf("%s|%.17g|%.17g|", l.name, l.loop.ZpkGain(), l.loop.Delay());
      PrintRoots(l.loop.Zeros());
      std::printf("|");
      PrintRoots(l.loop.Poles());
      std::printf("\n");
    }
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
