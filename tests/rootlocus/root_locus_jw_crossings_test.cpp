// The j omega crossings of delay-free loops (RationalRayCrossings on the axis: the odd part Q of
// Im(D conj N) in u = w^2) against an independent search: on random loops every sign change of
// Im(D(jw) conj N(jw)) that a fine grid in w brackets, refined by bisection, where -D/N is a
// positive real gain, is reported at that frequency and gain; and every crossing reported is a
// closed-loop pole on the axis (D + K N vanishes there to rounding).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include "locus/rootlocus/root_locus.hpp"

namespace locus {
namespace {

// Im(D(jw) conj N(jw)) / w: Q(w^2), without the root at w = 0.
double ImDconjN(const TransferFunction& g, double w) {
  const Complex s(0.0, w);
  return (g.Den().Evaluate(s) * std::conj(g.Num().Evaluate(s))).imag() / w;
}

// Real monic polynomial with `count` roots in the left half plane (complex pairs and reals),
// moduli spread over two decades.
Polynomial RandomStable(std::mt19937* rng, int count) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Complex> roots;
  while (static_cast<int>(roots.size()) < count) {
    const double r = std::pow(10.0, -1.0 + 2.0 * u(*rng));
    if (count - static_cast<int>(roots.size()) >= 2 && u(*rng) < 0.6) {
      const double zeta = 0.05 + 0.9 * u(*rng);
      const Complex p(-zeta * r, r * std::sqrt(1.0 - zeta * zeta));
      roots.push_back(p);
      roots.push_back(std::conj(p));
    } else {
      roots.push_back(Complex(-r, 0.0));
    }
  }
  return Polynomial::FromRoots(roots);
}

TEST(RootLocusJwCrossings, EveryGridBracketedCrossingIsReported) {
  std::mt19937 rng(20261221);
  int checked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 2 + trial % 9;    // 2 .. 10 poles
    const int m = (trial / 9) % n;  // 0 .. n-1 zeros
    const TransferFunction g(RandomStable(&rng, m), RandomStable(&rng, n));
    const std::vector<JwCrossing> got = JwCrossings(g);
    // Every reported crossing: D + K N = 0 at jw to rounding.
    for (const JwCrossing& c : got) {
      const Complex s(0.0, c.omega_rad_s);
      const Complex d = g.Den().Evaluate(s), kn = c.gain * g.Num().Evaluate(s);
      EXPECT_LE(std::abs(d + kn), 1e-9 * (std::abs(d) + std::abs(kn))) << trial;
      EXPECT_GT(c.gain, 0.0) << trial;
    }
    // The grid: w from 1e-3 to 1e3, 4000 points per decade (roots of Q closer than that are
    // not bracketed and not checked).
    const int points = 24000;
    double w0 = 1e-3, f0 = ImDconjN(g, w0);
    for (int i = 1; i <= points; ++i) {
      const double w1 = 1e-3 * std::pow(10.0, 6.0 * i / points);
      const double f1 = ImDconjN(g, w1);
      if ((f0 < 0.0 && f1 > 0.0) || (f0 > 0.0 && f1 < 0.0)) {
        double a = w0, b = w1, fa = f0;
        for (int it = 0; it < 200 && b - a > 1e-15 * b; ++it) {
          const double c = 0.5 * (a + b), fc = ImDconjN(g, c);
          if ((fc < 0.0) == (fa < 0.0)) {
            a = c;
            fa = fc;
          } else {
            b = c;
          }
        }
        const double w = 0.5 * (a + b);
        const Complex s(0.0, w);
        const Complex k = -g.Den().Evaluate(s) / g.Num().Evaluate(s);
        if (k.real() > 0.0 && std::abs(k.imag()) <= 1e-6 * std::abs(k)) {
          ++checked;
          const auto hit = std::find_if(got.begin(), got.end(), [&](const JwCrossing& c) {
            return std::abs(c.omega_rad_s - w) <= 1e-8 * w &&
                   std::abs(c.gain - k.real()) <= 1e-6 * k.real();
          });
          EXPECT_NE(hit, got.end()) << "trial " << trial << ": crossing at w = " << w
                                    << ", K = " << k.real() << " not reported";
        }
      }
      w0 = w1;
      f0 = f1;
    }
  }
  EXPECT_GT(checked, 20);  // the corpus does cross the axis
}

TEST(RootLocusJwCrossings, DampingRayCrossingsAreClosedLoopPoles) {
  // The ray of zeta = 0.5 (all powers of Im(D conj N) along it): each point reported is a
  // closed-loop pole at its gain, on the ray.
  std::mt19937 rng(7);
  int found = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const int n = 2 + trial % 7;
    const int m = trial % n;
    const TransferFunction g(RandomStable(&rng, m), RandomStable(&rng, n));
    for (const DampingPoint& p : GainsOnDampingRay(g, 0.5)) {
      ++found;
      const Complex d = g.Den().Evaluate(p.s), kn = p.gain * g.Num().Evaluate(p.s);
      EXPECT_LE(std::abs(d + kn), 1e-9 * (std::abs(d) + std::abs(kn))) << trial;
      EXPECT_NEAR(std::arg(p.s), std::acos(-0.5), 1e-12) << trial;
    }
  }
  EXPECT_GT(found, 5);
}

}  // namespace
}  // namespace locus
