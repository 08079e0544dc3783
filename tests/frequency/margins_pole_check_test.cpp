// The closed-loop-pole second opinion of Margins (lib/frequency/src/margins.cpp, PoleCheck): its
// closed-loop polynomial D(s) Q(T s) + N(s) P(T s) is formed without the polynomial operators'
// temporaries, and must be exactly the polynomial those operators give (the poles are then the
// same doubles as Polynomial::Roots from the same starting points); and the poles against closed
// forms: 6/(s (s+1)(s+2)) closes on (s + 3)(s^2 + 2), 8/(s (s+1)(s+4)(s+5)) on two pairs
// s = (-5 +- sqrt(17 -+ 8 j)) / 2.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "locus/core/transfer_function.hpp"
#include "locus/delay/pade.hpp"
#include "locus/frequency/frequency.hpp"
#include "locus/frequency/margins.hpp"

namespace {

using locus::Complex;
using locus::Polynomial;
using locus::TransferFunction;

// The second opinion recomputed with the operators, from the report's model and starting points
// as PoleCheck takes them (the open-loop poles, then the Pade poles over T).
std::vector<Complex> OperatorPoles(const TransferFunction& g, const std::string& model) {
  Polynomial cl;
  std::vector<Complex> starts = locus::FrequencyEvaluator(g).Poles();
  if (model == "rational") {
    cl = g.Den() + g.Num();
  } else {
    const locus::PadeApproximant unit = locus::Pade(1.0, std::stoi(model.substr(5)));
    cl = g.Den() * unit.den.Scaled(g.Delay()) + g.Num() * unit.num.Scaled(g.Delay());
    for (const Complex& p : unit.poles) starts.push_back(p / g.Delay());
  }
  locus::RootsOptions o;
  o.leading_trim = 0.0;
  o.starting_points = starts;
  return cl.Roots(o).All();
}

TEST(MarginsPoleCheck, SamePolesAsTheOperatorsGive) {
  const std::vector<TransferFunction> loops = {
      TransferFunction::FromZpk({-5.0}, {0.0, -0.43, {-9.4, 32.8}, {-9.4, -32.8}}, 120.0, 0.5),
      TransferFunction::FromZpk({}, {0.0, -1.0, -2.0}, 1.0, 0.3),
      TransferFunction::FromZpk({-1.0}, {-0.2, {-1.0, 4.0}, {-1.0, -4.0}, -8.0}, 30.0, 0.05),
      TransferFunction::FromZpk({}, {0.0, -1.0, -2.0, {-0.3, 2.0}, {-0.3, -2.0}}, 2.0),
      TransferFunction::FromZpk({-3.0, -0.5}, {0.0, 0.0, -10.0, -20.0}, 40.0, 0.02)};
  for (const TransferFunction& g : loops) {
    const locus::MarginReport r = locus::Margins(g);
    ASSERT_TRUE(r.closed_loop_poles.computed) << r.closed_loop_poles.reason;
    const std::vector<Complex> want = OperatorPoles(g, r.closed_loop_poles.model);
    ASSERT_EQ(r.closed_loop_poles.poles.size(), want.size()) << r.closed_loop_poles.model;
    for (std::size_t i = 0; i < want.size(); ++i) {
      EXPECT_EQ(r.closed_loop_poles.poles[i], want[i]) << r.closed_loop_poles.model << " " << i;
    }
  }
}

TEST(MarginsPoleCheck, ClosedForms) {
  {
    const locus::MarginReport r =
        locus::Margins(TransferFunction::FromZpk({}, {0.0, -1.0, -2.0}, 6.0));
    const std::vector<Complex> want = {-3.0, {0.0, std::sqrt(2.0)}, {0.0, -std::sqrt(2.0)}};
    ASSERT_EQ(r.closed_loop_poles.poles.size(), 3u);
    for (const Complex& w : want) {
      double best = INFINITY;
      for (const Complex& p : r.closed_loop_poles.poles) best = std::min(best, std::abs(p - w));
      EXPECT_LT(best, 1e-14 * std::abs(w)) << w;
    }
    EXPECT_EQ(r.closed_loop_poles.on_axis, 2);  // the marginal gain: GM = 1
  }
  {
    const locus::MarginReport r =
        locus::Margins(TransferFunction::FromZpk({}, {0.0, -1.0, -4.0, -5.0}, 8.0));
    ASSERT_EQ(r.closed_loop_poles.poles.size(), 4u);
    for (const Complex u : {Complex(-2.0, 2.0), Complex(-2.0, -2.0)}) {
      const Complex w = std::sqrt(25.0 + 4.0 * u);
      for (const Complex s : {(-5.0 + w) / 2.0, (-5.0 - w) / 2.0}) {
        double best = INFINITY;
        for (const Complex& p : r.closed_loop_poles.poles) best = std::min(best, std::abs(p - s));
        EXPECT_LT(best, 1e-14 * std::abs(s)) << s;
      }
    }
    ASSERT_TRUE(r.closed_loop_poles.stable.has_value());
    EXPECT_TRUE(*r.closed_loop_poles.stable);  // Re s = -0.5 (-5 + Re w) < 0 for both pairs
  }
}

}  // namespace
