// SparseFrequencyEvaluator refactors each frequency with the pivots of its bucket's anchor and
// factors afresh where those pivots fail tol::kRefactorPivotThreshold. Checked here against a
// fresh KLU factorization and solve per frequency (SparseResponseOptions::refactor = false, the
// method before refactorization), against the mass chain's modal closed form (independent of
// any factorization), for independence of order, grouping and thread count, and on a model
// where the anchor's pivots must be given up (the fallback path).
//
// The chain's modal closed form: tests/support/mass_chain_modal.hpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "locus/sparse/sparse_state_space.hpp"
#include "mass_chain_modal.hpp"

namespace locus {
namespace {

using testing::MassChainModalResponse;

double RelErr(Complex a, Complex b) {
  return std::abs(a - b) / std::abs(b);
}

std::vector<double> LogGrid(double lo, double hi, int count) {
  std::vector<double> w;
  for (int i = 0; i < count; ++i) w.push_back(lo * std::pow(hi / lo, i / (count - 1.0)));
  return w;
}

SparseResponseOptions Threads(int threads, bool refactor = true) {
  SparseResponseOptions o;
  o.threads = threads;
  o.refactor = refactor;
  return o;
}

// 200 masses (400 states), consistent mass matrix, light damping (the benchmark's chain,
// smaller); 120 frequencies over its band 0.01 .. 3 rad/s (top mode 3.46 rad/s).
TEST(SparseRefactor, EqualsFreshFactorizationAndTheModalClosedFormOnTheChain) {
  const MassChainOptions o = testing::BenchChain(200);
  const SparseFrequencyEvaluator ev(MassChain(o));
  const std::vector<double> w = LogGrid(0.01, 3.0, 120);
  const std::vector<Complex> fresh = ev.Responses(w, Threads(1, /*refactor=*/false));
  const SparseFrequencyEvaluator::FactorCounts before = ev.Counts();
  EXPECT_EQ(before.fresh, 120);
  EXPECT_EQ(before.refactored, 0);
  const std::vector<Complex> refactored = ev.Responses(w, Threads(1));
  const SparseFrequencyEvaluator::FactorCounts counts = ev.Counts();
  EXPECT_EQ(counts.refactored + counts.fallbacks, 120);
  EXPECT_GT(counts.refactored, 100);  // most frequencies reuse their anchor's pivots
  // Anchors: 0.01 .. 3 spans buckets [10^(-4/2), 10^(1/2)): 5 of them.
  EXPECT_EQ(counts.fresh - before.fresh, 5 + counts.fallbacks);
  double top = 0.0;
  for (double x : w) top = std::max(top, std::abs(MassChainModalResponse(o, x)));
  int compared = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    SCOPED_TRACE("w = " + std::to_string(w[i]));
    const Complex modal = MassChainModalResponse(o, w[i]);
    // The response falls to 1e-12 of its peak near the top of the band, below which the modal
    // sum in long double cancels: compare where |G| is at least 1e-6 of the peak.
    if (std::abs(modal) < 1e-6 * top) continue;
    ++compared;
    EXPECT_LT(RelErr(refactored[i], fresh[i]), tol::kRefactorAgreement);
    EXPECT_LT(RelErr(refactored[i], modal), 1e-9);
    EXPECT_LT(RelErr(fresh[i], modal), 1e-9);
  }
  EXPECT_GT(compared, 90);
}

// The value at w depends on w only: Responses in any order, for any thread count, equals
// Response(w) bit for bit (the previous blocked refactorization differed between the sweep and
// the single-point margins of the same spec).
TEST(SparseRefactor, ValueDependsOnTheFrequencyOnly) {
  MassChainOptions o;
  o.masses = 100;
  o.mass_kg = 0.01;
  o.stiffness_n_m = 2000.0;
  o.damping_n_s_m = 2.43;
  o.free_ends = true;
  o.velocity_output = true;
  const SparseFrequencyEvaluator ev(MassChain(o));
  std::vector<double> w = LogGrid(1e-3, 1e3, 61);
  const std::vector<Complex> one = ev.Responses(w, Threads(1));
  const std::vector<Complex> two = ev.Responses(w, Threads(2));
  std::vector<double> reversed(w.rbegin(), w.rend());
  const std::vector<Complex> back = ev.Responses(reversed, Threads(3));
  for (std::size_t i = 0; i < w.size(); ++i) {
    SCOPED_TRACE("w = " + std::to_string(w[i]));
    const SparseFrequencyEvaluator fresh_evaluator(ev.Model());
    const Complex single = fresh_evaluator.Response(w[i]);
    EXPECT_EQ(one[i], single);
    EXPECT_EQ(two[i], single);
    EXPECT_EQ(back[w.size() - 1 - i], single);
  }
}

// 40 masses between walls with almost no damping (c = 1e-6), at and beside each natural
// frequency: there Schur complements of the form k l - m w^2 + j c l w pass close to zero, so the
// anchor's pivots give multipliers far above 1 / tol::kRefactorPivotThreshold and the frequency
// must be factored afresh.
TEST(SparseRefactor, FallsBackWherePivotsMustChange) {
  MassChainOptions o;
  o.masses = 40;
  o.mass_kg = 1.0;
  o.stiffness_n_m = 1.0;
  o.damping_n_s_m = 1e-6;
  const SparseFrequencyEvaluator ev(MassChain(o));
  // Dense around the chain's natural frequencies, where the pivots change.
  std::vector<double> w;
  for (double wn : MassChainNaturalFrequencies(o)) {
    for (double d : {-1e-3, -1e-5, 0.0, 1e-5, 1e-3}) w.push_back(wn * (1.0 + d));
  }
  const std::vector<Complex> refactored = ev.Responses(w, Threads(1));
  const SparseFrequencyEvaluator::FactorCounts counts = ev.Counts();
  EXPECT_GT(counts.fallbacks, 0);
  EXPECT_GT(counts.refactored, 0);
  const std::vector<Complex> fresh = ev.Responses(w, Threads(1, /*refactor=*/false));
  for (std::size_t i = 0; i < w.size(); ++i) {
    SCOPED_TRACE("w = " + std::to_string(w[i]));
    // At the resonances (|G| up to 3e7) both paths lose digits in proportion to the peak: the
    // fresh factorization is up to 2.8e-8 from the closed form there, so the two are held to
    // ten times kRefactorAgreement (measured: 1.9e-8).
    EXPECT_LT(RelErr(refactored[i], fresh[i]), 10.0 * tol::kRefactorAgreement);
    EXPECT_LT(RelErr(refactored[i], MassChainModalResponse(o, w[i])), 1e-7);
    EXPECT_LT(RelErr(fresh[i], MassChainModalResponse(o, w[i])), 1e-7);
  }
}

// A general descriptor model, not a chain: A and E sparse, nonsymmetric, with real,
// imaginary and complex entries of jwE - A in the same rows and row scales that change with w;
// B and C dense, D and a delay. The refactored response equals a dense complex LU of jwE - A
// (Eigen, partial pivoting: independent of KLU and of the kernel) and the fresh path, and is the
// same bit for bit in any grouping of the frequencies (lanes of one refactorization).
TEST(SparseRefactor, GeneralDescriptorModelEqualsDenseSolve) {
  const int n = 90;
  std::vector<Eigen::Triplet<double>> ta, te;
  unsigned state = 12345;
  auto uniform = [&]() {  // a fixed linear congruential sequence in [-1, 1)
    state = state * 1103515245u + 12345u;
    return static_cast<double>((state >> 8) & 0xFFFF) / 32768.0 - 1.0;
  };
  for (int i = 0; i < n; ++i) {
    ta.emplace_back(i, i, -3.0 - std::abs(uniform()));
    te.emplace_back(i, i, 1.0 + 0.5 * uniform());
    for (int d : {1, 7, 31}) {
      ta.emplace_back(i, (i + d) % n, uniform());
      if (d == 7) te.emplace_back((i + d) % n, i, 0.2 * uniform());
    }
  }
  SparseMatrixD a(n, n), e(n, n);
  a.setFromTriplets(ta.begin(), ta.end());
  e.setFromTriplets(te.begin(), te.end());
  Eigen::VectorXd b(n);
  Eigen::RowVectorXd c(n);
  for (int i = 0; i < n; ++i) {
    b(i) = uniform();
    c(i) = uniform();
  }
  const SparseStateSpace g(a, e, b, c, 0.3, 0.05);
  const SparseFrequencyEvaluator ev(g);
  const std::vector<double> w = LogGrid(1e-2, 1e3, 37);
  const std::vector<Complex> refactored = ev.Responses(w, Threads(1));
  const std::vector<Complex> fresh = ev.Responses(w, Threads(1, /*refactor=*/false));
  EXPECT_GT(ev.Counts().refactored, 30);
  const Eigen::MatrixXcd ad = Eigen::MatrixXd(a).cast<Complex>();
  const Eigen::MatrixXcd ed = Eigen::MatrixXd(e).cast<Complex>();
  for (std::size_t i = 0; i < w.size(); ++i) {
    SCOPED_TRACE("w = " + std::to_string(w[i]));
    const Eigen::MatrixXcd m = Complex(0.0, w[i]) * ed - ad;
    const Eigen::VectorXcd x = m.partialPivLu().solve(b.cast<Complex>());
    const Complex want = ((c.cast<Complex>() * x)(0) + 0.3) * std::exp(Complex(0.0, -0.05 * w[i]));
    EXPECT_LT(RelErr(refactored[i], want), 1e-12);
    EXPECT_LT(RelErr(refactored[i], fresh[i]), 1e-12);
    EXPECT_EQ(refactored[i], ev.Response(w[i]));
  }
  std::vector<double> odd;  // another grouping: every third frequency, descending
  std::vector<std::size_t> index;
  for (std::size_t i = w.size(); i-- > 0;) {
    if (i % 3 == 1) {
      odd.push_back(w[i]);
      index.push_back(i);
    }
  }
  const std::vector<Complex> again = ev.Responses(odd, Threads(2));
  for (std::size_t k = 0; k < odd.size(); ++k) {
    EXPECT_EQ(again[k], refactored[index[k]]) << "w = " << odd[k];
  }
}

// Closed form of the smallest chain: two masses between walls, position output,
// G(s) = (k + c s) / ((m s^2 + c s + k)(m s^2 + 3 c s + 3 k)) (modes l = 1 and 3).
TEST(SparseRefactor, TwoMassChainClosedForm) {
  MassChainOptions o;
  o.masses = 2;
  o.mass_kg = 0.5;
  o.stiffness_n_m = 3.0;
  o.damping_n_s_m = 0.1;
  const SparseFrequencyEvaluator ev(MassChain(o));
  const std::vector<double> w = LogGrid(0.1, 30.0, 25);
  const std::vector<Complex> got = ev.Responses(w, Threads(1));
  for (std::size_t i = 0; i < w.size(); ++i) {
    const Complex s(0.0, w[i]);
    const double m = o.mass_kg, c = o.damping_n_s_m, k = o.stiffness_n_m;
    const Complex want =
        (k + c * s) / ((m * s * s + c * s + k) * (m * s * s + 3.0 * c * s + 3.0 * k));
    EXPECT_LT(RelErr(got[i], want), 1e-13) << "w = " << w[i];
    EXPECT_LT(RelErr(got[i], MassChainModalResponse(o, w[i])), 1e-13) << "w = " << w[i];
  }
}

}  // namespace
}  // namespace locus
