#include "crossover_accuracy.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include "locus/core/detail/vector_math.hpp"
#include "locus/frequency/tolerances.hpp"

namespace locus::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kUnitRoundoff = 0.5 * std::numeric_limits<double>::epsilon();

// p(j w), p'(j w) and sum |p_k| w^k in one Horner pass over the ascending coefficients (no
// derivative polynomial allocated, no library complex division: this runs for every crossover).
struct AtJw {
  Complex value, derivative;
  double abs_sum = 0.0;
};

AtJw EvaluateAtJw(const Polynomial& p, double w) {
  const std::vector<double>& a = p.Ascending();
  double vr = 0.0, vi = 0.0, dr = 0.0, di = 0.0, abs_sum = 0.0;
  for (std::size_t k = a.size(); k-- > 0;) {
    // d = d s + v, v = v s + a_k with s = j w: (x + j y) j w = -y w + j x w.
    const double ndr = -di * w + vr, ndi = dr * w + vi;
    dr = ndr;
    di = ndi;
    const double nvr = -vi * w + a[k], nvi = vr * w;
    vr = nvr;
    vi = nvi;
    abs_sum = abs_sum * w + std::abs(a[k]);
  }
  return {Complex(vr, vi), Complex(dr, di), abs_sum};
}

// (3 n + 2) u sum |p_k| w^k / |p(j w)|: the relative error bound of p(j w) as computed.
double RelativeErrorBound(const Polynomial& p, const AtJw& at) {
  const int n = p.Degree();
  if (n <= 0) return n == 0 ? kUnitRoundoff : 0.0;
  const double value = Abs(at.value);  // sqrt of the squares where they are safe, else hypot
  if (!(value > 0.0)) return kInf;
  return (3.0 * n + 2.0) * kUnitRoundoff * (at.abs_sum / value);
}

double LogErrorBound(const Polynomial& num, const AtJw& n, const Polynomial& den, const AtJw& d) {
  const double en = RelativeErrorBound(num, n);
  const double ed = RelativeErrorBound(den, d);
  // |ln(z (1 + d))  - ln z| <= -ln(1 - |d|) for |d| < 1 (both the modulus and the angle).
  const double e = en + ed + en * ed;
  return e < 1.0 ? -std::log1p(-e) : kInf;
}

// p'/p by one real division (a non-finite result where |p|^2 overflows: the caller's bound is
// then infinite, the conservative answer).
Complex LogDerivative(const AtJw& at) {
  const double n2 = at.value.real() * at.value.real() + at.value.imag() * at.value.imag();
  const Complex c = at.derivative * std::conj(at.value);
  return {c.real() / n2, c.imag() / n2};
}

}  // namespace

double LogResponseErrorBound(const TransferFunction& loop, double w_rad_s) {
  return LogErrorBound(loop.Num(), EvaluateAtJw(loop.Num(), w_rad_s), loop.Den(),
                       EvaluateAtJw(loop.Den(), w_rad_s));
}

double CrossoverRelErrorBound(const TransferFunction& loop, double w_rad_s, bool gain) {
  const AtJw n = EvaluateAtJw(loop.Num(), w_rad_s);
  const AtJw d = EvaluateAtJw(loop.Den(), w_rad_s);
  const double e = LogErrorBound(loop.Num(), n, loop.Den(), d);
  if (!(e < 0.1)) return kInf;
  // d ln L / d ln w = s L'/L = s (N'/N - D'/D - T), s = j w.
  const Complex r = LogDerivative(n) - LogDerivative(d) - loop.Delay();
  const double m = std::abs(gain ? -w_rad_s * r.imag() : w_rad_s * r.real());
  if (!(m > 0.0) || !std::isfinite(m)) return kInf;
  // A crossing moved by e / m in ln w moves w by a factor exp(e / m) at most.
  return std::expm1(e / m) + tol::kCrossoverRelTol;
}

}  // namespace locus::detail
