// The quotient and logarithm TransferFunction::LogEvaluate forms ln(N/D) with (internal; not part
// of the public API). The frequency module's ln L(j w) on the imaginary axis
// (lib/frequency/src/log_response.cpp) evaluates N and D by their even and odd parts instead and
// agrees with LogEvaluate to rounding, not bit for bit.
#pragma once

#include <cmath>
#include <complex>
#include <limits>

namespace locus::detail {

/// n / d as (n conj(d)) / |d|^2 where that is safe, else the library's division (which handles
/// the scaling and the special values).
inline std::complex<double> SafeQuotient(std::complex<double> n, std::complex<double> d) {
  const double d2 = std::norm(d);
  if (d2 >= std::numeric_limits<double>::min() && d2 <= std::numeric_limits<double>::max()) {
    const std::complex<double> q = n * std::conj(d) / d2;
    if (std::isfinite(q.real()) && std::isfinite(q.imag())) return q;
  }
  return n / d;
}

/// log z as (ln|z|^2 / 2, atan2) where |z|^2 neither overflows nor underflows, else std::log.
inline std::complex<double> SafeLog(std::complex<double> z) {
  const double z2 = std::norm(z);
  if (z2 >= std::numeric_limits<double>::min() && z2 <= std::numeric_limits<double>::max()) {
    return {0.5 * std::log(z2), std::atan2(z.imag(), z.real())};
  }
  return std::log(z);
}

}  // namespace locus::detail
