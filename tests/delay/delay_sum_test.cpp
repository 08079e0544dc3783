// DelaySum: sums of rational terms with different delays, against direct complex arithmetic.
#include "locus/delay/delay_sum.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "locus/core/error.hpp"
#include "locus/delay/tolerances.hpp"

namespace locus {
namespace {

using C = std::complex<double>;

Polynomial Asc(std::vector<double> a) {
  return Polynomial::FromAscending(std::move(a));
}
double RelErr(C got, C want) {
  return std::abs(got - want) / std::abs(want);
}

// G = [ (1 + 2 s) + 3 s exp(-0.2 s) ] / (s^2 + s + 4)
DelaySum Example() {
  return DelaySum({{Asc({1.0, 2.0}), 0.0}, {Asc({0.0, 3.0}), 0.2}}, Asc({4.0, 1.0, 1.0}));
}
C ExampleDirect(C s) {
  return ((1.0 + 2.0 * s) + 3.0 * s * std::exp(-0.2 * s)) / (s * s + s + 4.0);
}

TEST(DelaySum, EvaluatesExactly) {
  const DelaySum g = Example();
  ASSERT_EQ(g.TermCount(), 2u);
  EXPECT_FALSE(g.HasSingleDelay());
  EXPECT_EQ(g.CommonDelay(), 0.0);
  for (C s : {C(0.0, 0.1), C(0.0, 3.0), C(-1.0, 2.0), C(0.0, 1e3)}) {
    EXPECT_LT(RelErr(g.Evaluate(s), ExampleDirect(s)), 1e-14) << s;
  }
  EXPECT_LT(RelErr(g.FrequencyResponse(2.5), ExampleDirect(C(0.0, 2.5))), 1e-14);
}

TEST(DelaySum, SortsMergesAndDropsZeroTerms) {
  // Given out of order, with two terms at the same delay and one zero term.
  const DelaySum g(
      {{Asc({0.0, 3.0}), 0.2}, {Asc({1.0}), 0.0}, {Asc({0.0, 0.0}), 0.5}, {Asc({0.0, 2.0}), 0.0}},
      Asc({4.0, 1.0, 1.0}));
  ASSERT_EQ(g.TermCount(), 2u);
  EXPECT_EQ(g.Delays(), (std::vector<double>{0.0, 0.2}));
  EXPECT_EQ(g.Numerators()[0].num, Asc({1.0, 2.0}));
  EXPECT_LT(RelErr(g.Evaluate(C(0.3, 1.1)), ExampleDirect(C(0.3, 1.1))), 1e-14);
  // Terms that cancel vanish: the sum is zero.
  const DelaySum zero({{Asc({1.0}), 0.1}, {Asc({-1.0}), 0.1}}, Asc({1.0}));
  EXPECT_TRUE(zero.IsZero());
  EXPECT_EQ(zero.Evaluate(C(0.0, 1.0)), C(0.0, 0.0));
  EXPECT_EQ(zero.ToTransferFunction().Num().IsZero(), true);
}

TEST(DelaySum, MergesDelaysThatAgreeToRounding) {
  // 0.1 + 0.2 != 0.3 in binary floating point; they are one delay (tol::kDelayMatch).
  ASSERT_NE(0.1 + 0.2, 0.3);
  const DelaySum g({{Asc({1.0}), 0.1 + 0.2}, {Asc({2.0}), 0.3}}, Asc({1.0, 1.0}));
  EXPECT_EQ(g.TermCount(), 1u);
  EXPECT_EQ(g.CommonDelay(), 0.3);  // the smaller one is kept
  EXPECT_EQ(g.Numerators()[0].num, Asc({3.0}));
  // Delays 1e-7 apart stay two terms.
  const DelaySum h({{Asc({1.0}), 0.3}, {Asc({2.0}), 0.3 + 1e-7}}, Asc({1.0}));
  EXPECT_EQ(h.TermCount(), 2u);
}

TEST(DelaySum, SingleDelayRoundTrip) {
  const TransferFunction g(Asc({2.0, 1.0}), Asc({3.0, 0.0, 1.0}), 0.7);
  const DelaySum d(g);
  EXPECT_TRUE(d.HasSingleDelay());
  EXPECT_EQ(d.CommonDelay(), 0.7);
  const TransferFunction back = d.ToTransferFunction();
  EXPECT_EQ(back.Num(), g.Num());
  EXPECT_EQ(back.Den(), g.Den());
  EXPECT_EQ(back.Delay(), 0.7);
  // The Pade form keeping the common delay is the function itself.
  const TransferFunction kept = d.ToPadeKeepingCommonDelay(3);
  EXPECT_EQ(kept.Delay(), 0.7);
  EXPECT_EQ(kept.Num(), g.Num());
}

TEST(DelaySum, TwoDelaysAreNotOneTransferFunction) {
  EXPECT_THROW(Example().ToTransferFunction(), InputError);
}

TEST(DelaySum, PadeConverges) {
  // Only the 0.2 s delay is approximated; at w = 2, x = 0.4: errors fall by > 100 per order.
  const DelaySum g = Example();
  const C exact = ExampleDirect(C(0.0, 2.0));
  double previous = 1.0;
  for (int n = 1; n <= 5; ++n) {
    const TransferFunction r = g.ToPade(n);
    EXPECT_FALSE(r.HasDelay());
    // Common denominator: D times the order-n Pade denominator.
    EXPECT_EQ(r.Den().Degree(), 2 + n);
    const double err = RelErr(r.FrequencyResponse(2.0), exact);
    EXPECT_LT(err, previous / 100.0) << n;
    previous = err;
  }
  EXPECT_LT(previous, 1e-12);
  EXPECT_THROW(g.ToPade(0), InputError);
}

TEST(DelaySum, PadeKeepingCommonDelay) {
  // exp(-0.5 s) [ 1 + s exp(-0.3 s) ] / (s + 1): the 0.5 s stays exact.
  const DelaySum g({{Asc({1.0}), 0.5}, {Asc({0.0, 1.0}), 0.8}}, Asc({1.0, 1.0}));
  EXPECT_EQ(g.CommonDelay(), 0.5);
  const TransferFunction r = g.ToPadeKeepingCommonDelay(6);
  EXPECT_EQ(r.Delay(), 0.5);
  const C s(0.0, 1.5);
  const C exact = std::exp(-0.5 * s) * (1.0 + s * std::exp(-0.3 * s)) / (s + 1.0);
  EXPECT_LT(RelErr(r.FrequencyResponse(1.5), exact), 1e-12);
  EXPECT_LT(RelErr(g.FrequencyResponse(1.5), exact), 1e-14);
}

TEST(DelaySum, Algebra) {
  const DelaySum a = Example();
  const TransferFunction g(Asc({1.0}), Asc({0.0, 1.0}), 0.1);  // exp(-0.1 s)/s
  const C s(0.2, 0.9);
  const C gs = std::exp(-0.1 * s) / s;
  EXPECT_LT(RelErr((a * g).Evaluate(s), ExampleDirect(s) * gs), 1e-14);
  EXPECT_LT(RelErr((g * a).Evaluate(s), ExampleDirect(s) * gs), 1e-14);
  EXPECT_EQ((a * g).Delays(), (std::vector<double>{0.1, 0.1 + 0.2}));
  EXPECT_LT(RelErr((a + a).Evaluate(s), 2.0 * ExampleDirect(s)), 1e-14);
  EXPECT_EQ((a + a).Den(), a.Den());  // equal denominators are not multiplied
  EXPECT_LT(RelErr((a + DelaySum(g)).Evaluate(s), ExampleDirect(s) + gs), 1e-14);
  EXPECT_LT(RelErr((a * a).Evaluate(s), ExampleDirect(s) * ExampleDirect(s)), 1e-13);
  EXPECT_EQ((a * a).TermCount(), 3u);  // delays 0, 0.2, 0.4
  EXPECT_LT(RelErr(a.Scaled(-2.5).Evaluate(s), -2.5 * ExampleDirect(s)), 1e-14);
  EXPECT_TRUE(a.Scaled(0.0).IsZero());
  EXPECT_TRUE((DelaySum() + DelaySum()).IsZero());
}

TEST(DelaySum, CancelCommonPowersOfS) {
  // [s^2 exp(-0.1 s) + 2 s^3 exp(-0.4 s)] / (s^2 + s^3): s^2 divides everything.
  const DelaySum g({{Asc({0.0, 0.0, 1.0}), 0.1}, {Asc({0.0, 0.0, 0.0, 2.0}), 0.4}},
                   Asc({0.0, 0.0, 1.0, 1.0}));
  int m = -1;
  const DelaySum r = g.CancelCommonPowersOfS(&m);
  EXPECT_EQ(m, 2);
  EXPECT_EQ(r.Den(), Asc({1.0, 1.0}));
  EXPECT_EQ(r.Numerators()[1].num, Asc({0.0, 2.0}));
  const C s(0.0, 0.7);
  EXPECT_LT(RelErr(r.Evaluate(s), g.Evaluate(s)), 1e-14);
  // Nothing to cancel: m = 0 and the sum unchanged.
  Example().CancelCommonPowersOfS(&m);
  EXPECT_EQ(m, 0);
}

TEST(DelaySum, RefusesBadInput) {
  EXPECT_THROW(DelaySum({{Asc({1.0}), -0.1}}, Asc({1.0})), InputError);
  EXPECT_THROW(DelaySum({{Asc({1.0}), INFINITY}}, Asc({1.0})), InputError);
  EXPECT_THROW(DelaySum({{Asc({1.0}), 0.0}}, Polynomial()), InputError);
}

}  // namespace
}  // namespace locus
