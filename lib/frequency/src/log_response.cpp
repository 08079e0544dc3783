#include "log_response.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "locus/core/detail/complex_log.hpp"
#include "locus/core/detail/vector_math.hpp"

namespace locus::detail {

namespace {

// c[0] x^(count-1) + ... (c[k] at c + k stride, Horner from c[0]) at x = j y: Polynomial's
// HornerComplex at x = (0, y), the same operations (the products with the zero real part are kept:
// they decide the signs of zeros, and atan2(+-0, x < 0) = +-pi). False when the value is not
// finite (the caller then takes LogEvaluate itself, which redoes it in complex arithmetic).
bool HornerImaginary(const double* c, std::ptrdiff_t stride, std::size_t count, double y,
                     Complex* out) {
  constexpr double xr = 0.0;
  double vr = 0.0, vi = 0.0;
  for (std::size_t k = 0; k < count; ++k) {
    const double ck = c[static_cast<std::ptrdiff_t>(k) * stride];
    const double tr = vr * xr - vi * y + ck;
    vi = vr * y + vi * xr;
    vr = tr;
  }
  *out = Complex(vr, vi);
  return std::isfinite(vr) && std::isfinite(vi);
}

}  // namespace

Complex LogResponseAtJw(const TransferFunction& loop, double w) {
  const Polynomial& num = loop.Num();
  const Polynomial& den = loop.Den();
  const double s2 = w * w;  // std::norm(Complex(0, w))
  // ln s = (ln|s|^2 / 2, atan2(w, 0)) where |s|^2 is a normal double; elsewhere, and for w <= 0,
  // LogEvaluate itself.
  if (num.IsZero() || den.IsZero() || !(w > 0.0) || !(s2 >= std::numeric_limits<double>::min()) ||
      !(s2 <= std::numeric_limits<double>::max())) {
    return loop.LogEvaluate(Complex(0.0, w));
  }
  const std::vector<double>& a = num.Ascending();
  const std::vector<double>& b = den.Ascending();
  Complex n, d;
  int power = 0;
  bool finite = false;
  if (s2 <= 1.0) {
    // Polynomial::Evaluate: Horner from the leading coefficient at s = j w.
    finite = HornerImaginary(a.data() + (a.size() - 1), -1, a.size(), w, &n) &&
             HornerImaginary(b.data() + (b.size() - 1), -1, b.size(), w, &d);
  } else {
    // Polynomial::EvaluateScaled: the reversed polynomial at t = conj(s) / |s|^2 = -j w / w^2.
    const double t = -w / s2;
    finite = HornerImaginary(a.data(), 1, a.size(), t, &n) &&
             HornerImaginary(b.data(), 1, b.size(), t, &d);
    power = num.Degree() - den.Degree();
  }
  if (!finite) return loop.LogEvaluate(Complex(0.0, w));
  Complex log_ratio = SafeLog(SafeQuotient(n, d));
  if (power != 0) {
    log_ratio += static_cast<double>(power) * Complex(0.5 * std::log(s2), 0.5 * std::numbers::pi);
  }
  if (std::abs(log_ratio.imag()) > std::numbers::pi) {
    log_ratio = Complex(log_ratio.real(), detail::Remainder2Pi(log_ratio.imag()));
  }
  return {log_ratio.real() - 0.0, log_ratio.imag() - loop.Delay() * w};
}

}  // namespace locus::detail
