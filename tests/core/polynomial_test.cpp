// Polynomial: coefficient order, arithmetic, evaluation and roots, against values built in by
// construction (polynomials formed from chosen roots) and closed forms.
#include "locus/core/polynomial.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "locus/core/error.hpp"
#include "locus/core/tolerances.hpp"

namespace locus {
namespace {

// The expanded coefficients of p without its factors: what the coefficient root finder sees
// (FromRoots keeps its factors, and Roots() would root those instead).
Polynomial Expanded(const Polynomial& p) {
  return Polynomial::FromAscending(p.Ascending());
}

// Distance from z to the nearest of `known`, relative to |known|.
double NearestRelative(Complex z, const std::vector<Complex>& known) {
  double best = INFINITY;
  for (const Complex& k : known)
    best = std::min(best, std::abs(z - k) / std::max(std::abs(k), 1e-300));
  return best;
}

TEST(Polynomial, CoefficientOrderIsPinned) {
  const Polynomial a = Polynomial::FromAscending({1.0, 2.0, 3.0});  // 1 + 2s + 3s^2
  const std::vector<double> desc{3.0, 2.0, 1.0};
  const Polynomial d = Polynomial::FromDescending(desc);
  EXPECT_EQ(a, d);
  EXPECT_EQ(a.Degree(), 2);
  EXPECT_EQ(a[0], 1.0);
  EXPECT_EQ(a[2], 3.0);
  EXPECT_EQ(a.Leading(), 3.0);
  EXPECT_EQ(a.Descending(), desc);
  EXPECT_EQ(a.ToString(), "3 s^2 + 2 s + 1");
}

TEST(Polynomial, ExactLeadingZerosAreDroppedAndZeroPolynomialHasDegreeMinusOne) {
  EXPECT_EQ(Polynomial::FromAscending({1.0, 0.0, 0.0}).Degree(), 0);
  EXPECT_EQ(Polynomial::FromAscending({0.0}).Degree(), -1);
  EXPECT_TRUE(Polynomial().IsZero());
}

TEST(Polynomial, NonFiniteCoefficientsAreInputErrors) {
  EXPECT_THROW(Polynomial::FromAscending({1.0, NAN}), InputError);
  EXPECT_THROW(Polynomial::FromAscending({INFINITY}), InputError);
  const Complex unpaired[] = {Complex(1.0, 1.0)};
  EXPECT_THROW(Polynomial::FromRoots(unpaired), InputError);
}

TEST(Polynomial, Arithmetic) {
  const Polynomial p = Polynomial::FromAscending({1.0, 1.0});   // s + 1
  const Polynomial q = Polynomial::FromAscending({-1.0, 1.0});  // s - 1
  EXPECT_EQ(p * q, Polynomial::FromAscending({-1.0, 0.0, 1.0}));
  EXPECT_EQ(p + q, Polynomial::FromAscending({0.0, 2.0}));
  EXPECT_EQ(p - q, Polynomial::FromAscending({2.0}));
  EXPECT_EQ(p.Pow(3), Polynomial::FromAscending({1.0, 3.0, 3.0, 1.0}));
  EXPECT_EQ(2.0 * p, Polynomial::FromAscending({2.0, 2.0}));
  const auto dm = (p * q + Polynomial::Constant(3.0)).Divide(p);
  EXPECT_EQ(dm.quotient, q);
  EXPECT_EQ(dm.remainder, Polynomial::Constant(3.0));
  EXPECT_THROW(p.Divide(Polynomial()), InputError);
}

TEST(Polynomial, CancellationNoiseBecomesExactZero) {
  // (0.1 + 0.2) s^2 - 0.3 s^2 is 5.6e-17 s^2 in plain double arithmetic.
  const Polynomial a =
      Polynomial::FromAscending({1.0, 0.0, 0.1}) + Polynomial::FromAscending({0.0, 0.0, 0.2});
  const Polynomial b = a - Polynomial::FromAscending({0.0, 0.0, 0.3});
  EXPECT_EQ(b.Degree(), 0);
  EXPECT_EQ(b[0], 1.0);
}

TEST(Polynomial, DerivativeScaledReversed) {
  const Polynomial p = Polynomial::FromAscending({5.0, 4.0, 3.0, 2.0});
  EXPECT_EQ(p.Derivative(), Polynomial::FromAscending({4.0, 6.0, 6.0}));
  EXPECT_EQ(p.Derivative(2), Polynomial::FromAscending({6.0, 12.0}));
  EXPECT_TRUE(p.Derivative(4).IsZero());
  EXPECT_EQ(p.Scaled(2.0), Polynomial::FromAscending({5.0, 8.0, 12.0, 16.0}));
  EXPECT_EQ(p.Reversed(), Polynomial::FromAscending({2.0, 3.0, 4.0, 5.0}));
}

TEST(Polynomial, EvaluationRealAndComplex) {
  const Polynomial p = Polynomial::FromAscending({2.0, -3.0, 1.0});  // (s-1)(s-2)
  EXPECT_EQ(p.Evaluate(3.0), 2.0);
  const Complex s(0.5, 2.0);
  const Complex expected = (s - 1.0) * (s - 2.0);
  EXPECT_NEAR(std::abs(p.Evaluate(s) - expected), 0.0, 1e-15);
  const ScaledValue v = p.EvaluateScaled(Complex(0.0, 10.0));
  EXPECT_EQ(v.power, 2);
  EXPECT_NEAR(std::abs(v.Value(Complex(0.0, 10.0)) - p.Evaluate(Complex(0.0, 10.0))), 0.0, 1e-12);
}

TEST(Polynomial, ScaledEvaluationDoesNotOverflowAtHighDegree) {
  // (s + 1)^60 at s = 1e6 j: |p| = 1e360 overflows a double, the scaled form does not:
  // mantissa = (1 + 1/s)^60 exactly in closed form.
  const Polynomial p = Polynomial::FromAscending({1.0, 1.0}).Pow(60);
  const Complex s(0.0, 1e6);
  const ScaledValue v = p.EvaluateScaled(s);
  EXPECT_EQ(v.power, 60);
  const Complex expected = std::pow(1.0 + 1.0 / s, 60);
  EXPECT_LT(std::abs(v.mantissa - expected) / std::abs(expected), 1e-13);
}

TEST(Polynomial, FromRootsWithConjugatePairs) {
  const std::vector<Complex> r{Complex(-1.0, 2.0), Complex(-3.0, 0.0), Complex(-1.0, -2.0)};
  const Polynomial p = Polynomial::FromRoots(r, 2.0);
  // 2 (s^2 + 2 s + 5)(s + 3) = 2 s^3 + 10 s^2 + 22 s + 30
  EXPECT_EQ(p, Polynomial::FromAscending({30.0, 22.0, 10.0, 2.0}));
}

TEST(Polynomial, WithFactorsOfKeepsTheseCoefficientsAndThatFactorisation) {
  // Coefficients a little off the product (s + 1)(s + 2)(s + 3): their own roots are off too,
  // and WithFactorsOf's result roots the factors of `exact` instead, keeping these coefficients.
  const std::vector<Complex> roots = {-1.0, -2.0, -3.0};
  const Polynomial exact = Polynomial::FromRoots(roots);
  std::vector<double> c = exact.Ascending();
  c[0] *= 1.0 + 1e-6;
  const Polynomial off = Polynomial::FromAscending(c);
  const Polynomial with = off.WithFactorsOf(exact);
  EXPECT_EQ(with.Ascending(), c);
  std::vector<Complex> got = with.Roots().All();
  ASSERT_EQ(got.size(), 3u);
  for (Complex z : got) EXPECT_LE(NearestRelative(z, roots), 1e-15) << z;
  // The coefficients' own roots differ (by about 1e-6 relative at s = -1).
  double worst = 0.0;
  for (Complex z : off.Roots().All()) worst = std::max(worst, NearestRelative(z, roots));
  EXPECT_GT(worst, 1e-8);
  // A factorisation of another degree is an InputError naming it.
  try {
    (void)off.WithFactorsOf(Polynomial::FromRoots(std::vector<Complex>{-1.0, -2.0}));
    ADD_FAILURE() << "no InputError for a degree-2 factorisation of a cubic";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().input, "factored");
    EXPECT_NE(std::string(e.what()).find("degree 3"), std::string::npos) << e.what();
  }
}

TEST(Polynomial, RootsOfLowDegrees) {
  EXPECT_TRUE(Polynomial::Constant(3.0).Roots().roots.empty());
  EXPECT_THROW(Polynomial().Roots(), InputError);
  const RootsResult r1 = Polynomial::FromAscending({3.0, 2.0}).Roots();
  ASSERT_EQ(r1.roots.size(), 1u);
  EXPECT_EQ(r1.roots[0].value, Complex(-1.5, 0.0));
  const RootsResult r2 = Polynomial::FromAscending({5.0, 2.0, 1.0}).Roots();  // -1 +- 2j
  ASSERT_EQ(r2.roots.size(), 2u);
  EXPECT_NEAR(std::abs(r2.roots[0].value - Complex(-1.0, 2.0)), 0.0, 1e-15);
  EXPECT_EQ(r2.roots[1].value, std::conj(r2.roots[0].value));
}

TEST(Polynomial, ExactZeroRoots) {
  // s^3 (s + 1)
  const RootsResult r = Polynomial::FromAscending({0.0, 0.0, 0.0, 1.0, 1.0}).Roots();
  EXPECT_EQ(r.zero_roots, 3);
  ASSERT_EQ(r.roots.size(), 2u);
  EXPECT_EQ(r.roots[0].value, Complex(0.0, 0.0));
  EXPECT_EQ(r.roots[0].multiplicity, 3);
  EXPECT_NEAR(r.roots[1].value.real(), -1.0, 1e-15);
  EXPECT_EQ(r.All().size(), 4u);
}

TEST(Polynomial, SimpleRandomRootsDegreesUpTo40) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> mod(0.5, 2.0), ang(0.05, std::numbers::pi - 0.05);
  for (int degree = 0; degree <= 40; ++degree) {
    std::vector<Complex> known;
    while (static_cast<int>(known.size()) + 2 <= degree) {
      const Complex z = std::polar(mod(rng), ang(rng));
      known.push_back(z);
      known.push_back(std::conj(z));
    }
    if (static_cast<int>(known.size()) < degree) known.emplace_back(-mod(rng), 0.0);
    const Polynomial p = Expanded(Polynomial::FromRoots(known, 1.5));
    const RootsResult r = p.Roots();
    ASSERT_TRUE(r.converged) << "degree " << degree << ": " << r.message;
    const std::vector<Complex> all = r.All();
    ASSERT_EQ(static_cast<int>(all.size()), degree);
    for (const Complex& z : all) {
      EXPECT_LT(NearestRelative(z, known), 1e-8) << "degree " << degree << " root " << z;
    }
    for (const Root& root : r.roots) EXPECT_LE(root.backward_error, tol::kRootBackwardError);
  }
}

class MultipleRoot : public ::testing::TestWithParam<int> {};

TEST_P(MultipleRoot, RealRootOfMultiplicityM) {
  const int m = GetParam();
  // (s + 2)^m (s^2 + s + 1)
  const Polynomial p =
      Polynomial::FromAscending({2.0, 1.0}).Pow(m) * Polynomial::FromAscending({1.0, 1.0, 1.0});
  const RootsResult r = p.Roots();
  ASSERT_TRUE(r.converged) << r.message;
  bool found = false;
  for (const Root& root : r.roots) {
    if (std::abs(root.value + 2.0) < 1e-3) {
      found = true;
      EXPECT_EQ(root.multiplicity, m);
      EXPECT_NEAR(root.value.real(), -2.0, 1e-12);
      EXPECT_EQ(root.value.imag(), 0.0);
    }
  }
  EXPECT_TRUE(found);
  EXPECT_EQ(r.All().size(), static_cast<std::size_t>(m + 2));
}

TEST_P(MultipleRoot, ComplexPairOfMultiplicityM) {
  const int m = GetParam();
  // (s^2 + 2 s + 5)^m (s + 0.5): roots -1 +- 2j, m-fold
  const Polynomial p =
      Polynomial::FromAscending({5.0, 2.0, 1.0}).Pow(m) * Polynomial::FromAscending({0.5, 1.0});
  const RootsResult r = p.Roots();
  ASSERT_TRUE(r.converged) << r.message;
  int pairs = 0;
  for (const Root& root : r.roots) {
    if (std::abs(root.value - Complex(-1.0, 2.0)) < 1e-3 ||
        std::abs(root.value - Complex(-1.0, -2.0)) < 1e-3) {
      ++pairs;
      EXPECT_EQ(root.multiplicity, m);
      EXPECT_LT(std::abs(std::abs(root.value.imag()) - 2.0), 1e-11);
      EXPECT_LT(std::abs(root.value.real() + 1.0), 1e-11);
    }
  }
  EXPECT_EQ(pairs, 2);
}

INSTANTIATE_TEST_SUITE_P(Multiplicity2To8, MultipleRoot, ::testing::Values(2, 3, 4, 6, 8));

TEST(Polynomial, MultipleRootBesideASimpleNeighbour) {
  // (s + 1)^3 (s + 1.02): the triple root is found as one, its neighbour separately.
  const Polynomial p =
      Polynomial::FromAscending({1.0, 1.0}).Pow(3) * Polynomial::FromAscending({1.02, 1.0});
  const RootsResult r = p.Roots();
  ASSERT_TRUE(r.converged) << r.message;
  ASSERT_EQ(r.roots.size(), 2u);
  for (const Root& root : r.roots) {
    if (root.multiplicity == 3) {
      EXPECT_NEAR(root.value.real(), -1.0, 1e-12);
    } else {
      EXPECT_EQ(root.multiplicity, 1);
      EXPECT_NEAR(root.value.real(), -1.02, 1e-9);
    }
  }
}

TEST(Polynomial, ClusteredRootsAreSeparateWhenDistinct) {
  // Roots 1 and 1 + 1e-6 (and -3): distinct, each recovered to ~ eps / 1e-6.
  const std::vector<Complex> known{1.0, 1.0 + 1e-6, -3.0};
  const RootsResult r = Expanded(Polynomial::FromRoots(known)).Roots();
  ASSERT_TRUE(r.converged) << r.message;
  const auto all = r.All();
  ASSERT_EQ(all.size(), 3u);
  for (const Root& root : r.roots) EXPECT_EQ(root.multiplicity, 1);
  for (const Complex& z : all) EXPECT_LT(NearestRelative(z, known), 1e-9);
  // Both members of the cluster are found, not one twice.
  EXPECT_GT(std::abs(all[0] - all[1]), 5e-7);
}

TEST(Polynomial, RootsSpreadOverTenDecades) {
  std::vector<Complex> known;
  for (int e = -5; e <= 5; ++e) known.emplace_back(-std::pow(10.0, e), 0.0);
  const RootsResult r = Expanded(Polynomial::FromRoots(known)).Roots();
  ASSERT_TRUE(r.converged) << r.message;
  const auto all = r.All();
  ASSERT_EQ(all.size(), known.size());
  for (const Complex& z : all) EXPECT_LT(NearestRelative(z, known), 1e-12) << z;
}

TEST(Polynomial, NegligibleLeadingTermIsTrimmedVisibly) {
  // 1e-15 s^3 + (s + 1)(s + 2): the leading term would add a root near -1e15.
  const Polynomial p = Polynomial::FromAscending({2.0, 3.0, 1.0, 1e-15});
  const RootsResult r = p.Roots();
  EXPECT_EQ(r.trimmed_leading, 1);
  EXPECT_EQ(r.degree, 2);
  EXPECT_FALSE(r.message.empty());
  const auto all = r.All();
  ASSERT_EQ(all.size(), 2u);
  EXPECT_LT(NearestRelative(all[0], {-1.0, -2.0}), 1e-14);
  EXPECT_LT(NearestRelative(all[1], {-1.0, -2.0}), 1e-14);
  // With trimming off the large root is found too: -1e15 to leading order.
  RootsOptions keep;
  keep.leading_trim = 0.0;
  const RootsResult full = p.Roots(keep);
  EXPECT_EQ(full.trimmed_leading, 0);
  ASSERT_EQ(full.All().size(), 3u);
  EXPECT_LT(std::abs(full.roots.back().value.real() + 1e15) / 1e15, 1e-10);
}

TEST(Polynomial, WideButLegitimateCoefficientsAreNotTrimmed) {
  // (s + 1e8)^2 = s^2 + 2e8 s + 1e16: leading term 1 is 1e-16 of the largest, yet meaningful.
  const RootsResult r = Polynomial::FromAscending({1e16, 2e8, 1.0}).Roots();
  EXPECT_EQ(r.trimmed_leading, 0);
  ASSERT_EQ(r.roots.size(), 1u);
  EXPECT_EQ(r.roots[0].multiplicity, 2);
  EXPECT_NEAR(r.roots[0].value.real() / -1e8, 1.0, 1e-12);
}

TEST(Polynomial, CubicsFromTheClosedFormOrTheCompanionMatrixAgree) {
  // Cubics in expanded form, each root known by construction (dyadic, so the coefficients are
  // exact): three real, a real root and a pair, a triple root, a double root beside a simple one,
  // and spreads over 16 decades (where the closed form's shift loses the small root and the
  // companion matrix takes over). Each is checked against its roots, multiplicities included.
  struct Case {
    std::vector<Complex> roots;
    double tol;
  };
  const Case cases[] = {
      {{-1.0, -2.0, -4.0}, 4e-15},
      {{0.5, -3.0, 6.0}, 4e-15},
      {{-2.0, {-1.0, 2.0}, {-1.0, -2.0}}, 4e-15},
      {{-0.0625, {-0.25, 8.0}, {-0.25, -8.0}}, 4e-15},
      {{-1.0, -1.0, -1.0}, 1e-15},
      {{-0.5, -0.5, -4.0}, 1e-15},
      {{-0x1p-27, -1.0, -0x1p27}, 1e-14},
      {{-0x1p-26, {-0x1p26, 0x1p26}, {-0x1p26, -0x1p26}}, 1e-14},
  };
  for (const Case& c : cases) {
    const RootsResult r = Expanded(Polynomial::FromRoots(c.roots)).Roots();
    ASSERT_TRUE(r.converged) << r.message;
    const std::vector<Complex> got = r.All();
    ASSERT_EQ(got.size(), 3u);
    for (const Complex& z : c.roots) EXPECT_LE(NearestRelative(z, got), c.tol) << z;
    for (const Complex& z : got) EXPECT_LE(NearestRelative(z, c.roots), c.tol) << z;
    int max_multiplicity = 0;
    for (const Root& x : r.roots) max_multiplicity = std::max(max_multiplicity, x.multiplicity);
    const int want = c.roots[0] == c.roots[1] ? (c.roots[1] == c.roots[2] ? 3 : 2) : 1;
    EXPECT_EQ(max_multiplicity, want) << c.roots[0];
  }
}

TEST(Polynomial, QuadraticAndLinearRootsInClosedForm) {
  // Dyadic roots, so the coefficients are exact and the roots are known exactly.
  struct Case {
    double r1, r2;  // real roots, or re +- j im when complex is true
    bool complex;
  };
  const Case cases[] = {{-3.0, -0.125, false},        {-1024.0, -0.0009765625, false},
                        {2.5, -0.75, false},          {-0.5, 4.0, true},
                        {-0.001953125, 8.0, true},    {1.5, 0.25, true},
                        {-1.0, -1.0 - 0x1p-20, false}};  // the last one is a close pair
  for (const Case& c : cases) {
    const Polynomial p =
        c.complex ? Polynomial::FromAscending({c.r1 * c.r1 + c.r2 * c.r2, -2.0 * c.r1, 1.0})
                  : Polynomial::FromAscending({c.r1 * c.r2, -(c.r1 + c.r2), 1.0});
    const RootsResult r = p.Roots();
    ASSERT_TRUE(r.converged) << r.message;
    const std::vector<Complex> want = c.complex ? std::vector<Complex>{{c.r1, c.r2}, {c.r1, -c.r2}}
                                                : std::vector<Complex>{{c.r1, 0.0}, {c.r2, 0.0}};
    const std::vector<Complex> got = r.All();
    ASSERT_EQ(got.size(), 2u);
    // A close pair 2^-20 apart is known only to about sqrt(eps) / 2^-20 relative.
    const double tol = c.r1 == -1.0 ? 1e-9 : 4e-16;
    for (const Complex& z : want) EXPECT_LE(NearestRelative(z, got), tol) << z;
    if (c.complex) {
      EXPECT_EQ(r.roots[0].value, std::conj(r.roots[1].value));
    }
  }
  const RootsResult lin = Polynomial::FromAscending({3.0, -0.25}).Roots();
  ASSERT_EQ(lin.roots.size(), 1u);
  EXPECT_EQ(lin.roots[0].value, Complex(12.0, 0.0));
  // A double root is reported with its multiplicity, not as two roots.
  const RootsResult dbl = Polynomial::FromAscending({0.25, 1.0, 1.0}).Roots();
  ASSERT_EQ(dbl.roots.size(), 1u);
  EXPECT_EQ(dbl.roots[0].multiplicity, 2);
  EXPECT_NEAR(dbl.roots[0].value.real(), -0.5, 1e-15);
}

}  // namespace
}  // namespace locus
