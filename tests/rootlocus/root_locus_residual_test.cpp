// RootLocusDiagnostics::max_residual and rounding_limited, checked against a long-double
// evaluation of D + K N at every traced point of the peer benchmark's order-10 and order-30
// loops. Next to a pole at a small gain the double nearest a branch's root can be the pole itself
// (the branch has not moved by an ulp): D is then 0 and |D + K N| / (|D| + |K N|) is 1 whatever
// the root. The tracer accepts such a point as a root to within its own rounding; it is counted
// in rounding_limited and left out of max_residual (which reported 1 for the order-30 locus).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <vector>

#include "locus/core/transfer_function.hpp"
#include "locus/rootlocus/root_locus.hpp"
#include "peer_pole_loops.hpp"

namespace locus {
namespace {

using Loop = testing::PolePairLoop;
using testing::PeerOrder10;
using testing::PeerOrder30;

void CheckResiduals(const Loop& l, bool expect_rounding) {
  RootLocusOptions o;
  o.keep_all_points = true;  // every traced point is an output point
  const RootLocusResult r = RootLocus(TransferFunction::FromZpk({}, l.poles, l.gain), o);
  const RootLocusDiagnostics& d = r.diagnostics;
  ASSERT_TRUE(d.complete) << d.why_incomplete;
  EXPECT_EQ(d.discontinuities, 0);  // every point from the corrector
  // The smallest non-zero modulus of a pole: the floor of the local scale.
  double floor = std::numeric_limits<double>::infinity();
  for (Complex p : l.poles)
    if (std::abs(p) > 0.0) floor = std::min(floor, std::abs(p));
  const long double tol = o.residual_tolerance;
  int above = 0, clearly_above = 0, points = 0;
  long double worst_rest = 0.0L;  // the largest residual of the points at or below 2 tol
  for (const auto& branch : r.branches) {
    for (const LocusPoint& p : branch) {
      if (p.gain == 0.0) continue;  // the start pole (not a traced point)
      bool special = false;
      for (const BreakawayPoint& b : r.breakaway) special = special || p.s == b.s;
      if (special) continue;
      ++points;
      const testing::LongDoubleCheck c = testing::EvaluateLongDouble(l, p.gain, p.s);
      const long double local = std::max(std::abs(p.s), floor);
      if (c.residual > 0.5L * tol) {
        // Above the tolerance (up to the rounding of the tracer's double evaluation): a root to
        // within the rounding of s, the tracer's rule 8 eps local (with 2x for its derivative
        // from the last iterate).
        ++above;
        EXPECT_LE(c.step, 16.0L * std::numeric_limits<double>::epsilon() * local)
            << "K = " << p.gain << ", s = " << p.s << ": residual "
            << static_cast<double>(c.residual) << " and not a root to within rounding";
      }
      if (c.residual > 2.0L * tol) {
        ++clearly_above;
      } else {
        worst_rest = std::max(worst_rest, c.residual);
      }
    }
  }
  EXPECT_GT(points, 0);
  // Every point the diagnostic keeps is within the tolerance, and the ones it leaves out are
  // those whose residual is above it.
  EXPECT_LE(d.max_residual, o.residual_tolerance);
  EXPECT_LE(static_cast<double>(worst_rest), 2.0 * o.residual_tolerance);
  EXPECT_GE(d.rounding_limited, clearly_above);
  EXPECT_LE(d.rounding_limited, above);
  if (expect_rounding) {
    EXPECT_GT(clearly_above, 0);
  }
}

TEST(RootLocusResidual, Order30PointsOnTheirPoleAreCountedApart) {
  // Its branches from the poles near 500 rad/s sit on the pole to the last bit for decades of
  // gain (the start gain is set by the breakaway next to the origin).
  CheckResiduals(PeerOrder30(), true);
}

TEST(RootLocusResidual, Order10) {
  CheckResiduals(PeerOrder10(), false);
}

}  // namespace
}  // namespace locus
