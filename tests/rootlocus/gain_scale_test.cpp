// Loops whose gain scale lies beyond double precision (issue 24): 1e300/(s + 1e-300) leaves its
// pole at gains near 1e-600 and once hung the tracer (its start gain underflowed to 0, and the
// decade marks from log 0 = -inf never ended). Such loops are refused by name, for the
// automatic range and for a given one; a loop at the edge of the gain limits still traces.
#include <gtest/gtest.h>

#include <string>

#include "locus/core/error.hpp"
#include "locus/core/polynomial.hpp"
#include "locus/core/transfer_function.hpp"
#include "locus/rootlocus/root_locus.hpp"

namespace {

using locus::Polynomial;
using locus::TransferFunction;

// k / (s + p), coefficients in ascending order.
TransferFunction FirstOrder(double k, double p) {
  return TransferFunction(Polynomial::Constant(k), Polynomial::FromAscending({p, 1.0}));
}

std::string Refusal(const TransferFunction& g, const locus::RootLocusOptions& o) {
  try {
    locus::RootLocus(g, o);
  } catch (const locus::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RootLocusGainScale, RefusesLoopsWhoseBranchesMoveOutsideTheGainLimits) {
  // Automatic range: the branch reaches its asymptote near K = 1e-599 (1e-300 / 1e300 times
  // 1/sqrt(end)), below 1e-280.
  std::string why = Refusal(FirstOrder(1e300, 1e-300), {});
  EXPECT_NE(why.find("near K = 1e-599"), std::string::npos) << why;
  EXPECT_NE(why.find("outside the limits of gains"), std::string::npos) << why;
  // ... and K = 1e601 for 1e-300/(s + 1e300), above 1e280.
  why = Refusal(FirstOrder(1e-300, 1e300), {});
  EXPECT_NE(why.find("near K = 1e601"), std::string::npos) << why;
  // A given range: the start of the trace is refused, not underflowed.
  locus::RootLocusOptions given;
  given.gain_max = 10.0;
  why = Refusal(FirstOrder(1e300, 1e-300), given);
  EXPECT_NE(why.find("leave the pole -1e-300"), std::string::npos) << why;
  EXPECT_NE(why.find("below the smallest gain the trace resolves"), std::string::npos) << why;
}

TEST(RootLocusGainScale, ExtremeButRepresentableLoopStillTraces) {
  // 1e100/(s + 1e-100): the branch -1e-100 - 1e100 K leaves its pole near K = 1e-200.
  const locus::RootLocusResult r = locus::RootLocus(FirstOrder(1e100, 1e-100), {});
  ASSERT_EQ(r.branches.size(), 1u);
  ASSERT_FALSE(r.branches[0].empty());
  EXPECT_TRUE(r.diagnostics.traced);
  for (const locus::LocusPoint& p : r.branches[0]) {
    // On the real axis at s = -1e-100 - 1e100 K (relative 1e-9).
    const double want = -1e-100 - 1e100 * p.gain;
    EXPECT_NEAR(p.s.real(), want, 1e-9 * std::abs(want));
    EXPECT_EQ(p.s.imag(), 0.0);
  }
}

}  // namespace
