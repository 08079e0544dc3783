// The starting points of the half-work Aberth iteration from a closed loop's open-loop poles
// (lib/core/src/polynomial_aberth.cpp, RealPatternStarts): real starts whose roots have broken
// away into conjugate pairs are replaced by pair starts, so that the half-work iteration (which
// keeps reals real) settles instead of failing over to the full one. Checked against closed
// forms: D(s) = s (s+1)(s+4)(s+5) = u (u + 4) with u = s^2 + 5 s, so D + K = (u - u1)(u - u2),
// u1,2 = -2 +- sqrt(4 - K), and s = (-5 +- sqrt(25 + 4 u)) / 2; and s (s+1)(s+2) + 6 =
// (s + 3)(s^2 + 2).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "locus/core/polynomial.hpp"
#include "polynomial_aberth.hpp"
#include "root_distance.hpp"

namespace {

using Complex = std::complex<double>;
using LComplex = std::complex<long double>;

// The roots of D + K for D = s (s+1)(s+4)(s+5), from the closed form in long double.
std::vector<Complex> QuarticRoots(long double k) {
  std::vector<Complex> out;
  const LComplex root = std::sqrt(LComplex(4.0L - k, 0.0L));
  for (const LComplex u : {LComplex(-2.0L) + root, LComplex(-2.0L) - root}) {
    const LComplex w = std::sqrt(LComplex(25.0L) + 4.0L * u);
    for (const LComplex s : {(-5.0L + w) / 2.0L, (-5.0L - w) / 2.0L})
      out.emplace_back(static_cast<double>(s.real()), static_cast<double>(s.imag()));
  }
  return out;
}

TEST(AberthPattern, BreakawayPairsFromFourRealStartsTakeTheHalfWorkIteration) {
  // K = 8: two breakaways (between 0 and -1, between -4 and -5), no real root left. K = 5: the
  // same pattern closer to the breakaway gain 4. K = 3: four real roots, the starts' own pattern.
  const std::vector<Complex> starts = {0.0, -1.0, -4.0, -5.0};
  for (double k : {8.0, 5.0, 3.0}) {
    // s^4 + 10 s^3 + 29 s^2 + 20 s + K, monic, ascending q_0 .. q_3 (exact integers).
    const std::vector<double> q = {k, 20.0, 29.0, 10.0};
    std::vector<Complex> got;
    std::vector<locus::detail::Newton> at;
    ASSERT_TRUE(locus::detail::AberthRoots(q, starts, &got, &at)) << k;
    // Newton data come back only from the half-work iteration (the full one hands over none).
    EXPECT_EQ(at.size(), 4u) << k;
    ASSERT_EQ(got.size(), 4u);
    EXPECT_LT(locus::testing::WorstRelativeDistance(QuarticRoots(k), got), 1e-13) << k;
  }
}

TEST(AberthPattern, RootsFromOpenLoopStartsMatchTheClosedForms) {
  // Through Polynomial::Roots (polishing, clustering, accuracy figures), with the open-loop
  // poles as RootsOptions::starting_points, as the margins' closed-loop-pole check calls it.
  const locus::Polynomial d =
      locus::Polynomial::FromRoots(std::vector<Complex>{0.0, -1.0, -4.0, -5.0});
  for (double k : {8.0, 5.0, 3.0, 0.5}) {
    locus::RootsOptions o;
    o.leading_trim = 0.0;
    o.starting_points = {0.0, -1.0, -4.0, -5.0};
    const locus::RootsResult r = (d + locus::Polynomial::Constant(k)).Roots(o);
    ASSERT_TRUE(r.converged && r.accurate) << r.message;
    const std::vector<Complex> want = QuarticRoots(k);
    const std::vector<Complex> got = r.All();
    EXPECT_LT(locus::testing::WorstRelativeDistance(want, got), 1e-14) << k;
    // The stated forward-error estimates hold (within the factor a first-order estimate needs).
    for (const locus::Root& root : r.roots) {
      double best = INFINITY;
      for (const Complex& w : want) best = std::min(best, std::abs(root.value - w) / std::abs(w));
      EXPECT_LE(best, 4.0 * root.forward_error_estimate + 1e-16) << root.value;
    }
  }
  // A cubic with starts takes the closed form: s (s+1)(s+2) + 6 = (s + 3)(s^2 + 2).
  const locus::Polynomial c = locus::Polynomial::FromRoots(std::vector<Complex>{0.0, -1.0, -2.0}) +
                              locus::Polynomial::Constant(6.0);
  locus::RootsOptions o;
  o.leading_trim = 0.0;
  o.starting_points = {0.0, -1.0, -2.0};
  const locus::RootsResult r = c.Roots(o);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_LT(locus::testing::WorstRelativeDistance(
                {-3.0, {0.0, std::sqrt(2.0)}, {0.0, -std::sqrt(2.0)}}, r.All()),
            1e-15);
}

}  // namespace
