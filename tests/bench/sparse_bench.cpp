// Bode (1000 log-spaced frequencies) of the mass chain at 100, 1000 and 10000 states: the sparse
// path (KLU: one symbolic analysis, one complex factorization per frequency, threads) against
// dense Eigen (one Hessenberg reduction, O(n^2) per frequency: locus::DenseFrequencyEvaluator)
// in the same run, up to 1000 states (at 10000 states the dense matrix alone is 800 MB and the
// Hessenberg reduction ~3e12 flops). Both are checked against each other first (max relative
// difference printed). Peak memory: each case runs once more in a forked child and reports the
// child's peak resident set (getrusage ru_maxrss) minus that of a child that does nothing.
//
// BM_SparseRefactor (one thread, 10,000 states): four methods in the same run, each on a new
// evaluator: a fresh KLU factorization and solve per frequency (SparseResponseOptions::refactor
// = false, the method before issue 25) and the refactorization with its bucket's anchor pivots
// (refactor = true), each without and with iterative refinement (refine = false / true; true
// is the default), on two chains: "bench" (the chain above, 1e-3 .. 3 rad/s) and "README"
// (mass-chain:5000,m=0.0002,k=455945.4,c=607.9,ends=free,output=velocity, the README's
// 10,000-state chain, on 1e-2 .. 1e3 rad/s). Thread CPU time (clock_gettime
// CLOCK_THREAD_CPUTIME_ID, what one core spends whatever the machine's load) and wall time;
// the factor's nonzeros (L + U), time and the kernel's flops per nonzero (FactorFlops); the
// counts (fallbacks, refinement residuals, unconverged frequencies); the largest relative error
// of each method from the chain's recurrence closed form (long double; it stays accurate where
// the modal sum cancels) where |G| >= 1e-8 of its peak, and the errors at 0.01, 0.1 and 0.356
// rad/s. The chains and the closed forms: tests/support/mass_chain_modal.hpp (shared with
// tests/sparse/refactor_test.cpp and refine_test.cpp).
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

// The four ways of computing the response: a fresh factorization per frequency or the
// refactorization, each without and with iterative refinement (SparseResponseOptions).
constexpr int kMethods = 4;
constexpr const char* kMethodNames[kMethods] = {"fresh", "fresh+IR", "refactor", "refactor+IR"};
locus::SparseResponseOptions MethodOptions(int method) {
  locus::SparseResponseOptions o;
  o.threads = 1;
  o.refactor = method >= 2;
  o.refine = method % 2 == 1;
  return o;
}

// The three frequencies at which README.md quotes the errors of the stiff chain.
constexpr double kQuoted[3] = {0.01, 0.1, 0.356};

struct RefactorRow {
  double cpu[kMethods] = {}, wall[kMethods] = {};
  // max relative error from the closed form (the recurrence, long double) over the grid where
  // |G| >= 1e-8 of its peak, and at kQuoted.
  double err[kMethods] = {}, quoted[kMethods][3] = {};
  double diff = 0.0;  // max |refactor - fresh| / |fresh| (both unrefined), as before
  long nnz = 0, flops = 0;
  locus::SparseFrequencyEvaluator::FactorCounts counts;  // of refactor+IR
  locus::SparseResponseAccuracy accuracy;                // of refactor+IR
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
  RefactorRow& row = RefactorRows()[which];
  std::vector<Complex> values[kMethods];
  for (auto _ : state) {
    for (int m = 0; m < kMethods; ++m) {
      const locus::SparseFrequencyEvaluator ev(g);
      const auto c0 = ThreadSeconds();
      const auto t0 = std::chrono::steady_clock::now();
      values[m] = ev.Responses(w, MethodOptions(m), m == 3 ? &row.accuracy : nullptr);
      row.cpu[m] = ThreadSeconds() - c0;
      row.wall[m] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (m == 3) {
        row.counts = ev.Counts();
        row.nnz = ev.FactorNonzeros();
        row.flops = ev.FactorFlops();
      }
      std::vector<double> quoted(std::begin(kQuoted), std::end(kQuoted));
      const std::vector<Complex> at = ev.Responses(quoted, MethodOptions(m));
      for (int q = 0; q < 3; ++q) {
        const Complex exact = locus::testing::MassChainRecurrenceResponse(o, kQuoted[q]);
        row.quoted[m][q] = std::abs(at[q] - exact) / std::abs(exact);
      }
    }
  }
  std::vector<Complex> exact(w.size());
  double top = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    exact[i] = locus::testing::MassChainRecurrenceResponse(o, w[i]);
    top = std::max(top, std::abs(exact[i]));
  }
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (std::abs(exact[i]) < 1e-8 * top) continue;
    for (int m = 0; m < kMethods; ++m) {
      row.err[m] = std::max(row.err[m], std::abs(values[m][i] - exact[i]) / std::abs(exact[i]));
    }
    row.diff = std::max(row.diff, std::abs(values[2][i] - values[0][i]) / std::abs(values[0][i]));
  }
  state.counters["refactor+IR_us_per_freq"] = 1e6 * row.cpu[3] / kFrequencies;
  state.counters["refactor_us_per_freq"] = 1e6 * row.cpu[2] / kFrequencies;
  state.counters["fresh_us_per_freq"] = 1e6 * row.cpu[0] / kFrequencies;
  state.counters["lu_nnz"] = static_cast<double>(row.nnz);
  state.counters["fallbacks"] = static_cast<double>(row.counts.fallbacks);
  state.counters["ir_steps"] = static_cast<double>(row.counts.refinement_steps);
  state.counters["max_err_refactor+IR"] = row.err[3];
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
        "\n10,000 states, %d frequencies, one thread: thread CPU time [wall] of each method (IR: "
        "iterative refinement), max relative error from the closed form (the recurrence of "
        "tests/support/mass_chain_modal.hpp, long double) where |G| >= 1e-8 of its peak, and at "
        "%g, %g, %g rad/s\n",
        kFrequencies, kQuoted[0], kQuoted[1], kQuoted[2]);
    for (const auto& [which, r] : RefactorRows()) {
      std::printf(
          "%s chain: L+U nonzeros %ld, %.2f ns and %.1f flops (factor) per nonzero and "
          "frequency (refactor+IR), refactored %ld, fallbacks %ld, refined %ld in %ld "
          "residuals, unconverged %ld; refactor vs fresh (unrefined) %.2e\n",
          which == 0 ? "bench" : "README", r.nnz,
          1e9 * r.cpu[3] / kFrequencies / static_cast<double>(r.nnz),
          static_cast<double>(r.flops) / static_cast<double>(r.nnz), r.counts.refactored,
          r.counts.fallbacks, r.counts.refined, r.counts.refinement_steps, r.counts.unconverged,
          r.diff);
      std::printf("  %-12s %9s %9s %10s %10s %10s %10s\n", "method", "cpu_s", "wall_s", "max_err",
                  "err@0.01", "err@0.1", "err@0.356");
      for (int m = 0; m < kMethods; ++m) {
        std::printf("  %-12s %9.4f %9.4f %10.2e %10.2e %10.2e %10.2e\n", kMethodNames[m], r.cpu[m],
                    r.wall[m], r.err[m], r.quoted[m][0], r.quoted[m][1], r.quoted[m][2]);
      }
      std::printf("  refactor+IR: worst estimated error %.2e at %g rad/s%s%s\n",
                  r.accuracy.worst_estimate, r.accuracy.worst_omega_rad_s,
                  r.accuracy.message.empty() ? "" : "; ", r.accuracy.message.c_str());
    }
  }
  return 0;
}
