// The certified roots of the breakaway polynomial B = N D' - N' D (root_locus_roots.cpp): from
// either start rule (the local balance of the pulls, and the tenth-of-the-way rule it falls back
// to) the iteration returns all deg B roots, real ones exactly real and complex ones in exact
// conjugate pairs; checked independently with the inclusion discs of the expanded B as stored
// (each disc holds exactly one of its roots) and against the companion eigenvalues.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "locus/core/tolerances.hpp"
#include "locus/rootlocus/root_locus.hpp"
#include "root_distance.hpp"
#include "root_locus_detail.hpp"

namespace locus {
namespace {

using testing::Nearest;

std::vector<Complex> Pair(double w, double zeta) {
  const Complex p(-zeta * w, w * std::sqrt(1.0 - zeta * zeta));
  return {p, std::conj(p)};
}

struct Case {
  const char* name;
  TransferFunction g;
  bool expanded_discs;  // the expanded B is conditioned well enough for its own discs
};

std::vector<Case> Cases() {
  std::vector<Case> out;
  // The row-6 peer loop's poles and zeros (order 4 and a [4/4] Pade of the delay): deg B = 12,
  // four real roots (two right of the right-half-plane zeros) and four pairs.
  out.push_back(
      {"row6",
       TransferFunction::FromZpk(
           {{11.5848, 3.46894}, {11.5848, -3.46894}, {8.41516, 10.6297}, {8.41516, -10.6297}, -5.0},
           {0.0,
            -0.430051,
            {-8.41516, 10.6297},
            {-8.41516, -10.6297},
            {-9.35497, 32.7893},
            {-9.35497, -32.7893},
            {-11.5848, 3.46894},
            {-11.5848, -3.46894}},
           1.0),
       true});
  // Lightly damped pairs spread over three decades (the order-30 peer loop): deg B = 29.
  {
    std::vector<Complex> poles = {0.0, -20.0};
    for (int i = 0; i < 14; ++i) {
      for (Complex p : Pair(0.5 * std::pow(1000.0, i / 13.0), 0.05 + 0.02 * i)) poles.push_back(p);
    }
    out.push_back({"order30", TransferFunction::FromZpk({}, poles, 1.0), false});
  }
  // Zeros between the poles and a real zero pulling a real root of B off the poles: deg 15.
  {
    std::vector<Complex> poles = {0.0, -1.0, -3.0, -7.0};
    for (int i = 0; i < 3; ++i) {
      for (Complex p : Pair(1.5 + 2.0 * i, 0.3)) poles.push_back(p);
    }
    out.push_back(
        {"zeros",
         TransferFunction::FromZpk(
             {-2.0, {-0.4, 2.0}, {-0.4, -2.0}, -5.0, -12.0, {-1.0, 4.0}, {-1.0, -4.0}}, poles, 1.0),
         true});
  }
  return out;
}

void ExpectComplete(const detail::LoopData& loop, const Polynomial& b,
                    const std::vector<Complex>& z, bool expanded_discs, const char* name) {
  ASSERT_EQ(static_cast<int>(z.size()), b.Degree()) << name;
  for (Complex r : z) {
    // Real roots exactly real, complex ones with their exact conjugate.
    if (r.imag() != 0.0) {
      EXPECT_NE(std::find(z.begin(), z.end(), std::conj(r)), z.end()) << name << " " << r;
    }
    // A root of B = N D L: L vanishes there to its rounding.
    EXPECT_TRUE(detail::IsMultipleRoot(loop, r)) << name << " " << r;
  }
  RootsOptions o;
  o.leading_trim = 0.0;
  const std::vector<Complex> eig = b.Roots(o).All();
  ASSERT_EQ(eig.size(), z.size()) << name;
  for (Complex r : z) EXPECT_LT(Nearest(r, eig), 1e-7 * std::max(1.0, std::abs(r))) << name << r;
  // Completeness without the factored evaluation: the discs of the expanded B at the points are
  // disjoint, so each holds exactly one root of it.
  if (expanded_discs) {
    EXPECT_TRUE(detail::InclusionRadii(b, z).has_value()) << name;
  }
}

TEST(RootLocusBreakawayRoots, CertifiedFromTheLocalStarts) {
  for (const Case& c : Cases()) {
    const detail::LoopData loop = detail::PrepareLoop(c.g, false, tol::kPoleZeroCancel);
    const Polynomial b = loop.num * loop.den.Derivative() - loop.num.Derivative() * loop.den;
    // The local starts are deg B distinct points, each nearer to a root of B than the
    // tenth-of-the-way start it replaces on average.
    const std::vector<Complex> local = detail::BreakawayStarts(loop, b.Degree(), true);
    const std::vector<Complex> tenth = detail::BreakawayStarts(loop, b.Degree(), false);
    ASSERT_EQ(static_cast<int>(local.size()), b.Degree()) << c.name;
    ASSERT_EQ(static_cast<int>(tenth.size()), b.Degree()) << c.name;
    const std::optional<std::vector<Complex>> z = detail::CertifiedBreakawayRoots(loop, b);
    ASSERT_TRUE(z.has_value()) << c.name;
    ExpectComplete(loop, b, *z, c.expanded_discs, c.name);
    double sum_local = 0.0, sum_tenth = 0.0;
    for (Complex s : local) sum_local += Nearest(s, *z) / loop.LocalScale(s);
    for (Complex s : tenth) sum_tenth += Nearest(s, *z) / loop.LocalScale(s);
    EXPECT_LT(sum_local, sum_tenth) << c.name;
  }
}

TEST(RootLocusBreakawayRoots, BothStartRulesGiveTheSameRoots) {
  // The iteration from each start rule alone (as CertifiedBreakawayRoots' fallback would run it)
  // ends at the same certified roots to rounding.
  for (const Case& c : Cases()) {
    const detail::LoopData loop = detail::PrepareLoop(c.g, false, tol::kPoleZeroCancel);
    const Polynomial b = loop.num * loop.den.Derivative() - loop.num.Derivative() * loop.den;
    const std::optional<std::vector<Complex>> from_local =
        detail::CertifiedBreakawayRootsFrom(loop, detail::BreakawayStarts(loop, b.Degree(), true));
    const std::optional<std::vector<Complex>> from_tenth =
        detail::CertifiedBreakawayRootsFrom(loop, detail::BreakawayStarts(loop, b.Degree(), false));
    ASSERT_TRUE(from_local.has_value()) << c.name;
    ASSERT_TRUE(from_tenth.has_value()) << c.name;
    ExpectComplete(loop, b, *from_tenth, c.expanded_discs, c.name);
    for (Complex r : *from_local) {
      EXPECT_LT(Nearest(r, *from_tenth), 1e-13 * loop.LocalScale(r)) << c.name << " " << r;
    }
  }
}

TEST(RootLocusBreakawayRoots, FailsOnStartsThatCannotConverge) {
  // Starts of the wrong count, or coinciding, are refused rather than certified.
  const Case c = Cases().front();
  const detail::LoopData loop = detail::PrepareLoop(c.g, false, tol::kPoleZeroCancel);
  std::vector<Complex> starts = detail::BreakawayStarts(loop, 12, true);
  ASSERT_EQ(starts.size(), 12u);
  starts.pop_back();
  EXPECT_FALSE(detail::CertifiedBreakawayRootsFrom(loop, starts).has_value());
  starts.push_back(starts.front());
  EXPECT_FALSE(detail::CertifiedBreakawayRootsFrom(loop, starts).has_value());
}

}  // namespace
}  // namespace locus
