// ln L(j w) on the imaginary axis (lib/frequency/src/log_response): the even/odd-part evaluation
// agrees with TransferFunction::LogEvaluate(Complex(0, w)) (complex Horner) within the rounding
// error bound of the evaluation (LogResponseErrorBound, which covers either), over many decades
// of w (both branches, |s| <= 1 and the reversed polynomial above), for loops with and without a
// delay, with a zero and a pole at the origin, right-half-plane roots, a negative gain, N = 0, a
// constant loop and an expanded order-30 denominator; the magnitude and the phase alone
// (JwResponse) are the pair's parts; and an independent long-double evaluation of the factors
// checks the value itself.
#include "log_response.hpp"

#include "crossover_accuracy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <vector>

#include "locus/core/polynomial.hpp"
#include "locus/core/transfer_function.hpp"

namespace {

using locus::Complex;
using locus::Polynomial;
using locus::TransferFunction;

bool SameValue(double x, double y) {
  return x == y || (std::isnan(x) && std::isnan(y));
}

std::vector<double> Frequencies() {
  std::vector<double> w;
  for (int i = -120; i <= 120; ++i) w.push_back(std::pow(10.0, i / 20.0) * (1.0 + 1e-3 * i));
  for (double x : {1.0, std::nextafter(1.0, 0.0), std::nextafter(1.0, 2.0), 0.5, 2.0, 1e-150, 1e150,
                   1e200, 1e-200, 0.0, -1.0})
    w.push_back(x);
  return w;
}

std::vector<Complex> Pairs(int count, double w0, double ratio, double zeta) {
  std::vector<Complex> p;
  for (int i = 0; i < count; ++i) {
    const double w = w0 * std::pow(ratio, i);
    const Complex r(-zeta * w, w * std::sqrt(1.0 - zeta * zeta));
    p.push_back(r);
    p.push_back(std::conj(r));
  }
  return p;
}

std::vector<TransferFunction> Loops() {
  std::vector<TransferFunction> loops;
  loops.push_back(TransferFunction::FromZpk({}, {0.0, -1.0, -2.0}, 1.0));
  loops.push_back(
      TransferFunction::FromZpk({-5.0}, {0.0, -0.43, {-9.4, 32.8}, {-9.4, -32.8}}, 120.0, 0.5));
  loops.push_back(TransferFunction::FromZpk({1.0, 0.0}, {{2.0, 3.0}, {2.0, -3.0}, -7.0}, -3.0));
  loops.push_back(TransferFunction::FromZpk({-1.0, -2.0, -3.0}, {-0.1, -10.0}, 0.25, 0.01));
  std::vector<Complex> poles = Pairs(14, 0.5, std::pow(1000.0, 1.0 / 13.0), 0.05);
  poles.push_back(0.0);
  poles.push_back(-20.0);
  const TransferFunction order30 = TransferFunction::FromZpk({}, poles, 1e40);
  loops.push_back(order30);
  // The same loop from its expanded coefficients only (no factors).
  loops.push_back(TransferFunction(Polynomial::FromAscending(order30.Num().Ascending()),
                                   Polynomial::FromAscending(order30.Den().Ascending())));
  loops.push_back(TransferFunction(Polynomial::Constant(-2.0), Polynomial::Constant(4.0), 1.5));
  loops.push_back(TransferFunction(Polynomial(), Polynomial::FromAscending({1.0, 1.0})));
  return loops;
}

TEST(LogResponseAtJw, AgreesWithLogEvaluateWithinTheRoundingBound) {
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  int compared = 0;
  for (const TransferFunction& g : Loops()) {
    for (double w : Frequencies()) {
      const Complex fast = locus::detail::LogResponseAtJw(g, w);
      const Complex ref = g.LogEvaluate(Complex(0.0, w));
      const locus::detail::JwResponse parts(g, w);
      EXPECT_TRUE(SameValue(parts.LogMagnitude(), fast.real())) << w;
      EXPECT_TRUE(SameValue(parts.Phase(), fast.imag())) << w;
      if (!(w > 0.0) || !std::isfinite(ref.real())) {
        // w <= 0, N = 0, a zero or pole on the axis at w: LogEvaluate's own value.
        EXPECT_TRUE(SameValue(fast.real(), ref.real())) << w;
        EXPECT_TRUE(SameValue(fast.imag(), ref.imag())) << w;
        continue;
      }
      // Each value is within e(w) of the exact ln L of the stored coefficients (up to a few
      // roundings of the quotient, the logarithm and the delay's phase).
      const double e = locus::detail::LogResponseErrorBound(g, w);
      if (!std::isfinite(e)) continue;
      const double tol_re = 2.0 * e + 8.0 * kEps * (1.0 + std::abs(ref.real()));
      const double tol_im = 2.0 * e + 8.0 * kEps * (4.0 + g.Delay() * w);
      EXPECT_LE(std::abs(fast.real() - ref.real()), tol_re) << "w = " << w;
      const double dphase = std::remainder(fast.imag() - ref.imag(), 2.0 * std::numbers::pi);
      EXPECT_LE(std::abs(dphase), tol_im) << "w = " << w;
      // The principal value, as LogEvaluate's: in [-pi, pi] before the delay's part (up to the
      // rounding of w T and of the subtraction).
      EXPECT_LE(std::abs(fast.imag() + g.Delay() * w),
                std::numbers::pi + 4.0 * kEps * (std::numbers::pi + g.Delay() * w))
          << w;
      ++compared;
    }
  }
  EXPECT_GT(compared, 1500);
}

TEST(LogResponseAtJw, MatchesTheFactorsInLongDouble) {
  // ln L = ln k + sum ln(jw - z) - sum ln(jw - p) - jwT from the factors, in long double; the
  // phase compared modulo 2 pi.
  using LComplex = std::complex<long double>;
  for (const TransferFunction& g : Loops()) {
    if (g.Num().IsZero() || g.Den().Degree() > 10) continue;  // expanded high orders lose digits
    for (double w : {1e-3, 0.07, 0.9, 1.0, 3.3, 41.0, 800.0}) {
      const LComplex s(0.0L, w);
      LComplex v = std::log(LComplex(g.ZpkGain(), 0.0L));
      for (const Complex& z : g.Zeros()) v += std::log(s - LComplex(z.real(), z.imag()));
      for (const Complex& p : g.Poles()) v -= std::log(s - LComplex(p.real(), p.imag()));
      const Complex fast = locus::detail::LogResponseAtJw(g, w);
      EXPECT_NEAR(fast.real(), static_cast<double>(v.real()), 1e-13 * (1.0 + std::abs(fast.real())))
          << w;
      const double phase = static_cast<double>(v.imag()) - g.Delay() * w;
      const double diff = std::remainder(fast.imag() - phase, 2.0 * std::numbers::pi);
      EXPECT_NEAR(diff, 0.0, 1e-12) << w;
    }
  }
}

}  // namespace
