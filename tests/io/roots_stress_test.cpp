// Stress cases of the root finder's accuracy statement (issue 24): every computed root is
// either within its stated accuracy of the exact root, or the statement is flagged (the roots'
// RootsAccuracyMet is false, which `locus poles` prints as a note and as "met": false). The
// exact roots of the double-coefficient polynomials are mpmath's (polyroots at 80 digits, the
// coefficients expanded in double arithmetic exactly as Expand does, then taken as exact):
//   /usr/bin/python3: asc = expand(roots); mpmath.polyroots([mpf(a) for a in reversed(asc)],
//                     maxsteps=4000, extraprec=4000)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "locus/core/root_bounds.hpp"
#include "locus/io/roots_accuracy_io.hpp"

namespace locus {
namespace {

// Ascending coefficients of prod (s - r), multiplied out in double arithmetic.
Polynomial Expand(const std::vector<double>& roots) {
  std::vector<double> asc{1.0};
  for (double r : roots) {
    std::vector<double> next(asc.size() + 1, 0.0);
    for (std::size_t i = 0; i < asc.size(); ++i) {
      next[i + 1] += asc[i];
      next[i] -= r * asc[i];
    }
    asc = next;
  }
  return Polynomial::FromAscending(asc);
}

// Each computed root: its relative error against the nearest exact root is within
// 2 max(estimate, 1e-12) (simple roots), or the statement is flagged as not met.
void ExpectRightOrFlagged(const Polynomial& p, const std::vector<Complex>& exact) {
  const RootsResult r = p.Roots();
  const RootsVerification v = VerifyRoots(p, r);
  const bool met = io::RootsAccuracyMet(r, v);
  for (std::size_t i = 0; i < r.roots.size(); ++i) {
    const Complex z = r.roots[i].value;
    double error = INFINITY;
    for (const Complex& e : exact) error = std::min(error, std::abs(z - e) / std::abs(e));
    // The bound always holds where it is finite, up to the rounding of this comparison itself:
    // the exact roots are recorded in double (half an ulp each) and the relative difference of
    // two doubles is computed in double, so errors below 8 eps are not resolved here.
    if (std::isfinite(v.relative_bounds[i])) {
      EXPECT_LE(error, v.relative_bounds[i] * 1.0000001 + 8.0 * 2.220446049250313e-16)
          << "root " << z;
    }
    if (met && r.roots[i].multiplicity == 1) {
      EXPECT_LE(error, 2.0 * std::max(r.roots[i].forward_error_estimate, 1e-12))
          << "root " << z << " is stated to " << r.roots[i].forward_error_estimate
          << " and not flagged";
    }
  }
}

TEST(RootsStress, SixteenDecadesOfPoles) {
  std::vector<double> roots;
  for (double x :
       {1e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1, 1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7}) {
    roots.push_back(-x);
  }
  const std::vector<Complex> exact = {
      -9999999.9999999999455,    -1000000.0000000001554,    -99999.999999999970994,
      -10000.000000000005011,    -999.99999999999946783,    -100.00000000000000928,
      -9.9999999999999992562,    -0.99999999999999992606,   -0.10000000000000002236,
      -0.009999999999999993951,  -0.0010000000000000006087, -0.00010000000000000002374,
      -9.9999999999999939123e-6, -1.0000000000000006251e-6, -9.9999999999999985855e-8,
      -1.0000000000000002389e-8};
  ExpectRightOrFlagged(Expand(roots), exact);
}

TEST(RootsStress, ClusterOneNanoApart) {
  ExpectRightOrFlagged(Expand({-1.0, -1.0 - 1e-9, -2.0}), {-2.0, -1.0000000010000000827, -1.0});
}

TEST(RootsStress, OrderSixty) {
  // s^60 + 0.5: roots 0.5^(1/60) exp(i pi (2k+1)/60), closed form (coefficients exact).
  std::vector<double> asc(61, 0.0);
  asc[0] = 0.5;
  asc[60] = 1.0;
  std::vector<Complex> exact;
  for (int k = 0; k < 60; ++k) {
    exact.push_back(std::pow(0.5, 1.0 / 60.0) *
                    std::exp(Complex(0.0, std::numbers::pi * (2 * k + 1) / 60.0)));
  }
  ExpectRightOrFlagged(Polynomial::FromAscending(asc), exact);
}

TEST(RootsStress, ExpandedWilkinsonIsFlagged) {
  // prod (s - k), k = 1..20, expanded: the computed roots around 14 to 17 are far from the
  // exact ones (the iteration even merges two into a double root), and the flag says so.
  std::vector<double> roots;
  for (int k = 1; k <= 20; ++k) roots.push_back(k);
  const Polynomial p = Expand(roots);
  const RootsResult r = p.Roots();
  const RootsVerification v = VerifyRoots(p, r);
  const std::vector<Complex> exact = {
      1.0000000000000013, 2.0000000000009596, 2.9999999998663996, 4.0000000049594407,
      4.9999999147341429, 6.0000008457166073, 6.9999945554484521, 8.0000244325689386,
      8.999920011868348,  10.000196964905369, 10.999628430240644, 12.000543743635912,
      12.999380734557897, 14.0005479886738,   14.999626582170548, 16.000192083038473,
      16.999927734617732, 18.000018751706041, 18.999996997743891, 20.000000223546402};
  ExpectRightOrFlagged(p, exact);
  double worst = 0.0;
  for (const Root& root : r.roots) {
    double e = INFINITY;
    for (const Complex& x : exact) e = std::min(e, std::abs(root.value - x) / std::abs(x));
    worst = std::max(worst, e);
  }
  if (worst > 2.0 * std::max(r.worst_forward_error_estimate, 1e-12)) {
    EXPECT_FALSE(io::RootsAccuracyMet(r, v)) << "worst error " << worst;
  }
}

TEST(RootsStress, GainsFrom1eMinus300To1e300LeaveTheRootsExact) {
  // A gain scales every coefficient by a power of two times at most one rounding: the roots of
  // k (s+1)(s+2)(s+3) are those of (s+1)(s+2)(s+3), certified to 1e-15.
  for (double k : {1e-300, 1e-150, 1.0, 1e150, 1e300}) {
    const Polynomial p = Polynomial::FromAscending({6.0 * k, 11.0 * k, 6.0 * k, k});
    const RootsResult r = p.Roots();
    const RootsVerification v = VerifyRoots(p, r);
    EXPECT_TRUE(io::RootsAccuracyMet(r, v)) << k;
    EXPECT_LT(v.worst_relative_bound, 1e-14) << k;
  }
}

}  // namespace
}  // namespace locus
