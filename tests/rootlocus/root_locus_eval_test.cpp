// The factored evaluation of D + K N the tracer's corrector runs on (root_locus_eval.cpp): its
// value and first two derivatives, on the loop of simple factors (the fast path) and on one with
// repeated real and complex roots (the general path), against the expanded polynomials by
// Horner's rule in long double at points away from the roots; the in-place variants against the
// returning ones; and the disc test's shortcut (a component alone apart) against its full test.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "locus/core/transfer_function.hpp"
#include "root_locus_detail.hpp"

namespace locus {
namespace {

using LComplex = std::complex<long double>;

// p, p' and p'' at z from the coefficients (ascending), Horner in long double.
void Horner(const Polynomial& p, Complex z, LComplex* v, LComplex* d1, LComplex* d2) {
  const std::vector<double>& a = p.Ascending();
  const LComplex x(z.real(), z.imag());
  LComplex f = 0.0L, f1 = 0.0L, f2 = 0.0L;
  for (std::size_t i = a.size(); i-- > 0;) {
    f2 = f2 * x + 2.0L * f1;
    f1 = f1 * x + f;
    f = f * x + static_cast<long double>(a[i]);
  }
  *v = f;
  *d1 = f1;
  *d2 = f2;
}

double RelativeError(Complex computed, LComplex exact) {
  const LComplex c(computed.real(), computed.imag());
  return static_cast<double>(std::abs(c - exact) / std::abs(exact));
}

// cv (scaled by 2^exponent) against D + K N and its derivatives from the coefficients.
void ExpectMatches(const detail::LoopData& loop, Complex s, double k, double tol) {
  const detail::CharValue cv = detail::EvaluateCharacteristic(loop, s, k);
  ASSERT_TRUE(cv.finite) << s;
  const long double scale = std::ldexp(1.0L, cv.exponent);
  LComplex d, d1, d2, n, n1, n2;
  Horner(loop.den, s, &d, &d1, &d2);
  Horner(loop.num, s, &n, &n1, &n2);
  const long double kl = k;
  auto scaled = [&](Complex z) {
    return Complex(static_cast<double>(z.real() * scale), static_cast<double>(z.imag() * scale));
  };
  EXPECT_LE(RelativeError(scaled(cv.d), d), tol) << s;
  EXPECT_LE(RelativeError(scaled(cv.kn), kl * n), tol) << s;
  EXPECT_LE(RelativeError(scaled(cv.f), d + kl * n), tol) << s;
  EXPECT_LE(RelativeError(scaled(cv.f1), d1 + kl * n1), tol) << s;
  EXPECT_LE(RelativeError(scaled(cv.f2), d2 + kl * n2), tol) << s;
  EXPECT_LE(RelativeError(scaled(cv.kn1), kl * n1), tol) << s;
  // The in-place variants give the same numbers as the returning ones.
  detail::CharValue in_place;
  detail::EvaluateCharacteristic(loop, s, k, &in_place);
  EXPECT_EQ(in_place.f, cv.f);
  EXPECT_EQ(in_place.f1, cv.f1);
  EXPECT_EQ(in_place.f2, cv.f2);
  EXPECT_EQ(in_place.kn1, cv.kn1);
  EXPECT_EQ(in_place.exponent, cv.exponent);
  const Complex t = s * Complex(1.0 + 1e-3, 2e-3);
  const detail::CharValue near = detail::EvaluateCharacteristicValue(loop, t, k, cv);
  detail::CharValue moved = cv;
  detail::EvaluateCharacteristicValue(loop, t, k, &moved);
  EXPECT_EQ(moved.d, near.d);
  EXPECT_EQ(moved.kn, near.kn);
  EXPECT_EQ(moved.f, near.f);
  EXPECT_EQ(moved.f1, cv.f1);  // the derivatives are kept
}

TEST(RootLocusEval, SimpleFactorsAgainstTheCoefficients) {
  // (s + 2)(s^2 + 0.4 s + 4)(s^2 + 2 s + 26) / (s (s + 1)(s^2 + 0.2 s + 1)(s^2 + s + 9)), K = 3.
  const TransferFunction g = TransferFunction::FromZpk(
      {-2.0, {-0.2, std::sqrt(3.96)}, {-0.2, -std::sqrt(3.96)}, {-1.0, 5.0}, {-1.0, -5.0}},
      {0.0,
       -1.0,
       {-0.1, std::sqrt(0.99)},
       {-0.1, -std::sqrt(0.99)},
       {-0.5, std::sqrt(8.75)},
       {-0.5, -std::sqrt(8.75)}},
      2.0);
  const detail::LoopData loop = detail::PrepareLoop(g, false, 0.0);
  ASSERT_TRUE(loop.fden.simple);
  ASSERT_TRUE(loop.fnum.simple);
  ASSERT_EQ(loop.fden.pairs.size(), 2u);
  for (Complex s : {Complex(-0.3, 0.7), Complex(1.5, -2.5), Complex(-4.0, 0.0), Complex(0.2, 3.3)})
    ExpectMatches(loop, s, 3.0, 1e-12);
}

TEST(RootLocusEval, RepeatedFactorsAgainstTheCoefficients) {
  // (s + 3)^2 / ((s + 1)^3 (s^2 + 2 s + 5)^2 s), K = 0.7: the general path (multiplicities).
  const Complex p(-1.0, 2.0);
  const TransferFunction g = TransferFunction::FromZpk(
      {-3.0, -3.0}, {-1.0, -1.0, -1.0, p, std::conj(p), p, std::conj(p), 0.0}, 1.0);
  const detail::LoopData loop = detail::PrepareLoop(g, false, 0.0);
  ASSERT_FALSE(loop.fden.simple);
  ASSERT_FALSE(loop.fnum.simple);
  for (Complex s : {Complex(-0.4, 0.9), Complex(2.0, -1.0), Complex(-2.5, 0.3)})
    ExpectMatches(loop, s, 0.7, 1e-11);
}

TEST(RootLocusEval, DiscTestShortcutAgreesWithTheFullTest) {
  // Centres apart along one axis by more than the radii (the shortcut), by less (the modulus
  // decides), and touching diagonally.
  EXPECT_TRUE(detail::DiscsDisjoint({0.0, Complex(3.0, 0.0)}, {1.0, 1.5}));
  EXPECT_FALSE(detail::DiscsDisjoint({0.0, Complex(2.4, 0.0)}, {1.0, 1.5}));
  EXPECT_TRUE(detail::DiscsDisjoint({0.0, Complex(1.8, 1.8)}, {1.0, 1.5}));   // |d| = 2.55
  EXPECT_FALSE(detail::DiscsDisjoint({0.0, Complex(1.7, 1.7)}, {1.0, 1.5}));  // |d| = 2.40
  EXPECT_FALSE(detail::DiscsDisjoint({0.0, Complex(0.0, 2.5)}, {1.0, 1.5}));  // touching
}

}  // namespace
}  // namespace locus
