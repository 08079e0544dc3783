// The crossing search's node store (lib/frequency/src/crossing_nodes): its padded term arrays add
// nothing to the bounds, the phase envelope of a loop whose every term's phase decreases is the
// terms' one, and TermPhaseBracket's bracket of the per-term phase sum between two nodes
// holds the sum, against an independent long-double evaluation of the terms.
// crossing_nodes.hpp's template loop carries `#pragma omp simd` (the library is built with
// -fopenmp-simd, the tests are not): left out here.
#define LOCUS_NO_OMP_SIMD_PRAGMAS
#include "crossing_nodes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "locus/core/transfer_function.hpp"
#include "locus/frequency/frequency.hpp"
#include "loop_factors.hpp"

namespace {

using locus::Complex;
using locus::TransferFunction;
using locus::detail::LoopFactors;
using locus::detail::RootTerm;
using locus::detail::crossing::Envelope;
using locus::detail::crossing::Kind;
using locus::detail::crossing::NodeStore;

constexpr long double kPiL = 3.141592653589793238462643383279502884L;

std::vector<Complex> Pair(double w, double zeta) {
  const Complex p(-zeta * w, w * std::sqrt(1.0 - zeta * zeta));
  return {p, std::conj(p)};
}

// The loops: lightly damped modes (the peer loops' kind, 5, 9 and 29 terms: not multiples of the
// arrays' four lanes), and zeros of both half-planes with poles (terms of both signs and branches).
std::vector<TransferFunction> Loops() {
  std::vector<TransferFunction> out;
  for (int modes : {2, 4, 14}) {
    std::vector<Complex> poles = {0.0, -20.0};
    double k = 30.0;
    for (int i = 0; i < modes; ++i) {
      const double w = 0.5 * std::pow(1000.0, i / (modes - 1.0));
      for (const Complex& p : Pair(w, 0.05 + 0.02 * i)) poles.push_back(p);
      k *= w * w;
    }
    out.push_back(TransferFunction::FromZpk({}, poles, k));
  }
  std::vector<Complex> zeros = {2.0, -0.3};
  for (const Complex& z : Pair(4.0, -0.2)) zeros.push_back(z);
  std::vector<Complex> poles = {-1.0, -50.0};
  for (const Complex& p : Pair(0.7, 0.02)) poles.push_back(p);
  for (const Complex& p : Pair(9.0, 0.3)) poles.push_back(p);
  out.push_back(TransferFunction::FromZpk(zeros, poles, 3.0));
  return out;
}

// The signed term phase of loop_factors.hpp (theta's branch), in long double.
long double TermPhaseL(const RootTerm& t, long double w) {
  const long double x = w - t.im;
  if (t.re < 0.0) return std::atan(x / -static_cast<long double>(t.re));
  return t.branch - std::atan(x / static_cast<long double>(t.re));
}

long double PhaseSumL(const LoopFactors& f, long double w) {
  long double s = 0.0L;
  for (const RootTerm& t : f.terms) s += t.sign * TermPhaseL(t, w);
  return s;
}

// Nodes at log-spaced frequencies and at every Im r > 0, ascending.
std::vector<double> NodeFrequencies(const LoopFactors& f) {
  std::vector<double> w;
  for (int i = 0; i <= 40; ++i) w.push_back(1e-3 * std::pow(10.0, i / 8.0));
  for (const RootTerm& t : f.terms) {
    if (t.im > 0.0) w.push_back(t.im);
  }
  std::sort(w.begin(), w.end());
  w.erase(std::unique(w.begin(), w.end()), w.end());
  return w;
}

TEST(CrossingNodes, PaddedTermsAddNothingToTheBounds) {
  for (const TransferFunction& g : Loops()) {
    const locus::FrequencyEvaluator ev(g);
    const LoopFactors& f = locus::detail::FactorsAccess::Of(ev);
    ASSERT_NE(f.terms.size() % NodeStore::kLanes, 0u);  // the padding is exercised
    const bool all_decreasing = std::all_of(f.terms.begin(), f.terms.end(),
                                            [](const RootTerm& t) { return t.sign * t.re > 0.0; });
    NodeStore nodes(ev);
    const std::vector<double> w = NodeFrequencies(f);
    for (double x : w) nodes.Add(x, 0);
    for (std::size_t i = 0; i + 1 < w.size(); ++i) {
      const int a = static_cast<int>(i);
      const int b = a + 1;
      // The bounds over the padded arrays and over the terms alone (the skipping overload
      // loops over the terms only): the same up to the order of the sums.
      for (Kind kind : {Kind::kGain, Kind::kPhase}) {
        const Envelope all = nodes.Bounds(kind, a, b);
        const Envelope terms = nodes.Bounds(kind, a, b, [](int) { return false; });
        EXPECT_NEAR(all.up, terms.up, 1e-12 * (1.0 + terms.up));
        EXPECT_NEAR(all.down, terms.down, 1e-12 * (1.0 + terms.down));
        if (kind == Kind::kPhase && all_decreasing) {
          // Every term's phase decreases (poles left of the axis): the envelope from the nodes'
          // values alone, with the derivative's sign (the terms' own bound confirms it).
          EXPECT_EQ(all.up, 0.0);
          EXPECT_LT(all.dmax, 0.0);
          EXPECT_LT(terms.dmax, 0.0);
          EXPECT_LE(all.dmin, terms.dmin);
        } else if (kind == Kind::kPhase) {
          EXPECT_NEAR(all.dmin, terms.dmin, 1e-12 * (1.0 + std::abs(terms.dmin)));
          EXPECT_NEAR(all.dmax, terms.dmax, 1e-12 * (1.0 + std::abs(terms.dmax)));
        } else {
          // The gain bound adds the derivative extremes inside the interval (Im r +- |Re r|),
          // which the skipping overload does not: it can only be wider.
          EXPECT_LE(all.dmin, terms.dmin + 1e-12 * (1.0 + std::abs(terms.dmin)));
          EXPECT_GE(all.dmax, terms.dmax - 1e-12 * (1.0 + std::abs(terms.dmax)));
        }
      }
      // The node's phase is the per-term sum with the constant parts (no origin term but the
      // first loops' pole at 0, and the gain's sign): against long double.
      const long double c = (f.gain < 0.0 ? kPiL : 0.0L) + 0.5L * kPiL * f.OriginOrder();
      EXPECT_NEAR(nodes.Phase(a), static_cast<double>(c + PhaseSumL(f, w[i])), 1e-12);
    }
  }
}

TEST(CrossingNodes, TermPhaseBracketHoldsThePhaseSum) {
  int bracketed = 0;
  int tried = 0;
  for (const TransferFunction& g : Loops()) {
    const locus::FrequencyEvaluator ev(g);
    const LoopFactors& f = locus::detail::FactorsAccess::Of(ev);
    NodeStore nodes(ev);
    const std::vector<double> w = NodeFrequencies(f);
    for (double x : w) nodes.Add(x, 0);
    for (std::size_t i = 0; i + 1 < w.size(); ++i) {
      const int a = static_cast<int>(i);
      const int b = a + 1;
      for (int k = 0; k <= 8; ++k) {
        // Both ends and points between, in ln w.
        const double x = std::exp(std::log(w[i]) + (std::log(w[i + 1]) - std::log(w[i])) * k / 8);
        const double at = std::clamp(x, w[i], w[i + 1]);
        double lo = 0.0;
        double hi = 0.0;
        ++tried;
        if (!nodes.TermPhaseBracket(a, b, at, &lo, &hi)) continue;
        ++bracketed;
        const long double s = PhaseSumL(f, at);
        EXPECT_LE(lo, s) << "w " << at << " in [" << w[i] << ", " << w[i + 1] << "]";
        EXPECT_GE(hi, s) << "w " << at << " in [" << w[i] << ", " << w[i + 1] << "]";
        EXPECT_LT(hi - lo, std::numbers::pi);
      }
      // Outside the nodes' interval there is no bracket.
      double lo = 0.0;
      double hi = 0.0;
      EXPECT_FALSE(nodes.TermPhaseBracket(a, b, 2.0 * w[i + 1], &lo, &hi));
    }
  }
  // Most intervals are bracketed (a few terms evaluated at w at most).
  EXPECT_GT(bracketed, tried * 9 / 10);
}

// Where the nodes' rows alone give a spread above pi (a lightly damped pair between them: the
// phase falls by about pi across it) the bracket evaluates that pair's terms at w and holds.
TEST(CrossingNodes, TermPhaseBracketAcrossAResonance) {
  const TransferFunction g =
      TransferFunction::FromZpk({}, {Pair(1.0, 0.001)[0], Pair(1.0, 0.001)[1], -0.1, -10.0}, 10.0);
  const locus::FrequencyEvaluator ev(g);
  const LoopFactors& f = locus::detail::FactorsAccess::Of(ev);
  NodeStore nodes(ev);
  const int a = nodes.Add(0.5, 0);
  const int b = nodes.Add(2.0, 0);
  EXPECT_GT(nodes.Phase(a) - nodes.Phase(b), std::numbers::pi);  // no bracket from the ends
  for (double at : {0.5, 0.9, 0.999, 1.0, 1.0005, 1.01, 1.5, 2.0}) {
    double lo = 0.0;
    double hi = 0.0;
    ASSERT_TRUE(nodes.TermPhaseBracket(a, b, at, &lo, &hi)) << at;
    const long double s = PhaseSumL(f, at);
    EXPECT_LE(lo, s) << at;
    EXPECT_GE(hi, s) << at;
    EXPECT_LT(hi - lo, std::numbers::pi);
  }
}

}  // namespace
