// A posteriori root bounds (locus/core/root_bounds.hpp, issue 24) against the exact roots of
// the same double-coefficient polynomials, computed with mpmath (polyroots at 60 digits, the
// coefficients taken as the doubles themselves):
//   /usr/bin/python3 -c "import mpmath; mpmath.mp.dps=60; ...; mpmath.polyroots(cs,
//       maxsteps=2000, extraprec=2000)"
// Every bound must hold (an exact root within it) and a root the iteration misplaced must not
// be certified.
#include "locus/core/root_bounds.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace locus {
namespace {

// Wilkinson's prod_{k=1..20} (s - k), expanded in double precision (ascending coefficients).
Polynomial ExpandedWilkinson20() {
  std::vector<double> asc{1.0};
  for (int k = 1; k <= 20; ++k) {
    std::vector<double> next(asc.size() + 1, 0.0);
    for (std::size_t i = 0; i < asc.size(); ++i) {
      next[i + 1] += asc[i];
      next[i] -= k * asc[i];
    }
    asc = next;
  }
  return Polynomial::FromAscending(asc);
}

// The exact roots of ExpandedWilkinson20() (all real), mpmath.
const std::vector<double> kWilkinsonRoots = {
    1.0000000000000013, 2.0000000000009596, 2.9999999998663996, 4.0000000049594407,
    4.9999999147341429, 6.0000008457166073, 6.9999945554484521, 8.0000244325689386,
    8.999920011868348,  10.000196964905369, 10.999628430240644, 12.000543743635912,
    12.999380734557897, 14.0005479886738,   14.999626582170548, 16.000192083038473,
    16.999927734617732, 18.000018751706041, 18.999996997743891, 20.000000223546402};

double DistanceToExact(Complex z) {
  double best = INFINITY;
  for (double r : kWilkinsonRoots) best = std::min(best, std::abs(z - Complex(r, 0.0)));
  return best;
}

TEST(RootBounds, EveryFiniteBoundHoldsForExpandedWilkinson) {
  const Polynomial p = ExpandedWilkinson20();
  const RootsResult r = p.Roots();
  const RootsVerification v = VerifyRoots(p, r);
  ASSERT_TRUE(v.checked);
  ASSERT_EQ(v.relative_bounds.size(), r.roots.size());
  int certified = 0;
  for (std::size_t i = 0; i < r.roots.size(); ++i) {
    const double bound = v.relative_bounds[i] * std::abs(r.roots[i].value);
    if (!std::isfinite(bound)) continue;
    ++certified;
    EXPECT_LE(DistanceToExact(r.roots[i].value), bound)
        << "root " << r.roots[i].value << " bound " << bound;
  }
  EXPECT_GE(certified, 10);  // the small roots at least are certified
}

TEST(RootBounds, AFalseMultipleRootIsNotCertified) {
  // (s-1)(s-2)(s-3): no disk around 2 or 2.5 holds exactly two roots by Pellet's test, and none
  // around 10 exactly one.
  const Polynomial p = Polynomial::FromAscending({-6.0, 11.0, -6.0, 1.0});
  EXPECT_TRUE(std::isinf(RootErrorBound(p, Complex(2.0, 0.0), 2)));
  EXPECT_TRUE(std::isinf(RootErrorBound(p, Complex(2.5, 0.0), 2)));
  EXPECT_TRUE(std::isinf(RootErrorBound(p, Complex(10.0, 0.0), 1)));
  // The expanded Wilkinson polynomial has 20 simple roots about 1 apart: a multiple root that
  // the iteration claims for it (its cluster analysis merges 16 and 17) cannot be certified.
  const Polynomial w = ExpandedWilkinson20();
  const RootsResult r = w.Roots();
  const RootsVerification v = VerifyRoots(w, r);
  for (std::size_t i = 0; i < r.roots.size(); ++i) {
    if (r.roots[i].multiplicity > 1) {
      EXPECT_TRUE(std::isinf(v.relative_bounds[i]));
    }
  }
}

TEST(RootBounds, ExactRootsGetTightBounds) {
  const Polynomial q = Polynomial::FromAscending({6.0, -5.0, 1.0});  // (s-2)(s-3)
  EXPECT_LT(RootErrorBound(q, Complex(2.0, 0.0), 1), 1e-15);
  EXPECT_LT(RootErrorBound(q, Complex(3.0, 0.0), 1), 1e-15);
  // A computed root off by 1e-9 gets a bound that covers the 1e-9, and not much more.
  const double off = RootErrorBound(q, Complex(2.0 + 1e-9, 0.0), 1);
  EXPECT_GE(off, 1e-9);
  EXPECT_LE(off, 3e-9);
  // (s+1)^3: the triple root is certified; its individual roots are known only to about the
  // cube root of the evaluation's rounding (long double), which the bound says.
  const Polynomial d = Polynomial::FromAscending({1.0, 3.0, 3.0, 1.0});
  const double triple = RootErrorBound(d, Complex(-1.0, 0.0), 3);
  EXPECT_TRUE(std::isfinite(triple));
  EXPECT_LT(triple, 1e-5);
  EXPECT_TRUE(std::isnan(RootErrorBound(d, Complex(-1.0, 0.0), 4)));
}

}  // namespace
}  // namespace locus
