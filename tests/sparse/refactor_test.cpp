// SparseFrequencyEvaluator refactors each frequency with the pivots of its bucket's anchor and
// factors afresh where those pivots fail tol::kRefactorPivotThreshold. Checked here against a
// fresh KLU factorization and solve per frequency (SparseResponseOptions::refactor = false, the
// method before refactorization), against the mass chain's modal closed form (independent of
// any factorization), for independence of order, grouping and thread count, and on a model
// where the anchor's pivots must be given up (the fallback path).
//
// Modal form of the chain (sparse_state_space.hpp): with orthonormal eigenvectors phi_j of the
// Laplacian (fixed ends: sqrt(2/(n+1)) sin(i j pi/(n+1)), j = 1..n; free ends: sqrt(1/n) for
// j = 0, else sqrt(2/n) cos((i - 1/2) j pi/n), j = 0..n-1), l_j = 4 sin^2(theta_j/2),
// m_j = m (1 - mu l_j), c_j = c l_j, k_j = k l_j:
//   G(s) = gain s^r sum_j phi_j(1) phi_j(n) / (m_j s^2 + c_j s + k_j)   (r = 1: velocity output),
// summed here in long double.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>
#include <vector>

#include "locus/sparse/sparse_state_space.hpp"

namespace locus {
namespace {

using LComplex = std::complex<long double>;

Complex ModalResponse(const MassChainOptions& o, double w) {
  const int n = o.masses;
  const long double pi = std::numbers::pi_v<long double>;
  const LComplex s(0.0L, w);
  LComplex sum = 0.0L;
  const int first = o.free_ends ? 0 : 1, last = o.free_ends ? n - 1 : n;
  for (int j = first; j <= last; ++j) {
    long double phi1 = 0.0L, phin = 0.0L, theta = 0.0L;
    if (o.free_ends) {
      theta = j * pi / n;
      const long double scale = std::sqrt((j == 0 ? 1.0L : 2.0L) / n);
      phi1 = scale * std::cos(0.5L * theta);
      phin = scale * std::cos((n - 0.5L) * theta);
    } else {
      theta = j * pi / (n + 1);
      const long double scale = std::sqrt(2.0L / (n + 1));
      phi1 = scale * std::sin(theta);
      phin = scale * std::sin(n * theta);
    }
    const long double sn = std::sin(theta / 2.0L);
    const long double l = 4.0L * sn * sn;
    const long double mj = o.mass_kg * (1.0L - o.mass_coupling * l);
    sum += phi1 * phin / (mj * s * s + o.damping_n_s_m * l * s + o.stiffness_n_m * l);
  }
  if (o.velocity_output) sum *= s;
  sum *= o.gain;
  return {static_cast<double>(sum.real()), static_cast<double>(sum.imag())};
}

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
  MassChainOptions o;
  o.masses = 200;
  o.damping_n_s_m = 0.02;
  o.mass_coupling = 1.0 / 6.0;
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
  for (double x : w) top = std::max(top, std::abs(ModalResponse(o, x)));
  int compared = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    SCOPED_TRACE("w = " + std::to_string(w[i]));
    const Complex modal = ModalResponse(o, w[i]);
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
    EXPECT_LT(RelErr(refactored[i], ModalResponse(o, w[i])), 1e-7);
    EXPECT_LT(RelErr(fresh[i], ModalResponse(o, w[i])), 1e-7);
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
    EXPECT_LT(RelErr(got[i], ModalResponse(o, w[i])), 1e-13) << "w = " << w[i];
  }
}

}  // namespace
}  // namespace locus
