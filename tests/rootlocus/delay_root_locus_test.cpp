// The exact-delay root locus (delay_root_locus.hpp) against closed forms: the roots of
// s + a + K e^(-sT) = 0 are s = W_k(-K T e^(aT)) / T - a for every branch k of Lambert's W.
#include "locus/rootlocus/delay_root_locus.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "locus/core/error.hpp"
#include "locus/core/polynomial.hpp"
#include "locus/frequency/margins.hpp"

namespace locus {
namespace {

constexpr double kPi = std::numbers::pi;

Polynomial Desc(std::vector<double> c) {
  return Polynomial::FromDescending(c);
}

/// The oracle: W_k(z) by Halley's iteration on w e^w = z, started from the asymptotic series
/// L1 - L2 + L2/L1 (L1 = ln z + 2 pi i k, L2 = ln L1; Corless et al. 1996) or, for k = 0, -1
/// near the branch point -1/e, from the series in p = sqrt(2 (e z + 1)), or z - z^2 for W_0 of a
/// small z. A start that lands on another branch can only give another root of w e^w = z (the
/// tests take the nearest of several k), never a false one.
Complex LambertW(Complex z, int k) {
  Complex w;
  const Complex p = std::sqrt(2.0 * (std::exp(1.0) * z + 1.0));
  if ((k == 0 || k == -1) && std::abs(p) < 1.5) {
    // The branch with Im p >= 0 is W_0 above the cut; W_{-1} takes the other sign.
    const Complex pk =
        (k == 0) == (p.imag() >= 0.0 || (p.imag() == 0.0 && p.real() >= 0.0)) ? p : -p;
    w = -1.0 + pk - pk * pk / 3.0;
  } else if (k == 0 && std::abs(z) < 0.3) {
    w = z - z * z;
  } else {
    const Complex l1 = std::log(z) + Complex(0.0, 2.0 * kPi * k);
    const Complex l2 = std::log(l1);
    w = l1 - l2 + l2 / l1;
  }
  for (int it = 0; it < 100; ++it) {
    const Complex e = std::exp(w);
    const Complex f = w * e - z;
    if (f == 0.0) break;  // exact (the branch point w = -1 included)
    const Complex step = f / (e * (w + 1.0) - (w + 2.0) * f / (2.0 * w + 2.0));
    w -= step;
    if (std::abs(step) <= 1e-16 * std::max(1.0, std::abs(w))) break;
  }
  return w;
}

/// The distance of s from the nearest Lambert-W root of s + a + K e^(-sT), relative to |s|.
double LambertDistance(Complex s, double gain, double a, double t) {
  const Complex z = -gain * t * std::exp(a * t);
  const Complex w = t * (s + a);
  const int kc = static_cast<int>(std::lround(w.imag() / (2.0 * kPi)));
  double best = 1e300;
  for (int k = kc - 2; k <= kc + 2; ++k) {
    const Complex sk = LambertW(z, k) / t - a;
    best = std::min(best, std::abs(sk - s) / std::max(1.0, std::abs(s)));
  }
  return best;
}

TEST(DelayLambertOracle, MatchesMpmath) {
  // /usr/bin/python3 -c "import mpmath as mp; z=-0.5*mp.e; print(mp.lambertw(z,0)-1,
  //   mp.lambertw(z,1)-1, mp.lambertw(z,2)-1)"  (s = W_k(-K T e^(aT))/T - a, K = 0.5, a = T = 1)
  const Complex z = -0.5 * std::exp(1.0);
  EXPECT_LT(std::abs(LambertW(z, 0) - 1.0 - Complex(-1.102659476818049, 1.5025802096948044)),
            1e-14);
  EXPECT_LT(std::abs(LambertW(z, -1) - 1.0 - Complex(-1.102659476818049, -1.5025802096948044)),
            1e-14);
  EXPECT_LT(std::abs(LambertW(z, 1) - 1.0 - Complex(-2.7506884347870276, 7.6283915933219694)),
            1e-14);
  EXPECT_LT(std::abs(LambertW(z, 2) - 1.0 - Complex(-3.344006644227685, 13.970937813330175)),
            1e-14);
  const Complex z2 = -2.0 * std::exp(1.0);  // K = 2
  EXPECT_LT(std::abs(LambertW(z2, 1) - 1.0 - Complex(-1.3630198328819771, 7.8075189136005864)),
            1e-14);
}

TEST(DelayRootLocus, EveryPointIsALambertRootAndTheListIsComplete) {
  // G = e^(-s) / (s + 1): a = 1, T = 1.
  const double a = 1.0, t = 1.0;
  const TransferFunction g(Desc({1.0}), Desc({1.0, a}), t);
  DelayRootLocusOptions o;
  o.window = SPlaneWindow{-4.0, 2.0, -16.0, 16.0};
  o.at_gain = 2.0;
  const DelayRootLocusResult r = DelayRootLocus(g, o);
  const RootLocusDiagnostics& d = r.locus.diagnostics;
  EXPECT_TRUE(d.complete) << d.why_incomplete;
  EXPECT_EQ(d.discontinuities, 0);
  EXPECT_EQ(d.jumps_detected, 0);
  EXPECT_GT(d.checkpoints, 5);
  EXPECT_EQ(d.certified, d.checkpoints);
  ASSERT_FALSE(r.locus.branches.empty());
  int points = 0;
  for (const auto& b : r.locus.branches) {
    for (const LocusPoint& p : b) {
      if (p.gain == 0.0) {
        EXPECT_EQ(p.s, Complex(-a, 0.0));
        continue;
      }
      EXPECT_LT(LambertDistance(p.s, p.gain, a, t), 1e-10) << "K = " << p.gain << " s = " << p.s;
      EXPECT_TRUE(o.window->Contains(p.s, 1e-12));
      ++points;
    }
  }
  EXPECT_GT(points, 100);
  // Entries and exits are on the boundary, Lambert roots at their gains, and each branch that
  // leaves ends exactly at its exit.
  ASSERT_EQ(r.exits.size(), r.locus.branches.size());
  int exits = 0;
  for (std::size_t i = 0; i < r.exits.size(); ++i) {
    if (!r.exits[i]) continue;
    ++exits;
    EXPECT_EQ(r.locus.branch_ends[i].kind, BranchEnd::Kind::kBoundary);
    EXPECT_EQ(r.locus.branches[i].back().s, r.exits[i]->s);
    EXPECT_LT(LambertDistance(r.exits[i]->s, r.exits[i]->gain, a, t), 1e-10);
  }
  EXPECT_GT(exits, 4);
  // The closed-loop poles at K = 2 inside the window: all W_k roots there, no more, no less.
  ASSERT_TRUE(r.locus.at_gain);
  EXPECT_TRUE(r.locus.at_gain->converged) << r.locus.at_gain->message;
  std::vector<Complex> want;
  const Complex z = -2.0 * t * std::exp(a * t);
  for (int k = -40; k <= 40; ++k) {
    const Complex s = LambertW(z, k) / t - a;
    if (o.window->Contains(s)) want.push_back(s);
  }
  ASSERT_EQ(r.locus.at_gain->poles.size(), want.size());
  EXPECT_EQ(want.size(), 6u);  // k = 0, -1 (K = 2 > 1/e: a complex pair), +-1, +-2
  for (Complex s : want) {
    double best = 1e300;
    for (Complex p : r.locus.at_gain->poles) best = std::min(best, std::abs(p - s) / std::abs(s));
    EXPECT_LT(best, 1e-10) << s;
  }
}

TEST(DelayRootLocus, DoubleRootOfExpOverSAtMinusOne) {
  // e^(-s)/s: s + K e^(-s) has the double root s = -1 at K = 1/e (W's branch point).
  const TransferFunction g(Desc({1.0}), Desc({1.0, 0.0}), 1.0);
  DelayRootLocusOptions o;
  o.window = SPlaneWindow{-3.0, 1.0, -10.0, 10.0};
  const DelayRootLocusResult r = DelayRootLocus(g, o);
  EXPECT_TRUE(r.locus.diagnostics.complete) << r.locus.diagnostics.why_incomplete;
  ASSERT_EQ(r.locus.breakaway.size(), 1u);
  EXPECT_LT(std::abs(r.locus.breakaway[0].s - Complex(-1.0, 0.0)), 1e-12);
  EXPECT_LT(std::abs(r.locus.breakaway[0].gain - std::exp(-1.0)), 1e-15);
  int through = 0;
  for (const auto& b : r.locus.branches)
    for (const LocusPoint& p : b)
      through += p.gain == r.locus.breakaway[0].gain && p.s == r.locus.breakaway[0].s;
  EXPECT_EQ(through, 2);  // the branch from the pole at 0 and the one entering from the left
  for (const auto& b : r.locus.branches) {
    for (const LocusPoint& p : b) {
      if (p.gain > 0.0 && std::abs(p.gain - std::exp(-1.0)) > 1e-6) {
        EXPECT_LT(LambertDistance(p.s, p.gain, 0.0, 1.0), 1e-10) << p.gain << " " << p.s;
      }
    }
  }
}

TEST(DelayRootLocus, Row6CrossingEqualsMargins) {
  // Hess row 6: G = (100 s + 500) e^(-0.5 s) / (s^4 + 19.14 s^3 + 1170.7 s^2 + 500 s), K = K_e;
  // the exact crossing 1.13438331955 rad/s at K_e = 3.11783 (see paper_study_test's mpmath).
  const TransferFunction g(Desc({100.0, 500.0}), Desc({1.0, 19.14, 1170.7, 500.0, 0.0}), 0.5);
  DelayRootLocusOptions o;
  o.at_gain = 0.77;
  const DelayRootLocusResult r = DelayRootLocus(g, o);
  EXPECT_TRUE(r.window_automatic);
  EXPECT_TRUE(r.locus.diagnostics.complete) << r.locus.diagnostics.why_incomplete;
  EXPECT_TRUE(r.window.Contains(Complex(0.0, 1.13438331955)));
  const MarginReport m = Margins(g.Scaled(0.77));
  const double w_c = m.gain_margin_omega_rad_s;
  const double k_c = 0.77 * m.gain_margin;
  EXPECT_NEAR(w_c, 1.13438331955089117871, 1e-11);
  EXPECT_NEAR(k_c, 3.11783099618822302340557, 1e-9);
  bool found = false;
  for (const auto& b : r.locus.branches)
    for (const LocusPoint& p : b)
      if (std::abs(p.gain - k_c) <= 1e-9 * k_c && std::abs(p.s - Complex(0.0, w_c)) <= 1e-9)
        found = true;
  EXPECT_TRUE(found) << "no traced point at the crossing";
}

TEST(DelayRootLocus, ArgumentPrincipleCountsAndRefusals) {
  const QuasiPolynomial q(Desc({1.0, 1.0}), Desc({1.0}), 1.0);
  // At K = 2 the window [-4, 2] x [-16, 16] holds 6 roots (the test above), [-1, 2] x [-1, 3] one.
  EXPECT_EQ(CountRootsInWindow(q, 2.0, {-4.0, 2.0, -16.0, 16.0}).count, 6);
  const WindowCount one = CountRootsInWindow(q, 2.0, {-1.0, 2.0, -1.0, 3.0});
  EXPECT_TRUE(one.ok);
  EXPECT_EQ(one.count, 1);
  // A root on the boundary gives no count: s = -1 + 0j is a root at K = 0.
  EXPECT_FALSE(CountRootsInWindow(q, 0.0, {-1.0, 1.0, -1.0, 1.0}).ok);
  const TransferFunction g(Desc({1.0}), Desc({1.0, 1.0}), 1.0);
  DelayRootLocusOptions o;
  o.window = SPlaneWindow{-1.0, 1.0, -1.0, 1.0};  // the pole -1 on the left edge
  EXPECT_THROW(DelayRootLocus(g, o), InputError);
  o.window = SPlaneWindow{1.0, -1.0, -1.0, 1.0};
  EXPECT_THROW(DelayRootLocus(g, o), InputError);
  EXPECT_THROW(DelayRootLocus(TransferFunction(Desc({1.0}), Desc({1.0, 1.0}))), InputError);
}

}  // namespace
}  // namespace locus
