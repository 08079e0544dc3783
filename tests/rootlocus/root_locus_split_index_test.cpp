// The separation test's index of boxes after splits (root_locus_separate.cpp: a branch's index
// rebuilt after its splits takes over the boxes of the steps the splits left alone, the
// checkpoint certificate's test of every pair of discs at once): on pole loops whose branches
// crowd (lightly damped pairs close in frequency, split many times), every step of every branch
// is shorter than kSeparation (0.8) times the distance from its first point to the nearest other
// root of D + K N at its gain (Polynomial::Roots on the expanded polynomial), and every
// checkpoint is certified.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include "locus/core/polynomial.hpp"
#include "locus/core/transfer_function.hpp"
#include "locus/rootlocus/root_locus.hpp"
#include "locus_step_separation.hpp"
#include "peer_pole_loops.hpp"

namespace locus {
namespace {

using testing::DampedPair;
using testing::PolePairLoop;

// `pairs` lightly damped pairs from 1 to w_max rad/s (geometric), damping from z0 up by dz,
// an integrator and a real pole at -2 w_max; unit DC gain of the pairs times `k`.
PolePairLoop Crowded(int pairs, double w_max, double z0, double dz, double k) {
  PolePairLoop l{{0.0, -2.0 * w_max}, k * 2.0 * w_max};
  for (int i = 0; i < pairs; ++i) {
    const double w = std::pow(w_max, static_cast<double>(i) / (pairs - 1));
    for (const auto& p : DampedPair(w, z0 + dz * i)) l.poles.push_back(p);
    l.gain *= w * w;
  }
  return l;
}

void CheckSeparated(const PolePairLoop& l) {
  RootLocusOptions o;
  o.keep_all_points = true;  // consecutive output points are consecutive steps
  const RootLocusResult r = RootLocus(TransferFunction::FromZpk({}, l.poles, l.gain), o);
  const RootLocusDiagnostics& d = r.diagnostics;
  ASSERT_TRUE(d.complete) << d.why_incomplete;
  EXPECT_EQ(d.certified, d.checkpoints);
  EXPECT_EQ(d.discontinuities, 0);
  const int steps = testing::ExpectStepsSeparated(l, r);
  EXPECT_GT(steps, 100);
}

TEST(RootLocusSplitIndex, EightPairsWithinOneOctaveStaySeparated) {
  CheckSeparated(Crowded(8, 2.0, 0.02, 0.005, 1.0));
}

TEST(RootLocusSplitIndex, TwelvePairsOverOneDecadeStaySeparated) {
  CheckSeparated(Crowded(12, 10.0, 0.03, 0.01, 0.5));
}

}  // namespace
}  // namespace locus
