// Time per margin query, against a brute-force dense-grid reference in the same run.
//
//   BM_Margins/<order>/<delay>    locus::Margins (roots, certified crossing search, Newton
//                                 refinement, Nyquist count, closed-loop-pole second opinion)
//   BM_MarginsCoefficients/...    BM_Margins on the same loop given only by its expanded
//                                 coefficients (as tf([...], [...]) would): Roots() must root
//                                 them, where the product form lets it root each factor
//   BM_MarginsNoPoles/...         the same without the closed-loop-pole second opinion
//                                 (MarginOptions::closed_loop_poles = false): what Octave's
//                                 margin computes (it gives no stability verdict at all)
//   BM_DenseGrid/<order>/<delay>  L(jw) on 200,000 log-spaced points over the same range,
//                                 unwrapped by nearest branch, crossings by linear
//                                 interpolation in ln w (what a grid-based margin does)
//
// Loops (tests/bench/octave_margins.sh builds the same ones for Octave):
//   L_n(s) = 1.5/s * [50/(s + 50) if n is even] * prod_{i<m} w_i^2/(s^2 + 0.6 w_i s + w_i^2)
//   w_i = 2 * 100^(i/(m-1)) rad/s (2 .. 200), m = (n - 1 - [n even]) / 2; delay 0 or 0.05 s.
// The reference checks the answers: every run compares the crossover lists (same counts,
// frequencies within 1e-6 relative) and reports max_rel_diff; a mismatch fails the benchmark.
// After the runs a table prints the time ratio dense-grid / locus per loop.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "locus/core/polynomial.hpp"
#include "locus/core/transfer_function.hpp"
#include "locus/frequency/margins.hpp"

namespace {

using locus::Polynomial;
using locus::TransferFunction;

TransferFunction Loop(int order, bool delay) {
  Polynomial num = Polynomial::Constant(1.5);
  Polynomial den = Polynomial::S();
  if (order % 2 == 0) {
    num = 50.0 * num;
    den *= Polynomial::FromAscending({50.0, 1.0});
  }
  const int m = (order - 1 - (order % 2 == 0 ? 1 : 0)) / 2;
  for (int i = 0; i < m; ++i) {
    const double w = 2.0 * std::pow(100.0, static_cast<double>(i) / (m - 1));
    num = (w * w) * num;
    den *= Polynomial::FromAscending({w * w, 0.6 * w, 1.0});
  }
  return TransferFunction(num, den, delay ? 0.05 : 0.0);
}

struct Answer {
  std::vector<double> gain;
  std::vector<double> phase;
};

Answer DenseGrid(const TransferFunction& g, double lo, double hi, int n) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  Answer a;
  double prev_lw = 0.0;
  double prev_lm = 0.0;
  double prev_ph = 0.0;
  const double step = std::log(hi / lo) / (n - 1);
  for (int k = 0; k < n; ++k) {
    const double lw = std::log(lo) + step * k;
    const locus::Complex v = g.LogEvaluate(locus::Complex(0.0, std::exp(lw)));
    const double lm = v.real();
    double ph = v.imag();
    if (k > 0) {
      ph += kTwoPi * std::round((prev_ph - ph) / kTwoPi);
      if ((prev_lm < 0.0) != (lm < 0.0)) {
        a.gain.push_back(std::exp(prev_lw + step * prev_lm / (prev_lm - lm)));
      }
      const double lo_l = (std::min(prev_ph, ph) + std::numbers::pi) / kTwoPi;
      const double hi_l = (std::max(prev_ph, ph) + std::numbers::pi) / kTwoPi;
      for (double j = std::floor(lo_l) + 1.0; j <= std::floor(hi_l); j += 1.0) {
        const double level = -std::numbers::pi + kTwoPi * j;
        a.phase.push_back(std::exp(prev_lw + step * (prev_ph - level) / (prev_ph - ph)));
      }
    }
    prev_lw = lw;
    prev_lm = lm;
    prev_ph = ph;
  }
  return a;
}

double MaxRelDiff(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) return INFINITY;
  double worst = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) worst = std::max(worst, std::abs(x[i] - y[i]) / y[i]);
  return worst;
}

Answer Locus(const locus::MarginReport& r) {
  Answer a;
  for (const auto& g : r.gain_crossovers) a.gain.push_back(g.omega_rad_s);
  for (const auto& p : r.phase_crossovers) {
    if (p.omega_rad_s > 0.0) a.phase.push_back(p.omega_rad_s);
  }
  return a;
}

constexpr int kGridPoints = 200000;

void Check(benchmark::State& state, const Answer& mine, const Answer& grid) {
  const double diff =
      std::max(MaxRelDiff(mine.gain, grid.gain), MaxRelDiff(mine.phase, grid.phase));
  state.counters["gain_xo"] = static_cast<double>(mine.gain.size());
  state.counters["phase_xo"] = static_cast<double>(mine.phase.size());
  state.counters["max_rel_diff"] = diff;
  if (!(diff <= 1e-6)) state.SkipWithError("locus and the dense grid disagree");
}

void BM_Margins(benchmark::State& state) {
  const TransferFunction g = Loop(static_cast<int>(state.range(0)), state.range(1) != 0);
  locus::MarginReport r;
  for (auto _ : state) {
    r = locus::Margins(g);
    benchmark::DoNotOptimize(r);  // the whole report: libbenchmark 1.7.1's "+m,r" on a double
                                  // member gave GCC 12 garbage (gm = 6.95e-310)
  }
  Check(state, Locus(r), DenseGrid(g, r.range.lo_rad_s, r.range.hi_rad_s, kGridPoints));
}

void BM_MarginsCoefficients(benchmark::State& state) {
  const TransferFunction f = Loop(static_cast<int>(state.range(0)), state.range(1) != 0);
  const TransferFunction g(Polynomial::FromAscending(f.Num().Ascending()),
                           Polynomial::FromAscending(f.Den().Ascending()), f.Delay());
  if (g.Den().FactorCount() != 0) state.SkipWithError("the expanded loop still has factors");
  locus::MarginReport r;
  for (auto _ : state) {
    r = locus::Margins(g);
    benchmark::DoNotOptimize(r);  // the whole report: libbenchmark 1.7.1's "+m,r" on a double
                                  // member gave GCC 12 garbage (gm = 6.95e-310)
  }
  Check(state, Locus(r), DenseGrid(g, r.range.lo_rad_s, r.range.hi_rad_s, kGridPoints));
}

void BM_MarginsNoPoles(benchmark::State& state) {
  const TransferFunction g = Loop(static_cast<int>(state.range(0)), state.range(1) != 0);
  locus::MarginOptions options;
  options.closed_loop_poles = false;
  locus::MarginReport r;
  for (auto _ : state) {
    r = locus::Margins(g, options);
    benchmark::DoNotOptimize(r);  // the whole report: libbenchmark 1.7.1's "+m,r" on a double
                                  // member gave GCC 12 garbage (gm = 6.95e-310)
  }
  Check(state, Locus(r), DenseGrid(g, r.range.lo_rad_s, r.range.hi_rad_s, kGridPoints));
}

void BM_DenseGrid(benchmark::State& state) {
  const TransferFunction g = Loop(static_cast<int>(state.range(0)), state.range(1) != 0);
  const locus::MarginReport r = locus::Margins(g);
  Answer a;
  for (auto _ : state) {
    a = DenseGrid(g, r.range.lo_rad_s, r.range.hi_rad_s, kGridPoints);
    benchmark::DoNotOptimize(a.gain.data());
  }
  Check(state, Locus(r), a);
}

void Args(benchmark::internal::Benchmark* b) {
  for (int order : {5, 10, 30}) {
    for (int delay : {0, 1}) b->Args({order, delay});
  }
  b->ArgNames({"order", "delay"})->Unit(benchmark::kMicrosecond);
}

BENCHMARK(BM_Margins)->Apply(Args);
BENCHMARK(BM_MarginsCoefficients)->Apply(Args);
BENCHMARK(BM_MarginsNoPoles)->Apply(Args);
BENCHMARK(BM_DenseGrid)->Apply(Args)->Iterations(5);

// Prints the usual console output, then the ratio table.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      const std::string name = r.benchmark_name();
      const std::size_t slash = name.find('/');
      std::string args = name.substr(slash);
      const std::size_t it = args.find("/iterations:");
      if (it != std::string::npos) args = args.substr(0, it);
      seconds_[name.substr(0, slash)][args] = r.GetAdjustedCPUTime();
      if (std::find(order_.begin(), order_.end(), args) == order_.end()) order_.push_back(args);
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf("\nCPU time per query (us)\n%-20s %10s %13s %16s %14s %8s\n", "loop", "locus",
                "locus_coeffs", "locus_no_poles", "dense_grid", "ratio");
    for (const std::string& args : order_) {
      const auto full = seconds_["BM_Margins"].find(args);
      if (full == seconds_["BM_Margins"].end()) continue;
      const double t = full->second;
      const auto it = seconds_["BM_DenseGrid"].find(args);
      const auto np = seconds_["BM_MarginsNoPoles"].find(args);
      const auto co = seconds_["BM_MarginsCoefficients"].find(args);
      if (it == seconds_["BM_DenseGrid"].end() || np == seconds_["BM_MarginsNoPoles"].end() ||
          co == seconds_["BM_MarginsCoefficients"].end()) {
        continue;
      }
      std::printf("%-20s %10.1f %13.1f %16.1f %14.1f %8.1f\n", args.c_str() + 1, t, co->second,
                  np->second, it->second, it->second / t);
    }
    std::printf("ratio = dense grid / locus (both checked against each other)\n");
  }

 private:
  std::map<std::string, std::map<std::string, double>> seconds_;
  std::vector<std::string> order_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
