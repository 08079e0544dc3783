// The exact-delay root locus is complete: at every sampled gain, each root of
// s + a + K e^(-sT) = 0 inside the window (s = W_k(-K T e^(aT))/T - a, all branches k of
// Lambert's W) lies on its own traced branch, and the branches present there are exactly as many
// as those roots. delay_root_locus_test.cpp checks that every traced point is such a root; this
// file checks that none is missing, for a given and for the automatic window.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "locus/core/polynomial.hpp"
#include "locus/rootlocus/delay_root_locus.hpp"

namespace locus {
namespace {

constexpr double kPi = std::numbers::pi;

/// W_k(z) by Halley's iteration on w e^w = z from the asymptotic start L1 - L2 + L2/L1
/// (L1 = ln z + 2 pi i k, L2 = ln L1; Corless et al. 1996), or from the series about the branch
/// point for k = 0, -1 near -1/e. Checked against mpmath below.
Complex LambertW(Complex z, int k) {
  Complex w;
  const Complex p = std::sqrt(2.0 * (std::exp(1.0) * z + 1.0));
  if ((k == 0 || k == -1) && std::abs(p) < 1.5) {
    const Complex pk = (k == 0) == (p.imag() >= 0.0) ? p : -p;
    w = -1.0 + pk - pk * pk / 3.0;
  } else {
    const Complex l1 = std::log(z) + Complex(0.0, 2.0 * kPi * k);
    const Complex l2 = std::log(l1);
    w = l1 - l2 + l2 / l1;
  }
  for (int it = 0; it < 100; ++it) {
    const Complex e = std::exp(w);
    const Complex f = w * e - z;
    if (f == 0.0) break;
    const Complex step = f / (e * (w + 1.0) - (w + 2.0) * f / (2.0 * w + 2.0));
    w -= step;
    if (std::abs(step) <= 1e-16 * std::max(1.0, std::abs(w))) break;
  }
  return w;
}

/// Every root of s + a + K e^(-sT) strictly inside the window, each once.
std::vector<Complex> LambertRootsInWindow(double gain, double a, double t, const SPlaneWindow& w) {
  const Complex z = -gain * t * std::exp(a * t);
  std::vector<Complex> out;
  for (int k = -60; k <= 60; ++k) {
    const Complex s = LambertW(z, k) / t - a;
    if (!w.Contains(s)) continue;
    bool seen = false;  // k = 0 and -1 give the same root on the real axis for small K
    for (const Complex& o : out)
      seen = seen || std::abs(o - s) <= 1e-9 * std::max(1.0, std::abs(s));
    if (!seen) out.push_back(s);
  }
  return out;
}

TEST(DelayLambertOracleComplete, MatchesMpmath) {
  // /usr/bin/python3 -c "import mpmath as mp; z=-2*0.5*mp.e**0.5;
  //   print([mp.lambertw(z,k)/0.5-1 for k in (0,1,3)])"  (K = 2, T = 0.5, a = 1: s = W/T - a)
  const Complex z = -2.0 * 0.5 * std::exp(0.5);
  EXPECT_LT(
      std::abs(LambertW(z, 0) / 0.5 - 1.0 - Complex(-0.93101866222883931, 3.1849035750475892)),
      1e-13);
  EXPECT_LT(std::abs(LambertW(z, 1) / 0.5 - 1.0 - Complex(-4.1107933644079072, 15.306969768434307)),
            1e-13);
  EXPECT_LT(std::abs(LambertW(z, 3) / 0.5 - 1.0 - Complex(-6.0362127438226981, 40.593838952536665)),
            1e-13);
}

/// Where branch b is at gain K: between its two points whose gains bracket K (interpolated in
/// ln K), with the length of that segment (the true branch lies within it of the estimate).
/// False when the branch does not exist at K.
bool BranchAt(const std::vector<LocusPoint>& b, double gain, Complex* s, double* reach) {
  if (b.empty() || gain < b.front().gain || gain > b.back().gain) return false;
  for (std::size_t i = 1; i < b.size(); ++i) {
    const double k0 = b[i - 1].gain, k1 = b[i].gain;
    if (gain < k0 || gain > k1) continue;
    const double f =
        k1 == k0 ? 0.0 : (k0 > 0.0 ? std::log(gain / k0) / std::log(k1 / k0) : gain / k1);
    *s = b[i - 1].s + f * (b[i].s - b[i - 1].s);
    *reach = std::abs(b[i].s - b[i - 1].s);
    return true;
  }
  *s = b.back().s;
  *reach = 0.0;
  return b.size() == 1;
}

/// At each gain: as many branches as roots in the window, and each root on a branch of its own.
void ExpectComplete(const DelayRootLocusResult& r, double a, double t,
                    const std::vector<double>& gains) {
  ASSERT_TRUE(r.locus.diagnostics.complete) << r.locus.diagnostics.why_incomplete;
  for (const double gain : gains) {
    const std::vector<Complex> roots = LambertRootsInWindow(gain, a, t, r.window);
    std::vector<Complex> at;
    std::vector<double> reach;
    for (const auto& b : r.locus.branches) {
      Complex s;
      double d = 0.0;
      if (BranchAt(b, gain, &s, &d)) at.push_back(s), reach.push_back(d);
    }
    ASSERT_EQ(at.size(), roots.size()) << "branches present at K = " << gain;
    std::vector<bool> used(at.size(), false);
    for (const Complex& root : roots) {
      std::size_t best = at.size();
      double best_d = HUGE_VAL;
      for (std::size_t i = 0; i < at.size(); ++i) {
        const double d = std::abs(at[i] - root) - reach[i];
        if (!used[i] && d < best_d) best_d = d, best = i;
      }
      ASSERT_LT(best, at.size()) << "K = " << gain << ": no branch left for " << root;
      EXPECT_LE(best_d, 1e-9 * std::max(1.0, std::abs(root)))
          << "K = " << gain << ": the root " << root << " is on no traced branch (nearest "
          << at[best] << ")";
      used[best] = true;
    }
  }
}

/// Gains from lo to hi, `n` of them evenly in ln K.
std::vector<double> LogGains(double lo, double hi, int n) {
  std::vector<double> g;
  for (int i = 0; i < n; ++i) g.push_back(lo * std::pow(hi / lo, i / (n - 1.0)));
  return g;
}

TEST(DelayRootLocusComplete, EveryRootInAGivenWindowIsOnATracedBranch) {
  // e^(-s)/(s + 1) in [-4, 2] x [-16, 16]: six roots at K = 2 (k = 0, -1, +-1, +-2), more
  // entering from the left as K grows; the double root at K = e^-2 is not sampled.
  const double a = 1.0, t = 1.0;
  DelayRootLocusOptions o;
  o.window = SPlaneWindow{-4.0, 2.0, -16.0, 16.0};
  const TransferFunction g(Polynomial::FromDescending(std::vector<double>{1.0}),
                           Polynomial::FromDescending(std::vector<double>{1.0, a}), t);
  const DelayRootLocusResult r = DelayRootLocus(g, o);
  const double k_max = r.locus.branches.empty() ? 0.0 : r.locus.branches[0].back().gain;
  ASSERT_GT(k_max, 20.0);
  std::vector<double> gains = LogGains(1e-3, 0.9 * k_max, 31);
  gains.push_back(2.0);
  ExpectComplete(r, a, t, gains);
}

TEST(DelayRootLocusComplete, EveryRootInTheAutomaticWindowIsOnATracedBranch) {
  // K e^(-0.5 s)/(s + 0.5) in the default window at K = 3.
  const double a = 0.5, t = 0.5;
  DelayRootLocusOptions o;
  o.at_gain = 3.0;
  const TransferFunction g(Polynomial::FromDescending(std::vector<double>{1.0}),
                           Polynomial::FromDescending(std::vector<double>{1.0, a}), t);
  const DelayRootLocusResult r = DelayRootLocus(g, o);
  EXPECT_TRUE(r.window_automatic);
  double k_max = 0.0;
  for (const auto& b : r.locus.branches) k_max = std::max(k_max, b.back().gain);
  ASSERT_GT(k_max, 3.0);
  ExpectComplete(r, a, t, LogGains(1e-3, 0.9 * k_max, 31));
}

}  // namespace
}  // namespace locus
