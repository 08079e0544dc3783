// A start for polishing a branch's point between two nodes that is closer to the branch than
// the interpolant Interpolate gives (the cubic Hermite interpolant of s in t, or the law
// predicted from the first node alone): the corrector then stops after one step far more often.
#include <algorithm>
#include <cmath>

#include "root_locus_tracer.hpp"

namespace locus::detail::trace {

namespace {

// The quintic Hermite interpolant on [0, 1] at tau of values p, first derivatives d (times the
// interval's length) and second derivatives c (times its square) at both ends.
Complex Quintic(double tau, Complex p0, Complex d0, Complex c0, Complex p1, Complex d1,
                Complex c1) {
  const double t2 = tau * tau, t3 = t2 * tau, t4 = t3 * tau, t5 = t4 * tau;
  const double h0 = 1.0 - 10.0 * t3 + 15.0 * t4 - 6.0 * t5;
  const double h1 = tau - 6.0 * t3 + 8.0 * t4 - 3.0 * t5;
  const double h2 = 0.5 * t2 - 1.5 * t3 + 1.5 * t4 - 0.5 * t5;
  const double h3 = 0.5 * t3 - t4 + 0.5 * t5;
  const double h4 = -4.0 * t3 + 7.0 * t4 - 3.0 * t5;
  const double h5 = 10.0 * t3 - 15.0 * t4 + 6.0 * t5;
  return h0 * p0 + h1 * d0 + h2 * c0 + h3 * c1 + h4 * d1 + h5 * p1;
}

// x^e as Law::Predict forms it.
double LawPower(double x, double e) {
  return e == 1.0 ? x : (e == 0.5 ? std::sqrt(x) : std::pow(x, e));
}

}  // namespace

Complex Tracer::Refine(const Interpolant& ip, double t, double mag) const {
  if (ip.exact || !ip.n0 || !ip.n1) return ip.s;
  const Node& n0 = *ip.n0;
  const Node& n1 = *ip.n1;
  Complex s = ip.s;
  if (!n1.law) {
    // The nodes carry s, ds/dt and d2s/dt2: the quintic Hermite interpolant in t (error of
    // order h^6 where the cubic's is h^4).
    const double h = n1.t - n0.t;
    if (!(h > 0.0)) return ip.s;
    s = Quintic((t - n0.t) / h, n0.s, h * n0.v, h * h * n0.a, n1.s, h * n1.v, h * h * n1.a);
  } else {
    // Along a law s = c + (s0 - c) u, u = ((K - Kp) / (K0 - Kp))^e, the branch is
    // c + u g with g smooth in x = u where c is a finite special point (a pole, zero or
    // breakaway point: s - c is a power series in u without constant term) and in x = 1 / u
    // where c is the centroid of asymptotes or K* (s - c a Laurent series whose highest power
    // is u^1): g's quintic Hermite interpolant in x from the nodes' s, v and a. With
    // gamma = dln u/dt = e K / (K - Kp) and gamma' = -e K Kp / (K - Kp)^2:
    //   g' = (v - (s - c) gamma) / u, g'' = (a - 2 v gamma + (s - c)(gamma^2 - gamma')) / u,
    //   x' = k gamma x, x'' = k x (gamma' + k gamma^2) (k = 1 for x = u, -1 for x = 1 / u),
    //   dg/dx = g' / x', d2g/dx2 = (g'' - dg/dx x'') / x'^2.
    const Law& law = *n1.law;
    const double kp = law.pivot, e = law.exponent;
    const double k0 = n0.gain, k1 = n1.gain, k = Gain(mag);
    const double u1 = LawPower((k1 - kp) / (k0 - kp), e);
    // Interpolate's factor where it formed it (the same expression).
    const double u = std::isnan(ip.law_u) ? LawPower((k - kp) / (k0 - kp), e) : ip.law_u;
    const int q = loop_.n - loop_.m;
    const bool laurent = (kp != 0.0 && e < 0.0) ||
                         (kp == 0.0 && e > 0.0 && asym_.centroid && law.centre.imag() == 0.0 &&
                          law.centre.real() == *asym_.centroid && std::abs(e * q - 1.0) < 1e-12);
    const double sign = laurent ? -1.0 : 1.0;
    const Complex c = law.centre;
    auto ends = [&](const Node& n, double kn, double un, Complex* g, Complex* g1, Complex* g2,
                    double* x) {
      const double gamma = e * kn / (kn - kp);
      const double gamma1 = -e * kn * kp / ((kn - kp) * (kn - kp));
      const Complex d = n.s - c;
      *g = d / un;
      const Complex gt = (n.v - d * gamma) / un;
      const Complex gtt = (n.a - 2.0 * n.v * gamma + d * (gamma * gamma - gamma1)) / un;
      *x = laurent ? 1.0 / un : un;
      const double xt = sign * gamma * *x;
      const double xtt = sign * *x * (gamma1 + sign * gamma * gamma);
      *g1 = gt / xt;
      *g2 = (gtt - *g1 * xtt) / (xt * xt);
    };
    Complex g0, g01, g02, g1, g11, g12;
    double x0 = 0.0, x1 = 0.0;
    ends(n0, k0, 1.0, &g0, &g01, &g02, &x0);
    ends(n1, k1, u1, &g1, &g11, &g12, &x1);
    const double hx = x1 - x0;
    const double x = laurent ? 1.0 / u : u;
    if (!(std::abs(hx) > 0.0)) return ip.s;
    s = c + u * Quintic((x - x0) / hx, g0, hx * g01, hx * hx * g02, g1, hx * g11, hx * hx * g12);
  }
  // A guard: the interpolant is within the chord tolerance of the branch (a law's within its
  // predictor-corrector tolerance), so a start that far from it is not taken.
  if (!std::isfinite(s.real()) || !std::isfinite(s.imag()) ||
      !(Modulus(s - ip.s) <= 0.25 * Modulus(n1.s - n0.s)))
    return ip.s;
  return s;
}

}  // namespace locus::detail::trace
