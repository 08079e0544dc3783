#include "locus/core/format.hpp"

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>

namespace locus {

namespace {

// 10^k, exact in double for k <= 22.
constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                             1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

// %.*g of x (finite, nonzero) in fixed notation, for the common case of a message's number:
// 1 <= digits <= 15 and a decimal exponent X (of x rounded to `digits` significant digits) with
// -4 <= X < digits, where %g prints no exponent. x is rounded to the integer m of `digits`
// digits, |x| 10^k to nearest with k = digits - 1 - X (0 <= k <= 18: 10^k exact), from the
// exact product |x| 10^k = p + e (p rounded, e = fma(|x|, 10^k, -p) its exact error; p < 2^53,
// so p - floor(p) is exact). The rounding direction is that of (p - floor(p) - 1/2) + e, decided
// when |p - floor(p) - 1/2| > 2 |e|; an exact or near tie (printf's round-half-even on the exact
// binary value) returns false, as does every case outside the above: the caller then uses
// std::to_chars. Writes into buf (at least 32 chars) and returns the end.
char* FixedG(double x, int digits, char* buf) {
  if (digits < 1 || digits > 15) return nullptr;
  const double ax = std::abs(x);
  if (!(ax >= 1e-5 && ax < 1e15)) return nullptr;
  // A guess of floor(log10 |x|) from the binary exponent b (|x| in [2^b, 2^(b+1)), normal here):
  // floor(b log10 2), one too low at most; checked on m below.
  const int b = static_cast<int>((std::bit_cast<std::uint64_t>(ax) >> 52) & 0x7ff) - 1023;
  int exp10 = static_cast<int>(std::floor(b * 0.30102999566398120));
  std::int64_t m = 0;
  bool settled = false;
  for (int attempt = 0; attempt < 3 && !settled; ++attempt) {
    const int k = digits - 1 - exp10;
    if (k < 0 || k > 18) return nullptr;
    const double p10 = kPow10[k];
    const double p = ax * p10;
    const double e = std::fma(ax, p10, -p);
    const double fl = std::floor(p);
    const double t = (p - fl) - 0.5;
    if (!(std::abs(t) > 2.0 * std::abs(e))) return nullptr;  // a tie or nearly: to_chars
    const double lo = kPow10[digits - 1];
    const double hi = kPow10[digits];
    if (fl >= hi) {  // the guess was one too low: round at the next coarser position
      ++exp10;
      continue;
    }
    m = static_cast<std::int64_t>(fl) + (t > 0.0 ? 1 : 0);
    if (m == static_cast<std::int64_t>(hi)) {  // rounded up to 10^digits: the same value as
      // 10^(digits - 1) at one more decimal exponent
      m /= 10;
      ++exp10;
      settled = true;
    } else if (fl >= lo) {
      settled = true;
    } else {
      --exp10;  // the guess was one too high: round at the next finer position
    }
  }
  if (!settled) return nullptr;
  if (exp10 < -4 || exp10 >= digits) return nullptr;  // %g's exponential notation
  char d[16];
  for (int i = digits - 1; i >= 0; --i) {
    d[i] = static_cast<char>('0' + m % 10);
    m /= 10;
  }
  int last = digits - 1;  // the last digit kept: trailing zeros of the fraction are dropped
  const int int_digits = exp10 >= 0 ? exp10 + 1 : 0;
  while (last >= int_digits && d[last] == '0') --last;
  char* out = buf;
  if (x < 0.0) *out++ = '-';
  if (exp10 >= 0) {
    for (int i = 0; i < int_digits; ++i) *out++ = d[i];
    if (last >= int_digits) {
      *out++ = '.';
      for (int i = int_digits; i <= last; ++i) *out++ = d[i];
    }
  } else {
    *out++ = '0';
    *out++ = '.';
    for (int i = 0; i < -exp10 - 1; ++i) *out++ = '0';
    for (int i = 0; i <= last; ++i) *out++ = d[i];
  }
  return out;
}

}  // namespace

std::string Format(double x, int digits) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  // The fixed-notation case directly (about a third of to_chars' cost); the same characters.
  if (char* end = FixedG(x, digits, buf)) return std::string(buf, end);
  // std::to_chars with a precision is specified to print as printf's %.*g does (C locale), at a
  // fifth of snprintf's cost.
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
