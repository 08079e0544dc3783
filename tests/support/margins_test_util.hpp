// Helpers for the frequency-response and margin tests: loops from MATLAB-order coefficients,
// and positive real roots of small polynomials by sign scan and long-double bisection (an
// independent way to get closed-form crossover frequencies).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "locus/core/polynomial.hpp"
#include "locus/core/transfer_function.hpp"

namespace locus::testing {

/// N/D exp(-T s) from descending coefficients (MATLAB's order).
inline TransferFunction Tf(const std::vector<double>& num_descending,
                           const std::vector<double>& den_descending, double delay_s = 0.0) {
  return TransferFunction(Polynomial::FromDescending(num_descending),
                          Polynomial::FromDescending(den_descending), delay_s);
}

/// Positive real roots in (lo, hi) of p(x) = sum c[k] x^k (ascending), by a log-spaced sign scan
/// (n points) and bisection in long double to the last bit.
inline std::vector<double> PositiveRoots(const std::vector<long double>& c, double lo, double hi,
                                         int n = 200000) {
  auto p = [&](long double x) {
    long double v = 0.0L;
    for (std::size_t k = c.size(); k-- > 0;) v = v * x + c[k];
    return v;
  };
  std::vector<double> roots;
  long double a = lo;
  long double fa = p(a);
  const long double ratio = std::pow(static_cast<long double>(hi) / lo, 1.0L / n);
  for (int i = 1; i <= n; ++i) {
    const long double b = i == n ? static_cast<long double>(hi) : a * ratio;
    const long double fb = p(b);
    if ((fa < 0) != (fb < 0)) {
      long double x0 = a;
      long double x1 = b;
      long double f0 = fa;
      for (int it = 0; it < 200 && x1 - x0 > 0; ++it) {
        const long double m = 0.5L * (x0 + x1);
        if (m <= x0 || m >= x1) break;
        const long double fm = p(m);
        if ((fm < 0) == (f0 < 0)) {
          x0 = m;
          f0 = fm;
        } else {
          x1 = m;
        }
      }
      roots.push_back(static_cast<double>(0.5L * (x0 + x1)));
    }
    a = b;
    fa = fb;
  }
  return roots;
}

inline void ExpectRel(double actual, double expected, double rel, const char* what = "") {
  EXPECT_NEAR(actual, expected, rel * std::abs(expected)) << what;
}

/// Phase margin (deg) from a phase (deg): wrapped to (-180, 180].
inline double WrapPm(double phase_deg) {
  double pm = std::fmod(phase_deg + 180.0, 360.0);
  if (pm > 180.0) pm -= 360.0;
  if (pm <= -180.0) pm += 360.0;
  return pm;
}

/// MATLAB's delay margin from a phase margin (deg) at w_c.
inline double DelayMargin(double pm_deg, double wc) {
  const double wrapped = pm_deg >= 0.0 ? pm_deg : pm_deg + 360.0;
  return wrapped * std::numbers::pi / 180.0 / wc;
}

}  // namespace locus::testing
