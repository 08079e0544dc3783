// Option parsing shared by `locus margins` and `locus bode`: --range WMIN:WMAX, --delay
// exact|pade:N, --points N. Every bad value throws InputError naming the option (exit 2).
#pragma once

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>
#include <utility>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/core/limits.hpp"
#include "locus/delay/tolerances.hpp"

namespace locus::cli {

/// A whole-string floating-point number, or InputError naming `option`.
inline double ParseNumber(const std::string& text, const std::string& option,
                          const std::string& whole) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (text.empty() || end != begin + text.size()) {
    throw InputError({.input = option, .text = whole}, "'" + text + "' is not a number");
  }
  if (errno == ERANGE) {
    throw InputError({.input = option, .text = whole},
                     "'" + text + "' is outside the normal range of double precision");
  }
  return v;
}

/// "WMIN:WMAX", both finite, positive, WMIN < WMAX (rad/s).
inline std::pair<double, double> ParseRange(const std::string& text) {
  const std::string option = "--range";
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos || text.find(':', colon + 1) != std::string::npos) {
    throw InputError({.input = option, .text = text}, "expected WMIN:WMAX in rad/s, e.g. 0.01:100");
  }
  const double lo = ParseNumber(text.substr(0, colon), option, text);
  const double hi = ParseNumber(text.substr(colon + 1), option, text);
  if (!std::isfinite(lo) || !std::isfinite(hi) || lo <= 0.0 || hi <= 0.0) {
    throw InputError({.input = option, .text = text},
                     "both ends must be finite frequencies > 0 rad/s");
  }
  if (!(lo < hi)) {
    throw InputError({.input = option, .text = text}, "WMIN must be below WMAX");
  }
  if (!limits::FrequencyInLimits(lo) || !limits::FrequencyInLimits(hi)) {
    throw InputError({.input = option, .text = text},
                     "both ends must be from " + locus::Format(limits::kMinFrequency_rad_s) +
                         " to " + locus::Format(limits::kMaxFrequency_rad_s) +
                         " rad/s, the limits of frequencies");
  }
  return {lo, hi};
}

/// "exact" -> 0, "pade:N" -> N (1 <= N <= tol::kPadeMaxOrder).
inline int ParseDelayModel(const std::string& text) {
  const std::string option = "--delay";
  if (text == "exact") return 0;
  const std::string max = std::to_string(tol::kPadeMaxOrder);
  if (text.rfind("pade:", 0) == 0) {
    const std::string n = text.substr(5);
    const bool digits =
        !n.empty() && n.size() <= 3 && n.find_first_not_of("0123456789") == std::string::npos;
    const int order = digits ? std::stoi(n) : -1;
    if (order >= 1 && order <= tol::kPadeMaxOrder) return order;
    throw InputError({.input = option, .text = text},
                     "the Pade order must be an integer from 1 to " + max);
  }
  throw InputError({.input = option, .text = text},
                   "expected 'exact' or 'pade:N' (1 <= N <= " + max + ")");
}

/// A whole-string integer in [lo, hi].
inline int ParseCount(const std::string& text, const std::string& option, int lo, int hi) {
  const bool digits = !text.empty() && text.size() <= 9 &&
                      text.find_first_not_of("0123456789") == std::string::npos;
  const long v = digits ? std::stol(text) : -1;
  if (v < lo || v > hi) {
    throw InputError(
        {.input = option, .text = text},
        "expected an integer from " + std::to_string(lo) + " to " + std::to_string(hi));
  }
  return static_cast<int>(v);
}

}  // namespace locus::cli
