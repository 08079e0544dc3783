// Bode (1000 log-spaced frequencies) of the mass chain at 100, 1000 and 10000 states: the sparse
// path (KLU: one symbolic analysis, one complex factorization per frequency, threads) against
// dense Eigen (one Hessenberg reduction, O(n^2) per frequency: locus::DenseFrequencyEvaluator)
// in the same run, up to 1000 states (at 10000 states the dense matrix alone is 800 MB and the
// Hessenberg reduction ~3e12 flops). Both are checked against each other first (max relative
// difference printed). Peak memory: each case runs once more in a forked child and reports the
// child's peak resident set (getrusage ru_maxrss) minus that of a child that does nothing.
//
// Run: build/<preset>/bin/sparse_bench
#include <benchmark/benchmark.h>
#include <malloc.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "locus/model/state_space.hpp"
#include "locus/sparse/sparse_state_space.hpp"

namespace {

using locus::Complex;

constexpr int kFrequencies = 1000;

locus::SparseStateSpace Chain(int states) {
  locus::MassChainOptions o;
  o.masses = states / 2;
  o.mass_kg = 1.0;
  o.stiffness_n_m = 1.0;
  o.damping_n_s_m = 0.02;
  o.mass_coupling = 1.0 / 6.0;
  return locus::MassChain(o);
}

std::vector<double> Frequencies() {
  std::vector<double> w(kFrequencies);
  // 1e-3 .. 3 rad/s: the chain's band (its top mode is near 2 sqrt(k/m) / sqrt(1 - 4 mu) = 3.46;
  // above, |G| falls like w^-(2n) to underflow and a relative comparison means nothing).
  for (int i = 0; i < kFrequencies; ++i) {
    w[i] = std::pow(10.0, -3.0 + std::log10(3000.0) * i / (kFrequencies - 1));
  }
  return w;
}

std::vector<Complex> SparseBode(const locus::SparseStateSpace& g, const std::vector<double>& w) {
  const locus::SparseFrequencyEvaluator ev(g);
  return ev.Responses(w);
}

std::vector<Complex> DenseBode(const locus::SparseStateSpace& g, const std::vector<double>& w) {
  const locus::DenseFrequencyEvaluator ev(g.ToDense());
  return ev.Responses(w);
}

// Peak RSS (MB) of a child running f, minus that of an idle child. The parent's free heap is
// returned first (malloc_trim): SparseFrequencyEvaluator raises glibc's trim threshold, and a
// child reusing the parent's already resident free pages would not show its own peak.
template <typename F>
double ChildPeakMb(F&& f) {
  malloc_trim(0);
  auto run = [](auto&& body) {
    const pid_t pid = fork();
    if (pid == 0) {
      body();
      _exit(0);
    }
    int status = 0;
    struct rusage ru {};
    wait4(pid, &status, 0, &ru);
    return static_cast<double>(ru.ru_maxrss) / 1024.0;
  };
  const double idle = run([] {});
  const double busy = run([&] {
    volatile std::size_t sink = f().size();
    (void)sink;
  });
  return busy - idle;
}

struct Row {
  double sparse_s = 0.0, dense_s = -1.0, sparse_mb = 0.0, dense_mb = -1.0, max_rel_diff = -1.0;
};
std::map<int, Row>& Rows() {
  static std::map<int, Row> rows;
  return rows;
}

void BM_SparseBode(benchmark::State& state) {
  const int states = static_cast<int>(state.range(0));
  const locus::SparseStateSpace g = Chain(states);
  const std::vector<double> w = Frequencies();
  double seconds = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(SparseBode(g, w));
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  Row& row = Rows()[states];
  row.sparse_s = seconds;
  {
    const locus::SparseFrequencyEvaluator ev(g);
    (void)ev.Response(1.0);
    state.counters["lu_nnz"] = static_cast<double>(ev.FactorNonzeros());
  }
  row.sparse_mb = ChildPeakMb([&] { return SparseBode(g, w); });
  state.counters["peak_MB"] = row.sparse_mb;
  state.counters["us_per_freq"] = 1e6 * seconds / kFrequencies;
}

void BM_DenseBode(benchmark::State& state) {
  const int states = static_cast<int>(state.range(0));
  const locus::SparseStateSpace g = Chain(states);
  const std::vector<double> w = Frequencies();
  double seconds = 0.0;
  std::vector<Complex> dense;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    dense = DenseBode(g, w);
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  const std::vector<Complex> sparse = SparseBode(g, w);
  // Relative difference where |G| is above 1e-8 of its largest value on the grid.
  double top = 0.0, diff = 0.0;
  for (const Complex& d : dense) top = std::max(top, std::abs(d));
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (std::abs(dense[i]) < 1e-8 * top) continue;
    diff = std::max(diff, std::abs(sparse[i] - dense[i]) / std::abs(dense[i]));
  }
  Row& row = Rows()[states];
  row.dense_s = seconds;
  row.max_rel_diff = diff;
  row.dense_mb = ChildPeakMb([&] { return DenseBode(g, w); });
  state.counters["peak_MB"] = row.dense_mb;
  state.counters["us_per_freq"] = 1e6 * seconds / kFrequencies;
  state.counters["max_rel_diff_vs_sparse"] = diff;
}

BENCHMARK(BM_SparseBode)
    ->Arg(100)
    ->Arg(1000)
    ->Arg(10000)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DenseBode)->Arg(100)->Arg(1000)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::printf("\nMass-chain Bode, %d frequencies (time of the whole response, peak extra RSS)\n",
              kFrequencies);
  std::printf("%8s %12s %12s %10s %10s %10s %14s\n", "states", "sparse_s", "dense_s", "dense/sp",
              "sparse_MB", "dense_MB", "max_rel_diff");
  double prev_sparse = 0.0;
  int prev_n = 0;
  for (const auto& [n, r] : Rows()) {
    std::printf("%8d %12.4f ", n, r.sparse_s);
    if (r.dense_s >= 0.0) {
      std::printf("%12.4f %10.1f %10.1f %10.1f %14.2e", r.dense_s, r.dense_s / r.sparse_s,
                  r.sparse_mb, r.dense_mb, r.max_rel_diff);
    } else {
      std::printf("%12s %10s %10.1f %10s %14s", "-", "-", r.sparse_mb, "-", "-");
    }
    if (prev_n > 0) {
      std::printf("   sparse growth x%.1f for n x%.0f", r.sparse_s / prev_sparse,
                  static_cast<double>(n) / prev_n);
    }
    std::printf("\n");
    prev_sparse = r.sparse_s;
    prev_n = n;
  }
  return 0;
}
