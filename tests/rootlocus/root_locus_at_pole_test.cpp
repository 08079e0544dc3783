// Branches that have not moved off their start pole by a representable amount: the factored
// evaluation of D + K N exactly at a root of D (or N), where the log-derivative sums are
// infinite, against the closed-form derivatives; and the order-30 loop of the peer comparison
// (tests/bench/peers_bench.cpp), whose upper branches stay on their poles to the last bit for
// decades of gain, traced completely with every checkpoint certified.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

#include "locus/core/tolerances.hpp"
#include "locus/rootlocus/root_locus.hpp"
#include "root_locus_detail.hpp"

namespace locus {
namespace {

// p'(r) and p''(r) of p = lead prod (s - r_j)^m_j at its root r = factors[i].root, from the
// product formula (m = 1: p' = lead prod_{j != i} (r - r_j)^m_j, p'' = 2 p' sum_{j != i}
// m_j / (r - r_j); m = 2: p' = 0, p'' = 2 lead prod_{j != i}).
void ClosedForm(const detail::Factored& f, std::size_t i, Complex* first, Complex* second) {
  const Complex r = f.factors[i].root;
  Complex rest = f.lead, sum = 0.0;
  for (std::size_t j = 0; j < f.factors.size(); ++j) {
    if (j == i) continue;
    rest *= std::pow(r - f.factors[j].root, f.factors[j].multiplicity);
    sum += static_cast<double>(f.factors[j].multiplicity) / (r - f.factors[j].root);
  }
  if (f.factors[i].multiplicity == 1) {
    *first = rest;
    *second = 2.0 * rest * sum;
  } else {
    *first = 0.0;
    *second = 2.0 * rest;
  }
}

TEST(RootLocusAtPole, DerivativesExactlyAtARootOfTheDenominator) {
  // D = (s + 1)(s + 2)^2 (s^2 + 2 s + 5), N = 3 (s + 3), K = 0.5.
  const TransferFunction g = TransferFunction::FromZpk(
      {-3.0}, {-1.0, -2.0, -2.0, Complex(-1.0, 2.0), Complex(-1.0, -2.0)}, 3.0);
  const detail::LoopData loop = detail::PrepareLoop(g, false, 0.0);
  const double k = 0.5;
  int checked = 0;
  for (std::size_t i = 0; i < loop.fden.factors.size(); ++i) {
    const Complex p = loop.fden.factors[i].root;
    const detail::CharValue cv = detail::EvaluateCharacteristic(loop, p, k);
    ASSERT_TRUE(cv.finite) << p;
    const double scale = std::ldexp(1.0, cv.exponent);
    Complex d1, d2;
    ClosedForm(loop.fden, i, &d1, &d2);
    // K N' and K N'' from the expanded N (degree 1: N'' = 0).
    const Complex kn1 = k * loop.num.Derivative().Evaluate(p);
    const Complex f1 = d1 + kn1, f2 = d2;
    EXPECT_EQ(cv.d, Complex(0.0)) << p;  // D(p) = 0 exactly
    const Complex kn = k * loop.num.Evaluate(p);
    EXPECT_LE(std::abs(cv.kn * scale - kn), 1e-13 * std::abs(kn)) << p;
    EXPECT_LE(std::abs(cv.f1 * scale - f1), 1e-12 * std::max(1.0, std::abs(f1))) << p;
    EXPECT_LE(std::abs(cv.f2 * scale - f2), 1e-12 * std::max(1.0, std::abs(f2))) << p;
    EXPECT_LE(std::abs(cv.kn1 * scale - kn1), 1e-13 * std::abs(kn1)) << p;
    // And against the expanded D + K N (small integer coefficients: exact to rounding).
    const Polynomial c = loop.den + k * loop.num;
    EXPECT_LE(std::abs(cv.f1 * scale - c.Derivative().Evaluate(p)), 1e-9) << p;
    EXPECT_LE(std::abs(cv.f2 * scale - c.Derivative(2).Evaluate(p)), 1e-9) << p;
    ++checked;
  }
  EXPECT_EQ(checked, 4);
}

TEST(RootLocusAtPole, DerivativesExactlyAtAZeroOfTheNumerator) {
  const TransferFunction g = TransferFunction::FromZpk({-3.0, -4.0}, {0.0, -1.0, -2.0}, 2.0);
  const detail::LoopData loop = detail::PrepareLoop(g, false, 0.0);
  const double k = 7.0;
  for (std::size_t i = 0; i < loop.fnum.factors.size(); ++i) {
    const Complex z = loop.fnum.factors[i].root;
    const detail::CharValue cv = detail::EvaluateCharacteristic(loop, z, k);
    ASSERT_TRUE(cv.finite) << z;
    const double scale = std::ldexp(1.0, cv.exponent);
    Complex n1, n2;
    ClosedForm(loop.fnum, i, &n1, &n2);
    const Complex f1 = loop.den.Derivative().Evaluate(z) + k * n1;
    const Complex f2 = loop.den.Derivative(2).Evaluate(z) + k * n2;
    EXPECT_EQ(cv.kn, 0.0) << z;
    EXPECT_LE(std::abs(cv.f1 * scale - f1), 1e-12 * std::abs(f1)) << z;
    EXPECT_LE(std::abs(cv.f2 * scale - f2), 1e-12 * std::abs(f2)) << z;
    EXPECT_LE(std::abs(cv.kn1 * scale - k * n1), 1e-12 * std::abs(k * n1)) << z;
  }
}

TEST(RootLocusAtPole, OrderThirtyPeerLoopIsTracedCompletely) {
  // 1.5/s * 20/(s+20) * 14 pairs w^2/(s^2 + 2 z w s + w^2), w = 0.5 * 1000^(i/13), z = 0.05 +
  // 0.02 i: at the first gains the upper branches are within rounding of their poles (the
  // evaluation used to give 0 * inf there and the tracer stalled and gave up on them).
  std::vector<Complex> poles = {0.0, -20.0};
  double k = 1.5 * 20.0;
  for (int i = 0; i < 14; ++i) {
    const double w = 0.5 * std::pow(1000.0, i / 13.0), z = 0.05 + 0.02 * i;
    const Complex p(-z * w, w * std::sqrt(1.0 - z * z));
    poles.push_back(p);
    poles.push_back(std::conj(p));
    k *= w * w;
  }
  const RootLocusResult r = RootLocus(TransferFunction::FromZpk({}, poles, k));
  const RootLocusDiagnostics& d = r.diagnostics;
  EXPECT_TRUE(d.complete) << d.why_incomplete;
  EXPECT_EQ(d.discontinuities, 0);
  EXPECT_EQ(d.jumps_detected, 0);
  EXPECT_GT(d.checkpoints, 30);  // a decade each, from K ~ 0.05 to the asymptotes
  EXPECT_EQ(d.certified, d.checkpoints);
  EXPECT_LT(d.max_match_distance, 1e-10);
  for (const std::string& note : d.notes) {
    EXPECT_EQ(note.find("stalled"), std::string::npos) << note;
    EXPECT_EQ(note.find("gave up"), std::string::npos) << note;
    EXPECT_EQ(note.find("full re-solve"), std::string::npos) << note;
  }
  // Thirty branches, each from its pole to its own asymptote (angles (2k+1) 6 degrees).
  ASSERT_EQ(r.branches.size(), 30u);
  std::set<long> angles;
  for (std::size_t b = 0; b < r.branches.size(); ++b) {
    EXPECT_EQ(r.branch_ends[b].kind, BranchEnd::Kind::kAsymptote) << b;
    angles.insert(std::lround(r.branch_ends[b].angle_deg));
    EXPECT_EQ(r.branches[b].front().gain, 0.0) << b;
  }
  EXPECT_EQ(angles.size(), 30u);
}

}  // namespace
}  // namespace locus
