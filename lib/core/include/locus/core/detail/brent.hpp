// Brent's methods without derivatives (R. P. Brent, "Algorithms for Minimization without
// Derivatives", Prentice-Hall 1973):
//  - BrentZero (ch. 4, procedure zero): a root of f on a bracket with a sign change, by
//    bisection safeguarding inverse quadratic and secant steps. Converges on any such bracket
//    (to a root, or to a jump of f through 0), superlinearly on smooth functions.
//  - BrentMinimize (ch. 5, procedure localmin): a local minimiser of f on [a, b], by golden
//    section safeguarding parabolic interpolation. Finds the minimum of a unimodal f; otherwise
//    some local minimum (or an end of [a, b]).
#pragma once

#include <cmath>
#include <limits>

namespace locus::detail {

/// What BrentZero or BrentMinimize found.
struct BrentResult {
  double x = 0.0;          ///< the root (BrentZero) or the minimiser (BrentMinimize)
  double fx = 0.0;         ///< f(x)
  int evaluations = 0;     ///< calls of f
  bool converged = false;  ///< the stopping test was met (else x is the last/best point)
};

/// Root of f in [a, b] given fa = f(a), fb = f(b) of opposite signs (or one zero). Stops when
/// the bracket is below 4 eps |x| + xtol, or after max_evaluations (converged = false). When fa
/// and fb are nonzero with the same sign (no bracket) it returns {b, fb, 0, converged = false}
/// without evaluating f.
template <class F>
BrentResult BrentZero(F&& f, double a, double b, double fa, double fb, double xtol,
                      int max_evaluations = 200) {
  BrentResult r;
  if (fa == 0.0) return {a, 0.0, 0, true};
  if (fb == 0.0) return {b, 0.0, 0, true};
  if ((fa > 0.0) == (fb > 0.0)) return {b, fb, 0, false};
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

/// A minimiser x of f on [a, b] (a < b) and fx = f(x), by Brent's localmin (1973, ch. 5): golden
/// section (ratio c = (3 - sqrt 5)/2) safeguarding parabolic interpolation through the three
/// best points x, w, v, with no two evaluations closer than tol1 = rel_tol |x| + abs_tol. It
/// starts at v = w = x = a + c (b - a) and stops when |x - m| <= 2 tol1 - (b - a)/2, m the
/// midpoint of the current interval [a, b] (x is then within 2 tol1 of a minimiser of a
/// unimodal f), or after max_iterations evaluations past the first (converged = false, x the
/// best point found). evaluations counts the calls of f. Brent's advice: rel_tol >= sqrt(eps)
/// (about 1.5e-8), since near a minimum f changes by only O(dx^2) and a smaller tolerance in x
/// is below what rounding in f can resolve; abs_tol > 0 when the minimiser may be 0.
template <class F>
BrentResult BrentMinimize(F&& f, double a, double b, double rel_tol, double abs_tol,
                          int max_iterations = 200) {
  constexpr double kGolden = 0.3819660112501051;  // (3 - sqrt 5)/2
  BrentResult r;
  double v = a + kGolden * (b - a);
  double w = v;
  double x = v;
  double fx = f(x);
  ++r.evaluations;
  double fv = fx;
  double fw = fx;
  double d = 0.0;
  double e = 0.0;
  for (int iter = 0; iter < max_iterations; ++iter) {
    const double m = 0.5 * (a + b);
    const double t1 = rel_tol * std::abs(x) + abs_tol;
    const double t2 = 2.0 * t1;
    if (std::abs(x - m) <= t2 - 0.5 * (b - a)) {
      r.converged = true;
      break;
    }
    double p = 0.0;
    double q = 0.0;
    double rr = 0.0;
    if (std::abs(e) > t1) {  // trial parabola through (x, fx), (w, fw), (v, fv)
      rr = (x - w) * (fx - fv);
      q = (x - v) * (fx - fw);
      p = (x - v) * q - (x - w) * rr;
      q = 2.0 * (q - rr);
      if (q > 0.0) p = -p;
      q = std::abs(q);
      rr = e;
      e = d;
    }
    if (std::abs(p) < std::abs(0.5 * q * rr) && p > q * (a - x) && p < q * (b - x)) {
      // Parabolic step, kept at least t2 inside [a, b].
      d = p / q;
      const double u = x + d;
      if (u - a < t2 || b - u < t2) d = x < m ? t1 : -t1;
    } else {  // golden-section step into the larger part
      e = (x < m ? b : a) - x;
      d = kGolden * e;
    }
    const double u = x + (std::abs(d) >= t1 ? d : (d > 0.0 ? t1 : -t1));
    const double fu = f(u);
    ++r.evaluations;
    if (fu <= fx) {
      (u < x ? b : a) = x;
      v = w;
      fv = fw;
      w = x;
      fw = fx;
      x = u;
      fx = fu;
    } else {
      (u < x ? a : b) = u;
      if (fu <= fw || w == x) {
        v = w;
        fv = fw;
        w = u;
        fw = fu;
      } else if (fu <= fv || v == x || v == w) {
        v = u;
        fv = fu;
      }
    }
  }
  r.x = x;
  r.fx = fx;
  return r;
}

}  // namespace locus::detail
