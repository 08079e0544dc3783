#include "crossover_accuracy.hpp"

#include <cmath>
#include <limits>

#include "locus/frequency/tolerances.hpp"

namespace locus::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kUnitRoundoff = 0.5 * std::numeric_limits<double>::epsilon();

// (3 n + 2) u sum |p_k| w^k / |p(j w)|: the relative error bound of p(j w) as computed.
double RelativeErrorBound(const Polynomial& p, double w) {
  const int n = p.Degree();
  if (n <= 0) return n == 0 ? kUnitRoundoff : 0.0;
  const double value = std::abs(p.Evaluate(Complex(0.0, w)));
  if (!(value > 0.0)) return kInf;
  return (3.0 * n + 2.0) * kUnitRoundoff * (p.AbsSum(w) / value);
}

}  // namespace

double LogResponseErrorBound(const TransferFunction& loop, double w_rad_s) {
  const double en = RelativeErrorBound(loop.Num(), w_rad_s);
  const double ed = RelativeErrorBound(loop.Den(), w_rad_s);
  // |ln(z (1 + d))  - ln z| <= -ln(1 - |d|) for |d| < 1 (both the modulus and the angle).
  const double e = en + ed + en * ed;
  return e < 1.0 ? -std::log1p(-e) : kInf;
}

double CrossoverRelErrorBound(const TransferFunction& loop, double w_rad_s, bool gain) {
  const double e = LogResponseErrorBound(loop, w_rad_s);
  if (!(e < 0.1)) return kInf;
  const Complex s(0.0, w_rad_s);
  const Complex n = loop.Num().Evaluate(s);
  const Complex d = loop.Den().Evaluate(s);
  // d ln L / d ln w = s L'/L = s (N'/N - D'/D - T).
  const Complex slope = s * (loop.Num().Derivative().Evaluate(s) / n -
                             loop.Den().Derivative().Evaluate(s) / d - loop.Delay());
  const double m = std::abs(gain ? slope.real() : slope.imag());
  if (!(m > 0.0) || !std::isfinite(m)) return kInf;
  // A crossing moved by e / m in ln w moves w by a factor exp(e / m) at most.
  return std::expm1(e / m) + tol::kCrossoverRelTol;
}

}  // namespace locus::detail
