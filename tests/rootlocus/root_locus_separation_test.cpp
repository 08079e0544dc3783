// What the tracer's verification guarantees, checked from its output against an independent
// root finder (Polynomial::Roots on the expanded D + K N) and a long-double Newton step, on the
// peer benchmark's order-10 and order-30 loops (lightly damped pairs over one and three
// decades): every checkpoint certified, every gain mark on a root of D + K N, and every step of a
// branch shorter than kSeparation (0.8) times the distance from its first point to the nearest
// other root at its gain (the separation test of root_locus_separate.cpp, which the slabs of
// gain must not weaken).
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

using Loop = testing::PolePairLoop;
using testing::PeerOrder10;
using testing::PeerOrder30;

// The Newton step |f / f'| of f = D + K N at s, in long double (peer_pole_loops.hpp).
double NewtonStep(const Loop& l, double k, Complex s) {
  return static_cast<double>(testing::EvaluateLongDouble(l, k, s).step);
}

void CheckLocus(const Loop& l, int stride) {
  RootLocusOptions o;
  o.keep_all_points = true;  // consecutive output points are consecutive steps
  const TransferFunction g = TransferFunction::FromZpk({}, l.poles, l.gain);
  const RootLocusResult r = RootLocus(g, o);
  const RootLocusDiagnostics& d = r.diagnostics;
  ASSERT_TRUE(d.complete) << d.why_incomplete;
  EXPECT_EQ(d.certified, d.checkpoints);
  EXPECT_EQ(d.discontinuities, 0);
  EXPECT_LT(d.max_match_distance, 1e-10);
  int marks = 0;
  for (const auto& branch : r.gain_marks) {
    for (const LocusPoint& m : branch) {
      EXPECT_LT(NewtonStep(l, m.gain, m.s), 1e-13 * std::max(1.0, std::abs(m.s)))
          << "mark K = " << m.gain << ", s = " << m.s;
      ++marks;
    }
  }
  EXPECT_GT(marks, 0);
  const int steps = testing::ExpectStepsSeparated(l, r, stride);
  EXPECT_GT(steps, 0);
}

TEST(RootLocusSeparation, Order10StepsShorterThanTheDistanceToTheNextBranch) {
  CheckLocus(PeerOrder10(), 1);
}

TEST(RootLocusSeparation, Order30StepsShorterThanTheDistanceToTheNextBranch) {
  // Every third step (the roots of a degree-30 polynomial at each of 2,452 points cost more
  // than the trace itself).
  CheckLocus(PeerOrder30(), 3);
}

}  // namespace
}  // namespace locus
