// Root-locus branches: every traced point is a root of D + K N (checked in long double from the
// coefficients), consecutive points are closer to each other than to any other closed-loop pole
// at that gain (poles from Polynomial::Roots), branches start at the poles and end at zeros or
// on asymptotes, closed forms where the branches are known exactly, and the jump repair.
#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

#include "locus/rootlocus/root_locus.hpp"
#include "locus/rootlocus/tolerances.hpp"

namespace locus {
namespace {

using LComplex = std::complex<long double>;

Polynomial Asc(std::vector<double> a) {
  return Polynomial::FromAscending(std::move(a));
}

struct Named {
  const char* name;
  TransferFunction g;
};

std::vector<Named> Loops() {
  return {
      {"third", TransferFunction(Asc({1.0}), Asc({0.0, 2.0, 3.0, 1.0}))},
      {"complex", TransferFunction(Asc({1.0}), Asc({0.0, 2.0, 2.0, 1.0}))},
      {"zeros", TransferFunction(Asc({2.0, 2.0, 1.0}), Asc({0.0, 3.0, 1.0}))},
      {"inner", TransferFunction(Asc({0.0, 100.0}), Asc({100.0, 14.14, 1.0}) * Asc({5.0, 1.0}))},
      {"triple", TransferFunction(Asc({1.0}), Asc({0.0, 3.0, 3.0, 1.0}))},
      {"close", TransferFunction::FromZpk({-2.0}, {0.0, -1.0, -3.0, -3.05}, 1.0)},
      {"flexible",
       TransferFunction::FromZpk(
           {{-0.05, 2.0}, {-0.05, -2.0}, {-0.05, 3.1}, {-0.05, -3.1}},
           {0.0, 0.0, {-0.04, 2.1}, {-0.04, -2.1}, {-0.03, 3.0}, {-0.03, -3.0}, -10.0}, 1.0)},
      {"tenth",
       TransferFunction::FromZpk(
           {-1.5, {-0.8, 0.6}, {-0.8, -0.6}, -4.0},
           {0.0, -0.5, {-1, 2}, {-1, -2}, {-2, 0.5}, {-2, -0.5}, -3.0, {-0.2, 1}, {-0.2, -1}, -5.0},
           1.0)},
      {"spread", TransferFunction::FromZpk({}, {-1e-3, -1.0, -1e3}, 1.0)},
      {"escape", TransferFunction(Asc({2.0, -1.0}), Asc({1.0, 1.0}))},
  };
}

struct Eval {
  LComplex value, derivative;
  long double abs_sum = 0;
};

Eval Horner(const Polynomial& p, LComplex s) {
  Eval e;
  const auto& a = p.Ascending();
  for (std::size_t k = a.size(); k-- > 0;) {
    e.derivative = e.derivative * s + e.value;
    e.value = e.value * s + static_cast<long double>(a[k]);
    e.abs_sum = e.abs_sum * std::abs(s) + std::abs(static_cast<long double>(a[k]));
  }
  return e;
}

// |D + K N| <= tol (|D| + |K N|), plus what double precision allows: a backward error of eps
// relative to sum |d_k||s|^k + |K| sum |n_k||s|^k (the start points are the poles from
// Polynomial::Roots, double roots of the expanded coefficients, where both |D| and |K N| vanish),
// and the rounding of s itself (eps |s| |D' + K N'|).
void ExpectOnLocus(const char* name, const TransferFunction& g, const RootLocusResult& r,
                   long double tol) {
  for (std::size_t b = 0; b < r.branches.size(); ++b) {
    for (const LocusPoint& p : r.branches[b]) {
      const LComplex s(p.s.real(), p.s.imag());
      const long double k = p.gain;
      const Eval d = Horner(g.Den(), s), n = Horner(g.Num(), s);
      const long double f = std::abs(d.value + k * n.value);
      const long double bound =
          tol * (std::abs(d.value) + std::abs(k * n.value)) +
          DBL_EPSILON * (d.abs_sum + std::abs(k) * n.abs_sum) +
          4 * DBL_EPSILON * std::max(std::abs(s), 1.0L) * std::abs(d.derivative + k * n.derivative);
      EXPECT_LE(f, bound) << name << " branch " << b << " K = " << p.gain << " s = " << p.s;
    }
  }
}

bool AtMultipleRoot(const RootLocusResult& r, double gain) {
  for (const BreakawayPoint& b : r.breakaway)
    if (std::abs(gain - b.gain) <= 1e-9 * std::abs(b.gain)) return true;
  return gain == 0.0 && r.poles.size() > 1 &&
         std::any_of(r.poles.begin(), r.poles.end(),
                     [&](Complex p) { return std::count(r.poles.begin(), r.poles.end(), p) > 1; });
}

// Each step of a branch is shorter than the distance from its first point to every other
// closed-loop pole at that gain.
void ExpectSeparated(const char* name, const TransferFunction& g, const RootLocusResult& r) {
  for (std::size_t b = 0; b < r.branches.size(); ++b) {
    const auto& pts = r.branches[b];
    for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
      if (AtMultipleRoot(r, pts[k].gain)) continue;
      const ClosedLoopPolesAtGain cl = ClosedLoopPoles(g, pts[k].gain);
      std::vector<double> dist;
      for (Complex q : cl.poles) dist.push_back(std::abs(q - pts[k].s));
      std::sort(dist.begin(), dist.end());
      ASSERT_GE(dist.size(), 1u);
      if (dist.size() < 2) continue;
      const double step = std::abs(pts[k + 1].s - pts[k].s);
      EXPECT_LT(step, dist[1]) << name << " branch " << b << " K = " << pts[k].gain
                               << " s = " << pts[k].s << " -> " << pts[k + 1].s;
    }
  }
}

TEST(RootLocusTrace, EveryPointIsOnTheLocus) {
  for (const Named& l : Loops()) {
    const RootLocusResult r = RootLocus(l.g);
    ASSERT_TRUE(r.diagnostics.traced) << l.name;
    ExpectOnLocus(l.name, l.g, r, 1e-9L);
  }
}

// The tracer's own steps (keep_all_points): the default output leaves out the interior points of
// straight real-axis stretches, whose segments are checked by the chord test below.
RootLocusOptions AllPoints() {
  RootLocusOptions o;
  o.keep_all_points = true;
  return o;
}

TEST(RootLocusTrace, ConsecutivePointsAreCloserThanAnyOtherBranch) {
  for (const Named& l : Loops()) ExpectSeparated(l.name, l.g, RootLocus(l.g, AllPoints()));
}

// A segment with both ends on the real axis (often a whole straight stretch, from a pole or a
// breakaway point to the next special point) is the branch itself when every point s of it is on
// the locus at a gain between the ends' gains, in order: K(s) = -D(s)/N(s) (long double, from
// the coefficients) strictly monotone from K_a to K_b along the segment, at 256 interior points.
void ExpectRealStretch(const char* name, const Polynomial& d, const Polynomial& n, LocusPoint a,
                       LocusPoint b) {
  long double prev = a.gain;
  const long double dir = b.gain > a.gain ? 1.0L : -1.0L;
  for (int j = 1; j < 256; ++j) {
    const long double x =
        a.s.real() + (static_cast<long double>(b.s.real()) - a.s.real()) * j / 256.0L;
    const LComplex sx(x, 0.0L);
    const long double k = -(Horner(d, sx).value / Horner(n, sx).value).real();
    EXPECT_GT(dir * (k - prev), 0.0L) << name << ": real segment K = " << a.gain << " .. " << b.gain
                                      << " at s = " << static_cast<double>(x);
    prev = k;
  }
  EXPECT_GT(dir * (static_cast<long double>(b.gain) - prev), 0.0L)
      << name << ": real segment K = " << a.gain << " .. " << b.gain;
}

// The chord error of every segment, measured independently of the tracer: the branch between
// two consecutive points is followed by Newton in long double on the expanded D + K N over 256
// equal gain steps, from the end that is not a multiple root (a pole of multiplicity > 1, a
// breakaway point; real segments by ExpectRealStretch), and its largest distance from the straight
// segment, relative to max(|s|, smallest non-zero pole/zero modulus), is the chord error. Covers
// the first points (placed by the branches' curvature at the poles) and the windows around
// breakaway points.
TEST(RootLocusTrace, EverySegmentKeepsTheChordTolerance) {
  for (const Named& loop : Loops()) {
    const RootLocusResult r = RootLocus(loop.g);
    const Polynomial& d = loop.g.Den();
    const Polynomial& n = loop.g.Num();
    double floor = std::numeric_limits<double>::infinity();
    for (Complex z : loop.g.Poles())
      if (std::abs(z) > 0) floor = std::min(floor, std::abs(z));
    for (Complex z : loop.g.Zeros())
      if (std::abs(z) > 0) floor = std::min(floor, std::abs(z));
    if (!std::isfinite(floor)) floor = 1.0;
    // Multiple roots of D + K N among the points: the poles of multiplicity > 1 (at K = 0) and
    // the breakaway points.
    const std::vector<Complex> poles = loop.g.Poles();
    auto multiple = [&](const LocusPoint& p) {
      if (p.gain == 0.0) {
        return std::count_if(poles.begin(), poles.end(), [&](Complex z) {
                 return std::abs(z - p.s) <= 1e-9 * std::max(std::abs(z), 1.0);
               }) > 1;
      }
      return std::any_of(r.breakaway.begin(), r.breakaway.end(), [&](const BreakawayPoint& bp) {
        return bp.gain == p.gain && bp.s == p.s;
      });
    };
    double worst = 0.0;
    int segments = 0;
    for (const auto& branch : r.branches) {
      for (std::size_t i = 0; i + 1 < branch.size(); ++i) {
        LocusPoint a = branch[i], b = branch[i + 1];
        if (!std::isfinite(std::abs(b.s)) || a.gain == b.gain) continue;
        if (a.s.imag() == 0.0 && b.s.imag() == 0.0) {
          ExpectRealStretch(loop.name, d, n, a, b);
          ++segments;
          continue;
        }
        if (multiple(a)) std::swap(a, b);
        LComplex s(a.s.real(), a.s.imag());
        const Complex ab = b.s - a.s;
        for (int j = 1; j <= 256; ++j) {
          const long double k = a.gain + (static_cast<long double>(b.gain) - a.gain) * j / 256.0L;
          for (int it = 0; it < 60; ++it) {
            const Eval ed = Horner(d, s), en = Horner(n, s);
            const LComplex f = ed.value + k * en.value, fp = ed.derivative + k * en.derivative;
            if (fp == LComplex(0)) break;
            const LComplex step = f / fp;
            s -= step;
            if (std::abs(step) <= 1e-15L * std::max(std::abs(s), 1.0L)) break;
          }
          const Complex c(static_cast<double>(s.real()), static_cast<double>(s.imag()));
          const double u = std::clamp(((c - a.s) * std::conj(ab)).real() / std::norm(ab), 0.0, 1.0);
          worst = std::max(worst, std::abs(c - (a.s + u * ab)) / std::max(std::abs(c), floor));
        }
        // The followed root must arrive at the other end of the segment (no branch swap).
        const Complex end(static_cast<double>(s.real()), static_cast<double>(s.imag()));
        EXPECT_LT(std::abs(end - b.s), 1e-3 * std::max(std::abs(b.s), floor))
            << loop.name << ": segment K = " << a.gain << " .. " << b.gain;
        ++segments;
      }
    }
    EXPECT_GT(segments, 0) << loop.name;
    // The tracer accepts a step on its estimate of the chord error (curvature chord^2 / 8 and
    // the Hermite mid-point deviation), exact to second order in the step: 10 % slack. The
    // largest measured here is 1.039e-3, on "spread" (as before the curvature-based starts).
    EXPECT_LE(worst, 1.1 * tol::kLocusChord) << loop.name;
  }
}

// Along a straight real branch the chord error places no points: the first point of the branch
// from the pole -2 of 1/(s (s+1)(s+2)) is out where the start expansion and the breakaway window
// at K = 0.385 leave room (0.045 from the pole), not at sqrt(chord) / 10 of the distance to the
// next pole (0.0032) as a start that bends at once would need.
TEST(RootLocusTrace, StraightRealStartsReachOut) {
  const RootLocusResult r =
      RootLocus(TransferFunction(Asc({1.0}), Asc({0.0, 2.0, 3.0, 1.0})), AllPoints());
  bool checked = false;
  for (const auto& branch : r.branches) {
    if (branch.front().s != Complex(-2.0, 0.0)) continue;
    ASSERT_GE(branch.size(), 2u);
    EXPECT_EQ(branch[1].s.imag(), 0.0);
    EXPECT_GT(std::abs(branch[1].s + 2.0), 0.02);
    checked = true;
  }
  EXPECT_TRUE(checked);
}

// The default output is the tracer's points without the interior points of straight real-axis
// stretches: a subsequence of keep_all_points' points, every left-out point real and strictly
// between its kept neighbours (both real), the breakaway points kept. The branch from -2 of
// 1/(s (s+1)(s+2)) runs straight to -infinity: its pole and its last point.
TEST(RootLocusTrace, CollinearRealPointsAreLeftOut) {
  int dropped_total = 0;
  for (const Named& l : Loops()) {
    const RootLocusResult r = RootLocus(l.g), all = RootLocus(l.g, AllPoints());
    ASSERT_EQ(r.branches.size(), all.branches.size()) << l.name;
    EXPECT_EQ(all.diagnostics.collinear_dropped, 0) << l.name;
    int dropped = 0;
    for (std::size_t b = 0; b < r.branches.size(); ++b) {
      const auto &kept = r.branches[b], &full = all.branches[b];
      ASSERT_GE(kept.size(), 2u) << l.name;
      EXPECT_EQ(kept.front().s, full.front().s) << l.name;
      EXPECT_EQ(kept.back().s, full.back().s) << l.name;
      std::size_t k = 0;
      for (std::size_t i = 0; i < full.size(); ++i) {
        if (k < kept.size() && full[i].gain == kept[k].gain && full[i].s == kept[k].s) {
          ++k;
          continue;
        }
        ++dropped;
        ASSERT_GT(k, 0u) << l.name;
        ASSERT_LT(k, kept.size()) << l.name << " branch " << b << ": a point was reordered";
        EXPECT_EQ(full[i].s.imag(), 0.0) << l.name;
        EXPECT_EQ(kept[k - 1].s.imag(), 0.0) << l.name;
        EXPECT_EQ(kept[k].s.imag(), 0.0) << l.name;
        const double lo = std::min(kept[k - 1].s.real(), kept[k].s.real());
        const double hi = std::max(kept[k - 1].s.real(), kept[k].s.real());
        EXPECT_GT(full[i].s.real(), lo) << l.name;
        EXPECT_LT(full[i].s.real(), hi) << l.name;
      }
      EXPECT_EQ(k, kept.size()) << l.name << " branch " << b;
    }
    EXPECT_EQ(dropped, r.diagnostics.collinear_dropped) << l.name;
    EXPECT_EQ(r.diagnostics.points + dropped, all.diagnostics.points) << l.name;
    for (const BreakawayPoint& bp : r.breakaway) {
      int on = 0;
      for (const auto& branch : r.branches)
        for (const LocusPoint& p : branch) on += p.gain == bp.gain && p.s == bp.s;
      EXPECT_EQ(on, bp.multiplicity) << l.name << " breakaway " << bp.s;
    }
    dropped_total += dropped;
  }
  EXPECT_GT(dropped_total, 0);
  const RootLocusResult third = RootLocus(Loops()[0].g);
  for (const auto& branch : third.branches) {
    if (branch.front().s != Complex(-2.0, 0.0)) continue;
    ASSERT_EQ(branch.size(), 2u);
    EXPECT_EQ(branch.back().gain, third.diagnostics.gain_max);
    EXPECT_LT(branch.back().s.real(), -2.0);
  }
}

// The gain marks: at each |K| = 10^n inside the traced range, the marks of all branches are the
// n closed-loop poles at that gain (Polynomial::Roots of the expanded D + K N, matched one to one),
// and each mark lies on its own branch's polyline next to that gain (within the chord tolerance
// of the segment around it).
TEST(RootLocusTrace, GainMarksAreTheClosedLoopPolesOnTheirBranches) {
  for (const Named& l : Loops()) {
    for (const bool negative : {false, true}) {
      RootLocusOptions o;
      o.negative = negative;
      const RootLocusResult r = RootLocus(l.g, o);
      ASSERT_EQ(r.gain_marks.size(), r.branches.size()) << l.name;
      std::map<double, std::vector<Complex>> by_gain;
      for (std::size_t b = 0; b < r.branches.size(); ++b) {
        const auto& pts = r.branches[b];
        for (std::size_t m = 0; m < r.gain_marks[b].size(); ++m) {
          const LocusPoint& mk = r.gain_marks[b][m];
          const double mag = std::abs(mk.gain);
          EXPECT_EQ(mk.gain < 0.0, negative) << l.name;
          EXPECT_NEAR(std::log10(mag), std::round(std::log10(mag)), 1e-12) << l.name;
          if (m > 0) {
            EXPECT_GT(mag, std::abs(r.gain_marks[b][m - 1].gain)) << l.name;
          }
          EXPECT_LE(mag, r.diagnostics.gain_max * (1 + 1e-12)) << l.name;
          by_gain[mk.gain].push_back(mk.s);
          // On the branch: the segment of this branch around the mark's gain.
          bool found = false;
          for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
            if (!(std::abs(pts[i].gain) <= mag && mag <= std::abs(pts[i + 1].gain))) continue;
            const Complex a = pts[i].s, ab = pts[i + 1].s - pts[i].s;
            const double u =
                ab == Complex(0.0)
                    ? 0.0
                    : std::clamp(((mk.s - a) * std::conj(ab)).real() / std::norm(ab), 0.0, 1.0);
            const double scale = std::max(std::abs(mk.s), r.diagnostics.scale * 1e-3);
            EXPECT_LE(std::abs(mk.s - (a + u * ab)), 2.0 * tol::kLocusChord * scale)
                << l.name << " branch " << b << " K = " << mk.gain;
            found = true;
            break;
          }
          EXPECT_TRUE(found) << l.name << " branch " << b << " K = " << mk.gain;
        }
      }
      EXPECT_FALSE(by_gain.empty()) << l.name;
      for (auto& [gain, marks] : by_gain) {
        std::vector<Complex> poles = ClosedLoopPoles(l.g, gain).poles;
        ASSERT_EQ(marks.size(), poles.size()) << l.name << " K = " << gain;
        for (Complex z : marks) {
          auto it = std::min_element(poles.begin(), poles.end(), [&](Complex x, Complex y) {
            return std::abs(x - z) < std::abs(y - z);
          });
          EXPECT_LE(std::abs(*it - z), 1e-8 * std::max(std::abs(z), 1.0))
              << l.name << " K = " << gain << " mark " << z;
          poles.erase(it);
        }
      }
    }
  }
}

TEST(RootLocusTrace, BranchesStartAtThePolesAndEndAtZerosOrAsymptotes) {
  for (const Named& l : Loops()) {
    const RootLocusResult r = RootLocus(l.g);
    const RootLocusDiagnostics& d = r.diagnostics;
    EXPECT_EQ(d.jumps_detected, 0) << l.name;
    EXPECT_EQ(d.discontinuities, 0) << l.name;
    EXPECT_GT(d.checkpoints, 0) << l.name;
    EXPECT_LT(d.max_match_distance, 1e-6) << l.name;
    std::vector<Complex> starts;
    int zeros = 0, asymptotes = 0;
    for (std::size_t b = 0; b < r.branches.size(); ++b) {
      ASSERT_GE(r.branches[b].size(), 2u) << l.name;
      if (r.branches[b].front().gain == 0.0) starts.push_back(r.branches[b].front().s);
      // gains increase along a branch
      for (std::size_t k = 0; k + 1 < r.branches[b].size(); ++k)
        EXPECT_LE(r.branches[b][k].gain, r.branches[b][k + 1].gain) << l.name;
      const BranchEnd& e = r.branch_ends[b];
      zeros += e.kind == BranchEnd::Kind::kZero;
      asymptotes += e.kind == BranchEnd::Kind::kAsymptote;
      EXPECT_NE(e.kind, BranchEnd::Kind::kOpen) << l.name << " branch " << b;
      EXPECT_NE(e.kind, BranchEnd::Kind::kStopped) << l.name << " branch " << b;
    }
    EXPECT_TRUE(d.complete) << l.name << ": " << d.why_incomplete;
    // Far below the work bound: the bound stops pathological traces, not ordinary ones.
    EXPECT_LT(d.work, tol::kLocusMaxWork / 100) << l.name;
    std::vector<Complex> poles = r.poles;
    ASSERT_EQ(starts.size(), poles.size()) << l.name;
    for (Complex p : poles) {
      auto it = std::find_if(starts.begin(), starts.end(), [&](Complex s) {
        return std::abs(s - p) <= 1e-12 * std::max(1.0, std::abs(p));
      });
      ASSERT_NE(it, starts.end()) << l.name << " pole " << p;
      starts.erase(it);
    }
    EXPECT_EQ(zeros, static_cast<int>(r.zeros.size())) << l.name;
    const int q = static_cast<int>(r.poles.size() - r.zeros.size());
    EXPECT_EQ(asymptotes, q) << l.name;
  }
}

TEST(RootLocusTrace, SixFoldPoleBranchesAreRays) {
  // 1 + K/(s+1)^6 = 0: s + 1 = K^(1/6) e^(j (2k+1) 30 deg) exactly.
  const TransferFunction g(Asc({1.0}), Asc({1.0, 1.0}).Pow(6));
  const RootLocusResult r = RootLocus(g);
  ASSERT_EQ(r.branches.size(), 6u);
  for (const auto& b : r.branches) {
    for (const LocusPoint& p : b) {
      const Complex c = p.s + 1.0;
      EXPECT_NEAR(std::abs(c), std::pow(p.gain, 1.0 / 6.0), 1e-12 * std::max(1.0, std::abs(c)));
      if (p.gain == 0.0) continue;
      const double a = std::arg(c) * 180.0 / std::numbers::pi;
      const double k = std::round((a - 30.0) / 60.0);
      EXPECT_NEAR(a, 30.0 + 60.0 * k, 1e-7) << p.gain;
    }
  }
  ExpectOnLocus("sixfold", g, r, 1e-9L);
}

TEST(RootLocusTrace, FiniteEscapeWhenTheDegreesAreEqual) {
  // G = (2 - s)/(s + 1): (s + 1) + K (2 - s) = 0 gives s = -(1 + 2K)/(1 - K): to -infinity as
  // K -> 1-, back from +infinity for K > 1, to the zero 2 as K -> infinity.
  const TransferFunction g(Asc({2.0, -1.0}), Asc({1.0, 1.0}));
  const RootLocusResult r = RootLocus(g);
  ASSERT_EQ(r.branches.size(), 2u);
  EXPECT_EQ(r.branch_ends[0].kind, BranchEnd::Kind::kInfinity);
  EXPECT_EQ(r.branch_ends[1].kind, BranchEnd::Kind::kZero);
  for (const auto& b : r.branches) {
    for (const LocusPoint& p : b) {
      const double s = -(1.0 + 2.0 * p.gain) / (1.0 - p.gain);
      EXPECT_NEAR(p.s.real(), s, 1e-12 * std::max(1.0, std::abs(s)));
      EXPECT_EQ(p.s.imag(), 0.0);
    }
  }
  EXPECT_LT(r.branches[0].back().s.real(), -100.0);
  EXPECT_GT(r.branches[1].front().s.real(), 100.0);
  // Same-sign leads: lead(D) + K lead(N) never vanishes for K > 0; (s + 2)/(s + 1) goes from -1
  // to -2 with s = -(1 + 2K)/(1 + K).
  const TransferFunction h(Asc({2.0, 1.0}), Asc({1.0, 1.0}));
  const RootLocusResult q = RootLocus(h);
  ASSERT_EQ(q.branches.size(), 1u);
  for (const LocusPoint& p : q.branches[0])
    EXPECT_NEAR(p.s.real(), -(1.0 + 2.0 * p.gain) / (1.0 + p.gain), 1e-13);
}

TEST(RootLocusTrace, CancelledPairIsAStationaryBranch) {
  // (s + 1)/(s (s + 1)(s + 2)): -1 is a closed-loop pole for every K; the rest is 1/(s (s+2)),
  // which breaks away at -1 with K = 1.
  const TransferFunction g(Asc({1.0, 1.0}), Asc({0.0, 1.0}) * Asc({1.0, 1.0}) * Asc({2.0, 1.0}));
  const RootLocusResult r = RootLocus(g);
  ASSERT_EQ(r.diagnostics.cancelled.size(), 1u);
  EXPECT_NEAR(r.diagnostics.cancelled[0].real(), -1.0, 1e-12);
  ASSERT_EQ(r.branches.size(), 3u);
  EXPECT_EQ(r.branch_ends[2].kind, BranchEnd::Kind::kStationary);
  for (const LocusPoint& p : r.branches[2]) EXPECT_NEAR(std::abs(p.s + 1.0), 0.0, 1e-12);
  ASSERT_EQ(r.breakaway.size(), 1u);
  EXPECT_NEAR(r.breakaway[0].gain, 1.0, 1e-14);
  ExpectOnLocus("cancelled", g, r, 1e-9L);
}

TEST(RootLocusTrace, TwelveDecadesOfGain) {
  for (const Named& l : Loops()) {
    RootLocusOptions o;
    o.gain_min = 1e-6;
    o.gain_max = 1e6;
    const RootLocusResult r = RootLocus(l.g, o);
    for (const auto& b : r.branches) {
      if (b.front().gain == 0.0) continue;
      EXPECT_GE(b.front().gain, 1e-6) << l.name;
      EXPECT_LE(b.back().gain, 1e6) << l.name;
    }
    // Every branch that exists over the whole range starts at 1e-6 and stops at 1e6 exactly.
    int full = 0;
    for (std::size_t b = 0; b < r.branches.size(); ++b) {
      if (r.branches[b].front().gain == 1e-6 && r.branches[b].back().gain == 1e6) ++full;
    }
    const auto escaped =
        std::count_if(r.branch_ends.begin(), r.branch_ends.end(),
                      [](const BranchEnd& e) { return e.kind == BranchEnd::Kind::kInfinity; });
    EXPECT_EQ(full, static_cast<long>(r.poles.size()) - escaped) << l.name;
    ExpectOnLocus(l.name, l.g, r, 1e-9L);
  }
}

TEST(RootLocusTrace, NegativeLocus) {
  for (const Named& l : Loops()) {
    RootLocusOptions o = AllPoints();
    o.negative = true;
    const RootLocusResult r = RootLocus(l.g, o);
    for (const auto& b : r.branches)
      for (const LocusPoint& p : b) EXPECT_LE(p.gain, 0.0) << l.name;
    ExpectOnLocus(l.name, l.g, r, 1e-9L);
    ExpectSeparated(l.name, l.g, r);
    EXPECT_EQ(r.diagnostics.jumps_detected, 0) << l.name;
  }
}

// A fourth-order loop whose trace with loose steps (chord 5%, turns up to 80 degrees, the
// predictor allowed to miss by 100x the step) lands two branches on one root, and with the default
// steps does not (found by a search of loops with one-decimal poles and zeros; the tenth-order
// loop of Loops() did this until session 21's first step after a breakaway point).
TransferFunction LooseJumpLoop() {
  return TransferFunction::FromZpk({-2.5}, {{-2.3, 1.4}, {-2.3, -1.4}, -3.2, -1.0}, 1.0);
}

TEST(RootLocusTrace, JumpsAreDetectedAndRepaired) {
  // The checkpoints must see the jump and the re-trace with tighter steps must repair it.
  const TransferFunction g = LooseJumpLoop();
  const RootLocusResult fine = RootLocus(g, AllPoints());
  EXPECT_EQ(fine.diagnostics.jumps_detected, 0);
  RootLocusOptions o = AllPoints();
  o.chord_tolerance = 0.05;
  o.max_turn_deg = 80.0;
  o.predictor_tolerance = 100.0;
  const RootLocusResult r = RootLocus(g, o);
  EXPECT_GE(r.diagnostics.jumps_detected, 1);
  EXPECT_EQ(r.diagnostics.jumps_repaired, r.diagnostics.jumps_detected);
  EXPECT_EQ(r.diagnostics.discontinuities, 0);
  ExpectOnLocus("loose-jump", g, r, 1e-9L);
  ExpectSeparated("loose-jump", g, r);
}

TEST(RootLocusTrace, WorkBoundStopsTheTraceAndSaysSo) {
  // A small bound on an ordinary loop: the trace stops early, every branch ends "stopped", and
  // what was traced is still on the locus.
  const TransferFunction g = Loops()[7].g;
  RootLocusOptions o;
  o.max_work = 200;
  const RootLocusResult r = RootLocus(g, o);
  const RootLocusDiagnostics& d = r.diagnostics;
  EXPECT_TRUE(d.traced);
  EXPECT_FALSE(d.complete);
  EXPECT_NE(d.why_incomplete.find("work bound of 200"), std::string::npos) << d.why_incomplete;
  // The bound is checked before each unit of work; a full re-solve adds deg D at once.
  EXPECT_LE(d.work, 200 + 2 * static_cast<long>(r.poles.size()));
  int stopped = 0;
  for (const BranchEnd& e : r.branch_ends) stopped += e.kind == BranchEnd::Kind::kStopped;
  EXPECT_GT(stopped, 0);
  ExpectOnLocus("tenth-bounded", g, r, 1e-9L);
}

TEST(RootLocusTrace, PathologicalLoopEndsAtTheWorkBound) {
  // Found by analysis_fuzz (tests/fuzz/regressions/analysis/rlocus-runs-for-minutes): a double
  // complex pole pair at -1e4 +- 6.7e12j (zeta 1.5e-9) next to poles at 0 and -1e-51; the
  // automatic range spans 134 decades and the tracer re-traced the four coincident branches
  // without end. It must now return, say why it is incomplete (the work bound, or the branches
  // it gave up on, which end "stopped"), and keep no point off the locus.
  const Polynomial inner = Asc({44444444444444444444444144.0, 2.0 / 1e-4, 1.0});
  const Polynomial den = (Asc({2.0, 1.0}) + inner * inner * Asc({0.0, 1.0})) * Asc({0.0, 1.0});
  const TransferFunction g(Asc({1.0}), den);
  const RootLocusResult r = RootLocus(g);
  const RootLocusDiagnostics& d = r.diagnostics;
  EXPECT_TRUE(d.traced);
  EXPECT_FALSE(d.complete);
  EXPECT_FALSE(d.why_incomplete.empty());
  int stopped = 0;
  for (const BranchEnd& e : r.branch_ends) stopped += e.kind == BranchEnd::Kind::kStopped;
  EXPECT_GT(stopped, 0);
  EXPECT_LE(d.work, tol::kLocusMaxWork + 2 * static_cast<long>(r.poles.size()));
  EXPECT_LE(d.notes.size(), 60u);  // repeated notes are counted, not repeated
  for (const auto& branch : r.branches)
    for (const LocusPoint& p : branch) {
      EXPECT_TRUE(std::isfinite(p.gain));
      EXPECT_TRUE(std::isfinite(p.s.real()) && std::isfinite(p.s.imag()));
    }
}

}  // namespace
}  // namespace locus
