// TransferFunction: interconnections against loops derived by hand, evaluation with exact
// delays against closed forms, properness, cancellation.
#include "locus/core/transfer_function.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "locus/core/error.hpp"

namespace locus {
namespace {

Polynomial Asc(std::vector<double> a) {
  return Polynomial::FromAscending(std::move(a));
}

void ExpectCoefficients(const Polynomial& p, const std::vector<double>& descending, double tol) {
  ASSERT_EQ(p.Degree() + 1, static_cast<int>(descending.size())) << p.ToString();
  const auto got = p.Descending();
  for (std::size_t i = 0; i < descending.size(); ++i) {
    EXPECT_NEAR(got[i], descending[i], tol * std::max(1.0, std::abs(descending[i])))
        << "power " << descending.size() - 1 - i;
  }
}

TEST(TransferFunction, PaperRow6InnerLoopByHand) {
  // Table 1 row 6: omega_n = 10, zeta_n = 0.707, K1 = 1, T1 = 0.2, k = 1 so Ym = K2 = 10.
  // Ypn = 100 / (s^2 + 14.14 s + 100), Yf = s / (s + 5), Yf Ym = 10 s / (s + 5).
  // Ypn / (1 + Ypn Yf Ym) = 100 (s + 5) / ((s^2 + 14.14 s + 100)(s + 5) + 1000 s)
  //                       = 100 (s + 5) / (s^3 + 19.14 s^2 + 1170.7 s + 500).
  const TransferFunction ypn(Asc({100.0}), Asc({100.0, 2 * 0.707 * 10.0, 1.0}));
  const TransferFunction yf(Asc({0.0, 1.0}), Asc({1.0 / 0.2, 1.0}));
  const TransferFunction ym = TransferFunction::Gain(10.0);
  const TransferFunction inner = Feedback(ypn, yf * ym);
  const double lead = inner.Den().Leading();
  ExpectCoefficients((1.0 / lead) * inner.Den(), {1.0, 19.14, 1170.7, 500.0}, 1e-14);
  ExpectCoefficients((1.0 / lead) * inner.Num(), {100.0, 500.0}, 1e-14);
}

TEST(TransferFunction, ImproperElementInsideProperLoop) {
  // k = 0 internal model Ym = K2 (s + 1/T2) is improper; in the feedback path the loop is proper:
  // Ypn / (1 + Ypn Yf Ym) with Yf = K1 s/(s + 1/T1), K1 = 1, K2 = 2, T1 = T2 = 5 (row 1):
  // Yf Ym = 2 s (s + 0.2) / (s + 0.2) -> den = (s^2 + 14.14 s + 100)(s + 0.2) + 200 s (s + 0.2).
  const TransferFunction ypn(Asc({100.0}), Asc({100.0, 14.14, 1.0}));
  const TransferFunction yf(Asc({0.0, 1.0}), Asc({0.2, 1.0}));
  const TransferFunction ym(2.0 * Asc({0.2, 1.0}), Asc({1.0}));
  EXPECT_FALSE(ym.IsProper());
  EXPECT_THROW(ym.RequireProper("Ym"), InputError);
  const TransferFunction inner = Feedback(ypn, yf * ym);
  EXPECT_TRUE(inner.IsStrictlyProper());
  // (s^2 + 14.14 s + 100)(s + 0.2) + 200 s^2 + 40 s = s^3 + 214.34 s^2 + 142.828 s + 20
  ExpectCoefficients(inner.Den(), {1.0, 214.34, 142.828, 20.0}, 1e-14);
  ExpectCoefficients(inner.Num(), {100.0, 20.0}, 1e-14);
}

TEST(TransferFunction, SeriesParallelFeedbackSigns) {
  const TransferFunction g(Asc({1.0}), Asc({0.0, 1.0}));  // 1/s
  const TransferFunction h(Asc({2.0}), Asc({1.0, 1.0}));  // 2/(s+1)
  const TransferFunction series = g * h;                  // 2 / (s^2 + s)
  ExpectCoefficients(series.Den(), {1.0, 1.0, 0.0}, 0.0);
  const TransferFunction par = g + h;  // (3 s + 1) / (s^2 + s)
  ExpectCoefficients(par.Num(), {3.0, 1.0}, 0.0);
  const TransferFunction neg = Feedback(g, h);  // (s+1)/(s^2 + s + 2)
  ExpectCoefficients(neg.Den(), {1.0, 1.0, 2.0}, 0.0);
  const TransferFunction pos = Feedback(g, h, +1);  // (s+1)/(s^2 + s - 2)
  ExpectCoefficients(pos.Den(), {1.0, 1.0, -2.0}, 0.0);
  const TransferFunction inv = Inverse(h);  // (s+1)/2
  ExpectCoefficients(inv.Num(), {1.0, 1.0}, 0.0);
  EXPECT_THROW(Feedback(g, h, 0), InputError);
}

TEST(TransferFunction, DelaysFollowTheAlgebra) {
  const TransferFunction a(Asc({1.0}), Asc({1.0, 1.0}), 0.2);
  const TransferFunction b(Asc({1.0}), Asc({2.0, 1.0}), 0.3);
  EXPECT_DOUBLE_EQ((a * b).Delay(), 0.5);
  EXPECT_THROW(a + b, InputError);
  EXPECT_NO_THROW(a + a.WithDelay(0.2));
  EXPECT_THROW(Feedback(a, b), InputError);
  EXPECT_THROW(Inverse(a), InputError);
  EXPECT_THROW(TransferFunction(Asc({1.0}), Asc({1.0}), -0.1), InputError);
  EXPECT_THROW(TransferFunction(Asc({1.0}), Asc({1.0}), NAN), InputError);
  EXPECT_THROW(TransferFunction(Asc({1.0}), Polynomial()), InputError);
}

TEST(TransferFunction, FrequencyResponseWithExactDelay) {
  // K e^{-sT}/s at omega: magnitude K/omega, phase -90 deg - omega T.
  const double k = 0.77, t = 0.5;
  const TransferFunction g(Asc({k}), Asc({0.0, 1.0}), t);
  for (double w : {1e-3, 0.1, 0.8, 3.0, 100.0}) {
    const Complex v = g.FrequencyResponse(w);
    EXPECT_NEAR(std::abs(v), k / w, 1e-15 * k / w);
    const Complex expected = k / Complex(0.0, w) * std::exp(Complex(0.0, -w * t));
    EXPECT_LT(std::abs(v - expected) / std::abs(expected), 1e-14);
  }
}

TEST(TransferFunction, HighOrderEvaluationAtHighFrequency) {
  // 1 / (s + 1)^40 at 1e6 rad/s: |G| = (1 + 1e12)^-20 ~ 1e-240 while D(j 1e6) ~ 1e240 in
  // plain Horner; closed form for magnitude and phase.
  const TransferFunction g(Asc({1.0}), Asc({1.0, 1.0}).Pow(40));
  const Complex v = g.FrequencyResponse(1e6);
  EXPECT_NEAR(std::log10(std::abs(v)), -20.0 * std::log10(1.0 + 1e12), 1e-12);
  EXPECT_NEAR(std::remainder(std::arg(v) + 40.0 * std::atan(1e6), 2 * std::numbers::pi), 0.0, 1e-9);
  // At order 80 |G| = 1e-480 is below the double range; the logarithm is still exact.
  const TransferFunction g80(Asc({1.0}), Asc({1.0, 1.0}).Pow(80));
  const Complex lv = g80.LogEvaluate(Complex(0.0, 1e6));
  EXPECT_NEAR(lv.real() / std::log(10.0), -40.0 * std::log10(1.0 + 1e12), 1e-10);
  EXPECT_NEAR(std::remainder(lv.imag() + 80.0 * std::atan(1e6), 2 * std::numbers::pi), 0.0, 1e-9);
  // With a delay the imaginary part carries -omega T unwrapped.
  const Complex ld = g.WithDelay(0.5).LogEvaluate(Complex(0.0, 10.0));
  EXPECT_NEAR(ld.imag(), std::remainder(-40.0 * std::atan(10.0), 2 * std::numbers::pi) - 5.0,
              1e-12);
}

TEST(TransferFunction, ZpkViewAndGains) {
  const TransferFunction g =
      TransferFunction::FromZpk({-2.0}, {Complex(-1, 1), Complex(-1, -1), 0.0}, 3.0, 0.1);
  EXPECT_DOUBLE_EQ(g.ZpkGain(), 3.0);
  EXPECT_EQ(g.RelativeDegree(), 2);
  EXPECT_TRUE(std::isinf(g.DcGain()));
  const Zpk z = g.ToZpk();
  EXPECT_TRUE(z.converged);
  ASSERT_EQ(z.poles.size(), 3u);
  ASSERT_EQ(z.zeros.size(), 1u);
  EXPECT_NEAR(z.zeros[0].real(), -2.0, 1e-15);
  EXPECT_DOUBLE_EQ(z.delay_s, 0.1);
  const TransferFunction h(Asc({6.0, 3.0}), Asc({2.0, 1.0, 1.0}));
  EXPECT_DOUBLE_EQ(h.DcGain(), 3.0);
}

TEST(TransferFunction, MinimalCancelsCommonPairs) {
  // (s + 1)(s^2 + 2 s + 5) / ((s + 1 + 1e-10)(s^2 + 2s + 5)(s + 3)) -> 1 / (s + 3)
  const TransferFunction g =
      TransferFunction::FromZpk({-1.0, Complex(-1, 2), Complex(-1, -2)},
                                {-1.0 - 1e-10, Complex(-1, 2), Complex(-1, -2), -3.0}, 2.0);
  std::vector<Complex> cancelled;
  const TransferFunction m = g.Minimal(0.0, &cancelled);
  EXPECT_EQ(cancelled.size(), 3u);
  EXPECT_EQ(m.Num().Degree(), 0);
  ASSERT_EQ(m.Den().Degree(), 1);
  EXPECT_NEAR(m.Den()[0] / m.Den()[1], 3.0, 1e-8);
  EXPECT_NEAR(m.ZpkGain(), 2.0, 1e-12);
  // Nothing to cancel: unchanged.
  const TransferFunction h(Asc({1.0}), Asc({1.0, 1.0}));
  EXPECT_EQ(h.Minimal().Den(), h.Den());
}

}  // namespace
}  // namespace locus
