// Property tests on random rational loops from a seeded generator (std::mt19937_64 with the
// values drawn by hand-written transforms of its raw output, so every platform draws the same
// loops). Each property is checked against something the library does not compute itself:
//   * stability: a loop reported stable (Nyquist) has a Hurwitz closed-loop polynomial D + N by
//     the Routh array, computed here in long double;
//   * invariance: margins do not change when numerator and denominator are both scaled by c;
//   * Pade convergence: the margins of the [N/N] Pade substitute converge to the exact-delay
//     margins as N grows;
//   * root locus: every traced point satisfies 1 + K G = 0 to the stated tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdint>
#include <random>
#include <vector>

#include "locus/core/polynomial.hpp"
#include "locus/core/transfer_function.hpp"
#include "locus/frequency/margins.hpp"
#include "locus/rootlocus/root_locus.hpp"

namespace {

using locus::Complex;
using locus::Polynomial;
using locus::TransferFunction;

// Uniform in [0, 1) from the top 53 bits of the engine's raw output.
double Uniform(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}
double Between(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * Uniform(rng);
}
// Log-uniform magnitude in [lo, hi].
double LogBetween(std::mt19937_64& rng, double lo, double hi) {
  return std::exp(Between(rng, std::log(lo), std::log(hi)));
}

// Roots in the left half-plane (optionally one in the right), moduli 0.1 .. 100, as real roots
// and conjugate pairs with damping 0.05 .. 1.
std::vector<Complex> RandomRoots(std::mt19937_64& rng, int count, bool allow_rhp) {
  std::vector<Complex> roots;
  while (static_cast<int>(roots.size()) < count) {
    const double w = LogBetween(rng, 0.1, 100.0);
    const double sign = (allow_rhp && Uniform(rng) < 0.15) ? 1.0 : -1.0;
    if (count - static_cast<int>(roots.size()) >= 2 && Uniform(rng) < 0.5) {
      const double zeta = Between(rng, 0.05, 1.0);
      const double re = sign * zeta * w, im = w * std::sqrt(1.0 - zeta * zeta);
      roots.emplace_back(re, im);
      roots.emplace_back(re, -im);
    } else {
      roots.emplace_back(sign * w, 0.0);
    }
  }
  return roots;
}

struct RandomLoop {
  TransferFunction g;
  int order = 0;
};

RandomLoop MakeLoop(std::mt19937_64& rng, bool allow_rhp) {
  const int n = 1 + static_cast<int>(rng() % 6);                     // 1 .. 6 poles
  const int m = static_cast<int>(rng() % static_cast<unsigned>(n));  // 0 .. n-1 zeros
  const std::vector<Complex> poles = RandomRoots(rng, n, allow_rhp);
  const std::vector<Complex> zeros = RandomRoots(rng, m, true);
  const double k = LogBetween(rng, 1e-2, 1e3) * (Uniform(rng) < 0.1 ? -1.0 : 1.0);
  return {TransferFunction(Polynomial::FromRoots(zeros, k), Polynomial::FromRoots(poles)), n};
}

// Routh-Hurwitz in long double: true when every root of p (ascending coefficients) has
// Re < 0; nullopt when a zero pivot makes the array singular (a root on or near the axis).
std::optional<bool> Hurwitz(const Polynomial& p) {
  const auto& a = p.Ascending();
  const int n = static_cast<int>(a.size()) - 1;
  if (n < 1) return true;
  // Rows in descending powers.
  std::vector<long double> r0, r1;
  for (int k = n; k >= 0; k -= 2)
    r0.push_back(static_cast<long double>(a[static_cast<std::size_t>(k)]));
  for (int k = n - 1; k >= 0; k -= 2)
    r1.push_back(static_cast<long double>(a[static_cast<std::size_t>(k)]));
  long double scale = 0.0L;
  for (double c : a) scale = std::max(scale, std::abs(static_cast<long double>(c)));
  const long double lead = r0[0];
  int sign_changes = 0;
  long double prev = lead;
  for (int row = 1; row <= n; ++row) {
    if (r1.empty()) return std::nullopt;
    const long double pivot = r1[0];
    if (std::abs(pivot) <= 1e-12L * scale) return std::nullopt;
    if ((pivot > 0) != (prev > 0)) ++sign_changes;
    prev = pivot;
    std::vector<long double> next;
    for (std::size_t j = 0; j + 1 < r0.size(); ++j) {
      const long double b = j + 1 < r1.size() ? r1[j + 1] : 0.0L;
      next.push_back((pivot * r0[j + 1] - r0[0] * b) / pivot);
    }
    r0 = r1;
    r1 = next;
  }
  return sign_changes == 0;
}

TEST(PropertyMargins, StableVerdictMeansAHurwitzClosedLoop) {
  std::mt19937_64 rng(20261213);
  int decided = 0, stable = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const RandomLoop loop = MakeLoop(rng, true);
    const locus::MarginReport r = locus::Margins(loop.g);
    const Polynomial cl = loop.g.Den() + loop.g.Num();
    const std::optional<bool> routh = Hurwitz(cl);
    if (!r.nyquist.stable.has_value() || !routh.has_value()) continue;
    ++decided;
    if (*routh) ++stable;
    EXPECT_EQ(*r.nyquist.stable, *routh)
        << "trial " << trial << ": G = " << loop.g.ToString() << " Nyquist: " << r.nyquist.detail;
  }
  // The generator must exercise both verdicts, or the test proves nothing.
  EXPECT_GT(decided, 250);
  EXPECT_GT(stable, 30);
  EXPECT_GT(decided - stable, 30);
}

TEST(PropertyMargins, InvariantToACommonScalingOfNumeratorAndDenominator) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 100; ++trial) {
    const RandomLoop loop = MakeLoop(rng, true);
    for (double c : {1e-7, 3.0, 1e9}) {
      const TransferFunction scaled(c * loop.g.Num(), c * loop.g.Den());
      const locus::MarginReport a = locus::Margins(loop.g);
      const locus::MarginReport b = locus::Margins(scaled);
      ASSERT_EQ(a.gain_crossovers.size(), b.gain_crossovers.size()) << loop.g.ToString();
      ASSERT_EQ(a.phase_crossovers.size(), b.phase_crossovers.size()) << loop.g.ToString();
      for (std::size_t i = 0; i < a.gain_crossovers.size(); ++i) {
        EXPECT_NEAR(a.gain_crossovers[i].omega_rad_s, b.gain_crossovers[i].omega_rad_s,
                    1e-10 * a.gain_crossovers[i].omega_rad_s);
        EXPECT_NEAR(a.gain_crossovers[i].phase_margin_deg, b.gain_crossovers[i].phase_margin_deg,
                    1e-8);
      }
      for (std::size_t i = 0; i < a.phase_crossovers.size(); ++i) {
        EXPECT_NEAR(a.phase_crossovers[i].gain_margin_db, b.phase_crossovers[i].gain_margin_db,
                    1e-8);
      }
      EXPECT_EQ(a.closed_loop_stable, b.closed_loop_stable) << loop.g.ToString();
    }
  }
}

TEST(PropertyMargins, PadeMarginsConvergeToTheExactDelayMargins) {
  std::mt19937_64 rng(11);
  int checked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const RandomLoop base = MakeLoop(rng, false);
    const double delay = LogBetween(rng, 0.01, 0.5);
    const TransferFunction g(base.g.Num(), base.g.Den(), delay);
    const locus::MarginReport exact = locus::Margins(g);
    if (exact.gain_crossovers.size() != 1) continue;  // one crossover: a clean comparison
    const double wc = exact.gain_crossovers[0].omega_rad_s;
    if (wc * delay > 2.0) continue;  // Pade(8) is accurate for omega T up to about 10
    double previous = INFINITY;
    for (int order : {2, 4, 8}) {
      locus::MarginOptions o;
      o.pade_order = order;
      const locus::MarginReport p = locus::Margins(g, o);
      ASSERT_EQ(p.gain_crossovers.size(), 1u) << g.ToString() << " pade " << order;
      const double err = std::abs(p.gain_crossovers[0].phase_margin_deg -
                                  exact.gain_crossovers[0].phase_margin_deg);
      EXPECT_LE(err, previous + 1e-9) << g.ToString() << " pade " << order;
      previous = err;
    }
    EXPECT_LT(previous, 1e-6) << g.ToString();
    ++checked;
  }
  EXPECT_GT(checked, 15);
}

TEST(PropertyRootLocus, EveryTracedPointSatisfiesTheCharacteristicEquation) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 60; ++trial) {
    const RandomLoop loop = MakeLoop(rng, true);
    const locus::RootLocusResult r = locus::RootLocus(loop.g);
    ASSERT_TRUE(r.diagnostics.traced) << loop.g.ToString() << ": " << r.diagnostics.why_not_traced;
    EXPECT_EQ(r.diagnostics.jumps_detected - r.diagnostics.jumps_repaired, 0) << loop.g.ToString();
    for (std::size_t b = 0; b < r.branches.size(); ++b) {
      if (r.branch_ends[b].kind == locus::BranchEnd::Kind::kStationary) continue;
      for (const locus::LocusPoint& p : r.branches[b]) {
        const std::complex<long double> s(p.s.real(), p.s.imag());
        std::complex<long double> d = 0.0L, n = 0.0L;
        long double dabs = 0.0L, nabs = 0.0L;
        const auto& da = loop.g.Den().Ascending();
        const auto& na = loop.g.Num().Ascending();
        for (std::size_t k = da.size(); k-- > 0;) {
          d = d * s + static_cast<long double>(da[k]);
          dabs = dabs * std::abs(s) + std::abs(static_cast<long double>(da[k]));
        }
        for (std::size_t k = na.size(); k-- > 0;) {
          n = n * s + static_cast<long double>(na[k]);
          nabs = nabs * std::abs(s) + std::abs(static_cast<long double>(na[k]));
        }
        const long double k = p.gain;
        const long double residual = std::abs(d + k * n);
        const long double bound =
            1e-6L * (std::abs(d) + std::abs(k * n)) + 1e-13L * (dabs + std::abs(k) * nabs);
        EXPECT_LE(residual, bound) << loop.g.ToString() << " branch " << b << " K " << p.gain;
      }
    }
  }
}

}  // namespace
