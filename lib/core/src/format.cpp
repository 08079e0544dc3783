#include "locus/core/format.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace locus {

std::string Format(double x, int digits) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  // std::to_chars with a precision is specified to print as printf's %.*g does (C locale), at a
  // fifth of snprintf's cost.
  char buf[64];
  const std::to_chars_result r =
      std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, digits);
  if (r.ec == std::errc()) return std::string(buf, r.ptr);
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);  // more digits than the buffer holds
  return buf;
}

std::string Format(std::complex<double> z, int digits) {
  if (z.imag() == 0.0) return Format(z.real(), digits);
  const std::string sign = z.imag() < 0 ? " - " : " + ";
  return Format(z.real(), digits) + sign + Format(std::abs(z.imag()), digits) + "j";
}

}  // namespace locus
