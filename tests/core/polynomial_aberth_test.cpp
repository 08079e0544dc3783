// The Aberth-Ehrlich starting approximations of Polynomial::Roots (lib/core/src/polynomial_aberth),
// against polynomials built from known roots.
#include "polynomial_aberth.hpp"
#include "root_distance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "locus/core/polynomial.hpp"

namespace {

using Complex = std::complex<double>;

using locus::testing::MonicFromRoots;

bool ConjugateSymmetric(const std::vector<Complex>& z) {
  for (const Complex& v : z) {
    bool found = false;
    for (const Complex& u : z) found = found || u == std::conj(v);
    if (!found) return false;
  }
  return true;
}

TEST(Aberth, RandomConjugatePairsOfDegreeTwentyToForty) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> mod(0.5, 2.0);
  std::uniform_real_distribution<double> ang(0.1, std::numbers::pi - 0.1);
  for (int degree : {20, 30, 40}) {
    std::vector<Complex> roots;
    while (static_cast<int>(roots.size()) < degree) {
      const Complex z = std::polar(mod(rng), ang(rng));
      roots.push_back(z);
      roots.push_back(std::conj(z));
    }
    std::vector<Complex> got;
    ASSERT_TRUE(locus::detail::AberthRoots(MonicFromRoots(roots), &got)) << degree;
    ASSERT_EQ(got.size(), roots.size());
    EXPECT_TRUE(ConjugateSymmetric(got));
    EXPECT_LT(locus::testing::WorstRelativeDistance(roots, got), 1e-6) << degree;
  }
}

TEST(Aberth, RealRootsOverEightDecadesComeOutReal) {
  // -10^-4 .. -10^4 (scaled as Roots() scales them: geometric mean 1).
  std::vector<Complex> roots;
  for (int e = -4; e <= 4; ++e) roots.emplace_back(-std::pow(10.0, e), 0.0);
  std::vector<Complex> got;
  ASSERT_TRUE(locus::detail::AberthRoots(MonicFromRoots(roots), &got));
  ASSERT_EQ(got.size(), roots.size());
  for (const Complex& z : got) EXPECT_EQ(z.imag(), 0.0) << z;
  EXPECT_LT(locus::testing::WorstRelativeDistance(roots, got), 1e-10);
}

TEST(Aberth, LightlyDampedModesOverTwoDecades) {
  // The closed loop of margins_bench's order-30 loop has this kind of spectrum: modes 2..200 rad/s
  // with zeta 0.3, here scaled by 1/20.
  std::vector<Complex> roots;
  for (int i = 0; i < 15; ++i) {
    const double w = 0.1 * std::pow(100.0, i / 14.0);
    roots.emplace_back(-0.3 * w, w * std::sqrt(1.0 - 0.09));
    roots.emplace_back(-0.3 * w, -w * std::sqrt(1.0 - 0.09));
  }
  std::vector<Complex> got;
  ASSERT_TRUE(locus::detail::AberthRoots(MonicFromRoots(roots), &got));
  EXPECT_TRUE(ConjugateSymmetric(got));
  EXPECT_LT(locus::testing::WorstRelativeDistance(roots, got), 1e-8);
}

TEST(Aberth, RootsUsesItAndAgreesWithTheKnownRoots) {
  // Degree 12 from expanded coefficients (no factors): the result must be the known roots to the
  // accuracy Roots() promises, whichever starting approximations it used.
  std::vector<Complex> roots;
  for (int k = 1; k <= 6; ++k) {
    roots.emplace_back(-0.5 * k, 1.5 * k);
    roots.emplace_back(-0.5 * k, -1.5 * k);
  }
  const locus::Polynomial p =
      locus::Polynomial::FromAscending(locus::Polynomial::FromRoots(roots).Ascending());
  ASSERT_EQ(p.FactorCount(), 0);
  const locus::RootsResult r = p.Roots();
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_LT(locus::testing::WorstRelativeDistance(roots, r.All()), 1e-12);
  std::vector<Complex> got;
  EXPECT_TRUE(locus::detail::AberthRoots(MonicFromRoots(roots), &got));
}

TEST(Aberth, FromGivenStartsNearTheRoots) {
  // The spectrum of LightlyDampedModesOverTwoDecades, started 1e-3 (relative) away from it, as
  // the open-loop poles start the closed-loop iteration in Margins.
  std::vector<Complex> roots;
  std::vector<Complex> starts;
  for (int i = 0; i < 15; ++i) {
    const double w = 0.1 * std::pow(100.0, i / 14.0);
    const Complex r(-0.3 * w, w * std::sqrt(1.0 - 0.09));
    roots.push_back(r);
    roots.push_back(std::conj(r));
    starts.push_back(r * Complex(1.0 + 1e-3, 1e-3));
    starts.push_back(std::conj(starts.back()));
  }
  std::vector<Complex> got;
  ASSERT_TRUE(locus::detail::AberthRoots(MonicFromRoots(roots), starts, &got));
  EXPECT_TRUE(ConjugateSymmetric(got));
  EXPECT_LT(locus::testing::WorstRelativeDistance(roots, got), 1e-8);
  // One start per root, or the caller's fallback runs.
  starts.pop_back();
  EXPECT_FALSE(locus::detail::AberthRoots(MonicFromRoots(roots), starts, &got));
}

// Bitwise equality of two Newton records (the lanes must do exactly the one-point operations).
void ExpectSameNewton(const locus::detail::Newton& a, const locus::detail::Newton& b,
                      const std::string& where) {
  EXPECT_EQ(a.ok, b.ok) << where;
  EXPECT_EQ(a.ratio, b.ratio) << where;
  EXPECT_EQ(a.backward, b.backward) << where;
  EXPECT_EQ(a.abs_sum, b.abs_sum) << where;
  EXPECT_EQ(a.deriv_norm, b.deriv_norm) << where;
}

TEST(Aberth, BatchedNewtonRatiosAreTheOnePointValues) {
  // Points inside and outside the unit circle in every count from 1 to 11 (full batches of four,
  // padded partial ones, and both Horner variants mixed), degrees 1 to 31.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> coef(-3.0, 3.0);
  std::uniform_real_distribution<double> logr(-2.0, 2.0);
  std::uniform_real_distribution<double> ang(-std::numbers::pi, std::numbers::pi);
  for (int degree : {1, 2, 5, 16, 31}) {
    std::vector<double> q(static_cast<std::size_t>(degree));
    for (double& c : q) c = coef(rng);
    for (std::size_t count = 1; count <= 11; ++count) {
      std::vector<Complex> z(count);
      for (Complex& v : z) v = std::polar(std::exp(logr(rng)), ang(rng));
      std::vector<locus::detail::Newton> batch(count);
      locus::detail::NewtonRatios(q, 1.5, z, batch.data());
      for (std::size_t i = 0; i < count; ++i) {
        ExpectSameNewton(batch[i], locus::detail::NewtonRatio(q, 1.5, z[i]),
                         "degree " + std::to_string(degree) + ", point " + std::to_string(i) +
                             " of " + std::to_string(count));
      }
    }
  }
}

TEST(Aberth, NewtonDataAtTheRootsAreThoseOfTheRootsThemselves) {
  // The half-work iteration hands its last evaluations to the polishing: each one must be the
  // Newton data at the returned value (a mirror image's the conjugate of its upper member's).
  std::vector<Complex> roots = {{-0.5, 0.0}, {-4.0, 0.0}};
  std::vector<Complex> starts = {{-0.6, 0.0}, {-3.5, 0.0}};
  for (int i = 0; i < 9; ++i) {
    const double w = 0.2 * std::pow(50.0, i / 8.0);
    const Complex r(-0.25 * w, 0.9 * w);
    roots.push_back(r);
    roots.push_back(std::conj(r));
    starts.push_back(r * Complex(1.0 + 2e-2, 1e-2));
    starts.push_back(std::conj(starts.back()));
  }
  const std::vector<double> q = MonicFromRoots(roots);
  std::vector<Complex> got;
  std::vector<locus::detail::Newton> at;
  ASSERT_TRUE(locus::detail::AberthRoots(q, starts, &got, &at));
  ASSERT_EQ(at.size(), got.size());
  EXPECT_TRUE(ConjugateSymmetric(got));
  EXPECT_LT(locus::testing::WorstRelativeDistance(roots, got), 1e-10);
  int known = 0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    if (!at[i].ok) continue;
    ++known;
    ExpectSameNewton(at[i], locus::detail::NewtonRatio(q, 1.0, got[i]),
                     "root " + std::to_string(i));
  }
  EXPECT_EQ(known, static_cast<int>(got.size()));  // no pair near the axis here
  // The full iteration (non-symmetric starts) hands over nothing.
  starts.back() += Complex(1e-3, 0.0);
  ASSERT_TRUE(locus::detail::AberthRoots(q, starts, &got, &at));
  EXPECT_TRUE(at.empty());
}

TEST(Aberth, CoincidentRealStartsSplitIntoAConjugatePair) {
  // The closed loop of 8/(s+1)^3: (s+1)^3 + 8 = 0 has roots -3 and +-j sqrt(3), and the open-loop
  // poles give three identical real starts: they must be moved apart and off the real axis.
  const std::vector<Complex> roots = {{-3.0, 0.0}, {0.0, std::sqrt(3.0)}, {0.0, -std::sqrt(3.0)}};
  const std::vector<Complex> starts(3, Complex(-1.0, 0.0));
  std::vector<Complex> got;
  ASSERT_TRUE(locus::detail::AberthRoots(MonicFromRoots(roots), starts, &got));
  ASSERT_EQ(got.size(), 3u);
  EXPECT_TRUE(ConjugateSymmetric(got));
  for (const Complex& w : roots) {
    double best = INFINITY;
    for (const Complex& g : got) best = std::min(best, std::abs(g - w));
    EXPECT_LT(best, 1e-12) << w;
  }
}

TEST(Aberth, StartingPointsChangeThePathNotTheRoots) {
  // Polynomial::Roots with RootsOptions::starting_points (the open-loop poles of a closed loop)
  // against Roots without them: the same roots to their forward-error estimates.
  locus::Polynomial den = locus::Polynomial::S();
  for (int i = 0; i < 14; ++i) {
    const double w = 2.0 * std::pow(100.0, i / 13.0);
    den *= locus::Polynomial::FromAscending({w * w, 0.6 * w, 1.0});
  }
  const locus::Polynomial cl = den + locus::Polynomial::Constant(0.9 * den[1]);
  locus::RootsOptions plain;
  plain.leading_trim = 0.0;
  locus::RootsOptions started = plain;
  started.starting_points = den.Roots().All();
  ASSERT_EQ(static_cast<int>(started.starting_points.size()), cl.Degree());
  const locus::RootsResult a = cl.Roots(plain);
  const locus::RootsResult b = cl.Roots(started);
  ASSERT_TRUE(a.converged && b.converged) << a.message << " / " << b.message;
  ASSERT_EQ(a.roots.size(), b.roots.size());
  for (std::size_t i = 0; i < a.roots.size(); ++i) {
    const double tol = 4.0 * std::max(a.roots[i].forward_error_estimate, 1e-15);
    EXPECT_LE(std::abs(a.roots[i].value - b.roots[i].value), tol * std::abs(a.roots[i].value))
        << a.roots[i].value << " vs " << b.roots[i].value;
  }
  // A wrong count is ignored (the usual starts), a non-finite value rejected by name.
  started.starting_points.pop_back();
  EXPECT_EQ(cl.Roots(started).roots.size(), a.roots.size());
  started.starting_points.push_back(Complex(NAN, 0.0));
  std::string why;
  EXPECT_FALSE(started.IsValid(&why));
  EXPECT_NE(why.find("starting_points"), std::string::npos) << why;
}

}  // namespace
