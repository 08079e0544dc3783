// Roots and evaluation of the foundation, against plain baselines in the same run.
//
//   BM_Roots/<deg>          locus::Polynomial::Roots (scaled, balanced, polished, clustered)
//   BM_RootsPlain/<deg>     unscaled, unbalanced companion eigenvalues (Eigen), nothing else
//   BM_Evaluate10thDelay    a 10th-order loop with an exact delay at 1,000 frequencies
//   BM_EvaluatePlain        the same with plain complex Horner on N and D (no scaling)
//
// Each roots benchmark also reports `max_rel_err`: the largest distance from a computed root to
// the nearest root the test polynomial was built from, relative to that root (roots spread over
// six decades, so the comparison shows what scaling and polishing buy).
#include <benchmark/benchmark.h>
#include <Eigen/Eigenvalues>

#include <cmath>
#include <random>

#include "locus/core/polynomial.hpp"
#include "locus/core/transfer_function.hpp"

namespace {

using locus::Complex;
using locus::Polynomial;

std::vector<Complex> TestRoots(int degree) {
  // Conjugate pairs and reals with moduli spread log-uniformly over 1e-3 .. 1e3.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> lg(-3.0, 3.0), ang(0.2, 2.9);
  std::vector<Complex> r;
  while (static_cast<int>(r.size()) + 2 <= degree) {
    const Complex z = std::polar(std::pow(10.0, lg(rng)), ang(rng));
    r.push_back(z);
    r.push_back(std::conj(z));
  }
  if (static_cast<int>(r.size()) < degree) r.emplace_back(-std::pow(10.0, lg(rng)), 0.0);
  return r;
}

double MaxRelError(const std::vector<Complex>& found, const std::vector<Complex>& known) {
  double worst = 0.0;
  for (const Complex& z : found) {
    double best = INFINITY;
    for (const Complex& k : known) best = std::min(best, std::abs(z - k) / std::abs(k));
    worst = std::max(worst, best);
  }
  return worst;
}

std::vector<Complex> PlainCompanion(const Polynomial& p) {
  const int n = p.Degree();
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(n, n);
  for (int i = 1; i < n; ++i) c(i, i - 1) = 1.0;
  for (int i = 0; i < n; ++i) c(i, n - 1) = -p[i] / p.Leading();
  Eigen::EigenSolver<Eigen::MatrixXd> solver(c, false);
  std::vector<Complex> out;
  for (Eigen::Index i = 0; i < solver.eigenvalues().size(); ++i)
    out.push_back(solver.eigenvalues()(i));
  return out;
}

void BM_Roots(benchmark::State& state) {
  const auto known = TestRoots(static_cast<int>(state.range(0)));
  const Polynomial p = Polynomial::FromRoots(known);
  std::vector<Complex> found;
  for (auto _ : state) {
    found = p.Roots().All();
    benchmark::DoNotOptimize(found.data());
  }
  state.counters["max_rel_err"] = MaxRelError(found, known);
}

void BM_RootsPlain(benchmark::State& state) {
  const auto known = TestRoots(static_cast<int>(state.range(0)));
  const Polynomial p = Polynomial::FromRoots(known);
  std::vector<Complex> found;
  for (auto _ : state) {
    found = PlainCompanion(p);
    benchmark::DoNotOptimize(found.data());
  }
  state.counters["max_rel_err"] = MaxRelError(found, known);
}

locus::TransferFunction TenthOrderLoop() {
  const auto poles = TestRoots(10);
  return locus::TransferFunction::FromZpk({-0.5, -3.0, Complex(-0.2, 1.0), Complex(-0.2, -1.0)},
                                          poles, 2.0, 0.3);
}

std::vector<double> Frequencies() {
  std::vector<double> w(1000);
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = std::pow(10.0, -3.0 + 6.0 * double(i) / 999.0);
  return w;
}

void BM_Evaluate10thDelay(benchmark::State& state) {
  const auto g = TenthOrderLoop();
  const auto w = Frequencies();
  for (auto _ : state) {
    Complex acc = 0.0;
    for (double x : w) acc += g.FrequencyResponse(x);
    benchmark::DoNotOptimize(acc);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(w.size()));
}

void BM_EvaluatePlain(benchmark::State& state) {
  const auto g = TenthOrderLoop();
  const auto w = Frequencies();
  for (auto _ : state) {
    Complex acc = 0.0;
    for (double x : w) {
      const Complex s(0.0, x);
      acc += g.Num().Evaluate(s) / g.Den().Evaluate(s) * std::exp(-g.Delay() * s);
    }
    benchmark::DoNotOptimize(acc);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(w.size()));
}

BENCHMARK(BM_Roots)->Arg(10)->Arg(20)->Arg(40)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RootsPlain)->Arg(10)->Arg(20)->Arg(40)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Evaluate10thDelay)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EvaluatePlain)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
