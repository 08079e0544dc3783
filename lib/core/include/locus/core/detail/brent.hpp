// Brent's method (R. P. Brent, "Algorithms for Minimization without Derivatives", 1973, ch. 4,
// procedure zero): bisection safeguarding inverse quadratic and secant steps. Converges on any
// bracket with a sign change; superlinear on smooth functions.
#pragma once

#include <cmath>
#include <limits>

namespace locus::detail {

struct BrentResult {
  double x = 0.0;
  double fx = 0.0;
  int evaluations = 0;
  bool converged = false;
};

/// Root of f in [a, b] given fa = f(a), fb = f(b) of opposite signs (or one zero). Stops when
/// the bracket is below 2 eps |x| + xtol, or after max_evaluations (converged = false).
template <class F>
BrentResult BrentZero(F&& f, double a, double b, double fa, double fb, double xtol,
                      int max_evaluations = 200) {
  BrentResult r;
  if (fa == 0.0) return {a, 0.0, 0, true};
  if (fb == 0.0) return {b, 0.0, 0, true};
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  double c = a;
  double fc = fa;
  double d = b - a;
  double e = d;
  for (;;) {
    if ((fb > 0.0) == (fc > 0.0)) {
      c = a;
      fc = fa;
      d = b - a;
      e = d;
    }
    if (std::abs(fc) < std::abs(fb)) {
      a = b;
      b = c;
      c = a;
      fa = fb;
      fb = fc;
      fc = fa;
    }
    const double tol = 2.0 * kEps * std::abs(b) + 0.5 * xtol;
    const double m = 0.5 * (c - b);
    if (std::abs(m) <= tol || fb == 0.0) {
      r.x = b;
      r.fx = fb;
      r.converged = true;
      return r;
    }
    if (r.evaluations >= max_evaluations) {
      r.x = b;
      r.fx = fb;
      return r;
    }
    if (std::abs(e) < tol || std::abs(fa) <= std::abs(fb)) {
      d = m;
      e = m;
    } else {
      double s = fb / fa;
      double p;
      double q;
      if (a == c) {
        p = 2.0 * m * s;
        q = 1.0 - s;
      } else {
        const double qq = fa / fc;
        const double rr = fb / fc;
        p = s * (2.0 * m * qq * (qq - rr) - (b - a) * (rr - 1.0));
        q = (qq - 1.0) * (rr - 1.0) * (s - 1.0);
      }
      if (p > 0.0) {
        q = -q;
      } else {
        p = -p;
      }
      s = e;
      e = d;
      if (2.0 * p < 3.0 * m * q - std::abs(tol * q) && p < std::abs(0.5 * s * q)) {
        d = p / q;
      } else {
        d = m;
        e = m;
      }
    }
    a = b;
    fa = fb;
    b += std::abs(d) > tol ? d : (m > 0.0 ? tol : -tol);
    fb = f(b);
    ++r.evaluations;
  }
}

}  // namespace locus::detail
