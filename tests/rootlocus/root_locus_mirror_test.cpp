// Mirror tracing (root_locus_mirror.cpp): of each conjugate pair of branches only the upper one
// is traced and the lower one is its mirror image. On pole loops with conjugate poles, a real
// breakaway point where two real branches leave the axis, and a break-in where a pair comes back
// to it, every stretch of a branch off the real axis has a partner stretch on another branch with
// the same gains and exactly conjugate points, and every point of those stretches is a root of
// D + K N to within the tracer's accuracy (a Newton step in long double arithmetic, independent of
// the tracer's evaluation), every checkpoint certified. (Branches leaving conjugate poles often
// came out exact mirrors when each was traced on its own; at the complex breakaway points below
// the two ways out are a tie, which the two sides broke differently.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <string>
#include <vector>

#include "locus/core/transfer_function.hpp"
#include "locus/rootlocus/root_locus.hpp"
#include "peer_pole_loops.hpp"

namespace locus {
namespace {

using testing::DampedPair;
using C = std::complex<long double>;

struct Zpk {
  std::vector<std::complex<double>> zeros, poles;
  double gain = 1.0;
};

// The Newton step |f / f'| of f = D + K N (D = prod (s - p), N = gain prod (s - z)) at s, in long
// double: about the distance from s to the root of f nearest it.
long double NewtonStep(const Zpk& l, double k, std::complex<double> s) {
  const C z(s.real(), s.imag());
  C d = 1.0L, dd = 0.0L, n = static_cast<long double>(k) * l.gain, nd = 0.0L;
  for (const auto& p : l.poles) {
    const C u = z - C(p.real(), p.imag());
    dd = dd * u + d;
    d *= u;
  }
  for (const auto& q : l.zeros) {
    const C u = z - C(q.real(), q.imag());
    nd = nd * u + n;
    n *= u;
  }
  return std::abs((d + n) / (dd + nd));
}

// The stretches of a branch off the real axis: maximal runs of points with Im s != 0.
std::vector<std::vector<LocusPoint>> OffAxis(const std::vector<LocusPoint>& branch) {
  std::vector<std::vector<LocusPoint>> runs;
  bool in = false;
  for (const LocusPoint& p : branch) {
    if (p.s.imag() == 0.0) {
      in = false;
      continue;
    }
    if (!in) runs.emplace_back();
    in = true;
    runs.back().push_back(p);
  }
  return runs;
}

bool Mirrored(const std::vector<LocusPoint>& a, const std::vector<LocusPoint>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a[k].gain != b[k].gain || a[k].s.real() != b[k].s.real() || a[k].s.imag() != -b[k].s.imag())
      return false;
  }
  return true;
}

// Checks the locus of l; returns the number of off-axis stretches that have a mirrored partner.
int CheckMirrored(const Zpk& l, const std::string& name) {
  RootLocusOptions o;
  o.keep_all_points = true;
  const RootLocusResult r = RootLocus(TransferFunction::FromZpk(l.zeros, l.poles, l.gain), o);
  const RootLocusDiagnostics& d = r.diagnostics;
  EXPECT_TRUE(d.complete) << name << ": " << d.why_incomplete;
  EXPECT_EQ(d.certified, d.checkpoints) << name;
  EXPECT_EQ(d.discontinuities, 0) << name;
  std::vector<std::vector<LocusPoint>> runs;
  std::vector<std::size_t> owner;
  for (std::size_t i = 0; i < r.branches.size(); ++i) {
    for (auto& run : OffAxis(r.branches[i])) {
      runs.push_back(std::move(run));
      owner.push_back(i);
    }
  }
  int paired = 0;
  for (std::size_t a = 0; a < runs.size(); ++a) {
    bool found = false;
    for (std::size_t b = 0; b < runs.size() && !found; ++b)
      found = owner[a] != owner[b] && Mirrored(runs[a], runs[b]);
    EXPECT_TRUE(found) << name << ": branch " << owner[a]
                       << "'s stretch off the axis from K = " << runs[a].front().gain
                       << " has no mirrored partner";
    paired += found ? 1 : 0;
    for (const LocusPoint& p : runs[a]) {
      // A start pole, or a breakaway point (a multiple root: no Newton step measures it).
      const bool special = std::any_of(r.breakaway.begin(), r.breakaway.end(),
                                       [&](const BreakawayPoint& b) { return b.s == p.s; });
      if (p.gain == 0.0 || special) continue;
      // About the distance to the nearest root: within the chord tolerance's scale of it.
      EXPECT_LE(NewtonStep(l, p.gain, p.s), 1e-9L * std::max(1.0, std::abs(p.s)))
          << name << ": K = " << p.gain << ", s = " << p.s.real() << " + " << p.s.imag() << "j";
    }
  }
  return paired;
}

Zpk Poles(const testing::PolePairLoop& l) {
  return {{}, l.poles, l.gain};
}

TEST(RootLocusMirror, PeerOrder10BranchesComeInExactMirrorPairs) {
  EXPECT_GE(CheckMirrored(Poles(testing::PeerOrder10()), "order 10"), 6);
}

TEST(RootLocusMirror, PeerOrder30BranchesComeInExactMirrorPairs) {
  EXPECT_GE(CheckMirrored(Poles(testing::PeerOrder30()), "order 30"), 28);
}

TEST(RootLocusMirror, RealBreakawayAndBreakInArePaired) {
  // 1/(s (s+1) (s+2)): the branches from 0 and -1 meet at -0.42 and leave it as a pair.
  EXPECT_EQ(CheckMirrored({{}, {0.0, -1.0, -2.0}, 1.0}, "third order"), 2);
  // (s+2)/(s^2+2s+2): the pair from -1 +- j comes back to the axis at -2 - sqrt(2) (break-in),
  // where it becomes two real branches.
  EXPECT_EQ(
      CheckMirrored({{-2.0}, DampedPair(std::sqrt(2.0), 1.0 / std::sqrt(2.0)), 1.0}, "break-in"),
      2);
  // 1/(s (s+4) (s^2+4s+20)): the branches from 0 and -4 leave the axis at -2 (K = 64) and meet
  // those from -2 +- 4j at the complex breakaway points -2 +- 2.449j (K = 100), where the four
  // branches leave again as two pairs.
  EXPECT_EQ(CheckMirrored({{}, {0.0, -4.0, {-2.0, 4.0}, {-2.0, -4.0}}, 1.0}, "complex breakaway"),
            4);
}

}  // namespace
}  // namespace locus
