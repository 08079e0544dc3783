// Bode (1000 log-spaced frequencies) of the mass chain at 100, 1000 and 10000 states: the sparse
// path (KLU: one symbolic analysis, one complex factorization per frequency, threads) against
// dense Eigen (one Hessenberg reduction, O(n^2) per frequency: locus::DenseFrequencyEvaluator)
// in the same run, up to 1000 states (at 10000 states the dense matrix alone is 800 MB and the
// Hessenberg reduction ~3e12 flops). Both are checked against each other first (max relative
// difference printed). Peak memory: each case runs once more in a forked child and reports the
// child's peak resident set (getrusage ru_maxrss) minus that of a child that does nothing.
//
// BM_SparseRefactor (one thread, 10,000 states): the response as computed since issue 25 (each
// frequency refactored with its bucket's anchor pivots, SparseResponseOptions::refactor = true)
// against the method before (a fresh KLU factorization and solve per frequency, refactor =
// false), in the same run, on two chains: "bench" (the chain above, 1e-3 .. 3 rad/s) and
// "README" (mass-chain:5000,m=0.0002,k=455945.4,c=607.9,ends=free,output=velocity, the
// README's 10,000-state chain, on 1e-2 .. 1e3 rad/s). Thread CPU time (clock_gettime
// CLOCK_THREAD_CPUTIME_ID, what one core spends whatever the machine's load) and wall time per
// frequency; the factor's nonzeros (L + U) and the kernel's flops per frequency (FactorFlops),
// both per nonzero; the fallback counts; the largest relative difference from the fresh
// factorization and of each from the modal closed form (long double), where |G| >= 1e-8 of its
// peak. The chains and the closed form: tests/support/mass_chain_modal.hpp (shared with
// tests/sparse/refactor_test.cpp).
//
// Run: build/<preset>/bin/sparse_bench (--benchmark_filter=Refactor for the one-thread table)
#include <benchmark/benchmark.h>
#include <malloc.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "../support/mass_chain_modal.hpp"
#include "locus/model/state_space.hpp"
#include "locus/sparse/sparse_state_space.hpp"

namespace {

using locus::Complex;

constexpr int kFrequencies = 1000;

locus::SparseStateSpace Chain(int states) {
  return locus::MassChain(locus::testing::BenchChain(states / 2));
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

// One thread, 10,000 states: refactorization against a fresh factorization per frequency.
double ThreadSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct RefactorRow {
  double fresh_cpu = 0.0, fresh_wall = 0.0, refactor_cpu = 0.0, refactor_wall = 0.0;
  double diff = 0.0, fresh_err = 0.0, refactor_err = 0.0, resolved_diff = 0.0;
  long nnz = 0, flops = 0, resolved = 0, unresolved = 0;
  locus::SparseFrequencyEvaluator::FactorCounts counts;
};
std::map<int, RefactorRow>& RefactorRows() {
  static std::map<int, RefactorRow> rows;
  return rows;
}

void BM_SparseRefactor(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  std::vector<double> w = Frequencies();
  const locus::MassChainOptions o =
      which == 0 ? locus::testing::BenchChain(5000) : locus::testing::ReadmeChain();
  if (which == 1) {
    for (int i = 0; i < kFrequencies; ++i) {
      w[i] = std::pow(10.0, -2.0 + 5.0 * i / (kFrequencies - 1));
    }
  }
  const locus::SparseStateSpace g = locus::MassChain(o);
  locus::SparseResponseOptions fresh_options, refactor_options;
  fresh_options.threads = refactor_options.threads = 1;
  fresh_options.refactor = false;
  RefactorRow& row = RefactorRows()[which];
  std::vector<Complex> fresh, refactored;
  for (auto _ : state) {
    const locus::SparseFrequencyEvaluator ev(g);
    auto c0 = ThreadSeconds();
    auto t0 = std::chrono::steady_clock::now();
    fresh = ev.Responses(w, fresh_options);
    row.fresh_cpu = ThreadSeconds() - c0;
    row.fresh_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const locus::SparseFrequencyEvaluator::FactorCounts before = ev.Counts();
    c0 = ThreadSeconds();
    t0 = std::chrono::steady_clock::now();
    refactored = ev.Responses(w, refactor_options);
    row.refactor_cpu = ThreadSeconds() - c0;
    row.refactor_wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    row.counts = ev.Counts();
    row.counts.fresh -= before.fresh;
    row.nnz = ev.FactorNonzeros();
    row.flops = ev.FactorFlops();
  }
  double top = 0.0;
  for (const Complex& f : fresh) top = std::max(top, std::abs(f));
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (std::abs(fresh[i]) < 1e-8 * top) continue;
    const Complex modal = locus::testing::MassChainModalResponse(o, w[i]);
    row.diff = std::max(row.diff, std::abs(refactored[i] - fresh[i]) / std::abs(fresh[i]));
    row.fresh_err = std::max(row.fresh_err, std::abs(fresh[i] - modal) / std::abs(modal));
    row.refactor_err =
        std::max(row.refactor_err, std::abs(refactored[i] - modal) / std::abs(modal));
    // Where the fresh factorization itself is within 1e-6 of the closed form: the frequencies
    // at which double precision determines the response (the stiff free chain's pencil is
    // singular at w = 0, and at its lowest frequencies neither path has 6 digits).
    if (std::abs(fresh[i] - modal) <= 1e-6 * std::abs(modal)) {
      row.resolved_diff =
          std::max(row.resolved_diff, std::abs(refactored[i] - fresh[i]) / std::abs(fresh[i]));
      ++row.resolved;
    } else {
      ++row.unresolved;
    }
  }
  state.counters["fresh_us_per_freq"] = 1e6 * row.fresh_cpu / kFrequencies;
  state.counters["refactor_us_per_freq"] = 1e6 * row.refactor_cpu / kFrequencies;
  state.counters["fresh/refactor"] = row.fresh_cpu / row.refactor_cpu;
  state.counters["lu_nnz"] = static_cast<double>(row.nnz);
  state.counters["ns_per_nnz"] =
      1e9 * row.refactor_cpu / kFrequencies / static_cast<double>(row.nnz);
  state.counters["flops_per_nnz"] = static_cast<double>(row.flops) / static_cast<double>(row.nnz);
  state.counters["fallbacks"] = static_cast<double>(row.counts.fallbacks);
  state.counters["max_rel_diff"] = row.diff;
  state.counters["max_rel_diff_resolved"] = row.resolved_diff;
}

BENCHMARK(BM_SparseRefactor)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kMillisecond);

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
  if (!RefactorRows().empty()) {
    std::printf(
        "\n10,000 states, %d frequencies, one thread (thread CPU time; wall in brackets): a "
        "fresh factorization per frequency vs refactorization\n",
        kFrequencies);
    std::printf("%-7s %19s %19s %7s %7s %7s %8s %9s %9s %9s %10s %10s %10s\n", "chain",
                "fresh_s [wall]", "refactor_s [wall]", "ratio", "lu_nnz", "ns/nnz", "flop/nnz",
                "refactor", "fallback", "fresh_kl", "diff", "err_fresh", "err_refac");
    std::printf(
        "%-7s (diff: max |refactored - fresh| / |fresh|; err_*: max relative error from the "
        "modal closed form; diff_resolved over the frequencies where err_fresh <= 1e-6)\n",
        "");
    for (const auto& [which, r] : RefactorRows()) {
      std::printf(
          "%-7s %8.4f [%7.4f] %8.4f [%7.4f] %7.1f %7ld %7.2f %8.1f %9ld %9ld %9ld %10.2e %10.2e "
          "%10.2e\n",
          which == 0 ? "bench" : "README", r.fresh_cpu, r.fresh_wall, r.refactor_cpu,
          r.refactor_wall, r.fresh_cpu / r.refactor_cpu, r.nnz,
          1e9 * r.refactor_cpu / kFrequencies / static_cast<double>(r.nnz),
          static_cast<double>(r.flops) / static_cast<double>(r.nnz), r.counts.refactored,
          r.counts.fallbacks, r.counts.fresh, r.diff, r.fresh_err, r.refactor_err);
      std::printf(
          "%-7s diff_resolved %.2e over %ld frequencies (%ld where err_fresh > 1e-6; |G| < 1e-8 of "
          "its peak skipped)\n",
          "", r.resolved_diff, r.resolved, r.unresolved);
    }
  }
  return 0;
}
