// The inclusion certificate of the root-locus unit (root_locus_roots.cpp): discs that hold
// exactly one root each are accepted only when they are disjoint, checked against polynomials
// whose roots are known in closed form; the certified root finder against the same; and the
// tracer, whose checkpoints use the certificate, still catches a forced jump.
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

TEST(RootLocusCertificate, DisjointDiscsContainTheKnownRoots) {
  // (s + 1)(s + 2)(s^2 + s + 4.25): roots -1, -2, -0.5 +- 2j; points off by 1e-6.
  const std::vector<Complex> roots = {-1.0, -2.0, {-0.5, 2.0}, {-0.5, -2.0}};
  const Polynomial p = Polynomial::FromRoots(roots);
  const std::vector<Complex> z = {Complex(-1.0 + 1e-6, 0.0), Complex(-2.0, 1e-6),
                                  Complex(-0.5 - 1e-6, 2.0), Complex(-0.5, -2.0 + 1e-6)};
  const std::optional<std::vector<double>> radius = detail::InclusionRadii(p, z);
  ASSERT_TRUE(radius.has_value());
  for (std::size_t i = 0; i < z.size(); ++i) {
    // The disc holds its root (the known one nearest the point) and is small.
    EXPECT_LE(Nearest(z[i], roots), (*radius)[i]) << i;
    EXPECT_LT((*radius)[i], 1e-4) << i;
  }
}

TEST(RootLocusCertificate, OverlappingDiscsAreRejected) {
  const std::vector<Complex> roots = {-1.0, -2.0, -3.0};
  const Polynomial p = Polynomial::FromRoots(roots);
  // Two points on the root -1 and none near -3: no disjoint discs exist around these points
  // (the discs' union holds all three roots, so the two near -1 must reach -3 or each other).
  EXPECT_FALSE(detail::InclusionRadii(p, {Complex(-1.0), Complex(-1.0 + 1e-9), Complex(-2.0)}));
  // Coincident points and the wrong count are rejected outright.
  EXPECT_FALSE(detail::InclusionRadii(p, {Complex(-1.0), Complex(-1.0), Complex(-2.0)}));
  EXPECT_FALSE(detail::InclusionRadii(p, {Complex(-1.0), Complex(-2.0)}));
  // The disjointness test itself.
  EXPECT_TRUE(detail::DiscsDisjoint({0.0, 1.0}, {0.4, 0.4}));
  EXPECT_FALSE(detail::DiscsDisjoint({0.0, 1.0}, {0.6, 0.5}));
}

TEST(RootLocusCertificate, CertifiedRootsMatchClosedForms) {
  const std::vector<Complex> roots = {0.0,          -0.5,        -3.0,        {-1.0, 2.0},
                                      {-1.0, -2.0}, {-0.2, 7.0}, {-0.2, -7.0}};
  const Polynomial p = Polynomial::FromRoots(roots, 2.5);
  const std::optional<RootsResult> r = detail::CertifiedRoots(p);
  ASSERT_TRUE(r.has_value());
  const std::vector<Complex> all = r->All();
  ASSERT_EQ(all.size(), roots.size());
  for (Complex z : all) {
    EXPECT_LT(Nearest(z, roots), 1e-13 * std::max(1.0, std::abs(z))) << z;
    // Real roots exactly real, complex ones with their exact conjugate.
    if (std::abs(z.imag()) < 1e-3) {
      EXPECT_EQ(z.imag(), 0.0) << z;
    } else {
      EXPECT_NE(std::find(all.begin(), all.end(), std::conj(z)), all.end()) << z;
    }
  }
  // A double root cannot be isolated: left to Polynomial::Roots.
  const std::vector<Complex> double_root = {-1.0, -1.0, -2.0};
  EXPECT_FALSE(detail::CertifiedRoots(Polynomial::FromRoots(double_root)));
  const RootsResult fallback = detail::LocusRoots(Polynomial::FromRoots(double_root));
  ASSERT_FALSE(fallback.roots.empty());
  EXPECT_LT(std::abs(fallback.roots.front().value - Complex(-1.0)), 1e-12);
  EXPECT_EQ(fallback.roots.front().multiplicity, 2);
}

TEST(RootLocusCertificate, BreakawayRootsFromTheFactors) {
  // A lightly damped 14th-order loop (B of degree 15, simple roots): each certified root is a
  // root of the expanded B to its rounding (residual in long double) and agrees with the
  // companion eigenvalues of Polynomial::Roots.
  std::vector<Complex> poles;
  for (int k = 0; k < 7; ++k) {
    const double w = 0.5 + 0.4 * k;
    poles.push_back({-0.05 * w, w});
    poles.push_back({-0.05 * w, -w});
  }
  const TransferFunction g = TransferFunction::FromZpk({{-0.3, 1.1}, {-0.3, -1.1}}, poles, 1.0);
  const detail::LoopData loop = detail::PrepareLoop(g, false, tol::kPoleZeroCancel);
  const Polynomial b = loop.num * loop.den.Derivative() - loop.num.Derivative() * loop.den;
  ASSERT_EQ(b.Degree(), 15);
  const std::optional<std::vector<Complex>> z = detail::CertifiedBreakawayRoots(loop, b);
  ASSERT_TRUE(z.has_value());
  ASSERT_EQ(z->size(), 15u);
  RootsOptions o;
  o.leading_trim = 0.0;
  const std::vector<Complex> eig = b.Roots(o).All();
  for (Complex r : *z) {
    EXPECT_LT(Nearest(r, eig), 1e-8 * std::max(1.0, std::abs(r))) << r;
    // Residual of the expanded B in long double, against its own rounding scale.
    std::complex<long double> v = 0.0L, s(r.real(), r.imag());
    long double scale = 0.0L;
    for (int k = b.Degree(); k >= 0; --k) {
      v = v * s + static_cast<long double>(b[k]);
      scale = scale * std::abs(s) + std::abs(static_cast<long double>(b[k]));
    }
    EXPECT_LT(static_cast<double>(std::abs(v) / scale), 1e-13) << r;
  }
}

TEST(RootLocusCertificate, TracerStillCatchesAForcedJump) {
  // The loose settings of RootLocusTrace.JumpsAreDetectedAndRepaired land two branches of its
  // fourth-order loop on one root: the certificate must reject that checkpoint (its two points
  // share a root) and the distinctness test must report the jump.
  const TransferFunction jumpy =
      TransferFunction::FromZpk({-2.5}, {{-2.3, 1.4}, {-2.3, -1.4}, -3.2, -1.0}, 1.0);
  RootLocusOptions o;
  o.chord_tolerance = 0.05;
  o.max_turn_deg = 80.0;
  o.predictor_tolerance = 100.0;
  const RootLocusResult loose = RootLocus(jumpy, o);
  EXPECT_GE(loose.diagnostics.jumps_detected, 1);
  EXPECT_LT(loose.diagnostics.certified, loose.diagnostics.checkpoints);
  EXPECT_GE(loose.diagnostics.resolves, 1);
  // With the default settings every checkpoint of the tenth-order loop is certified, and the
  // certified distance bound agrees with the closed-loop poles of an independent solve at the
  // last gain.
  const TransferFunction g = TransferFunction::FromZpk(
      {-1.5, {-0.8, 0.6}, {-0.8, -0.6}, -4.0},
      {0.0, -0.5, {-1, 2}, {-1, -2}, {-2, 0.5}, {-2, -0.5}, -3.0, {-0.2, 1}, {-0.2, -1}, -5.0},
      1.0);
  EXPECT_EQ(RootLocus(jumpy).diagnostics.jumps_detected, 0);
  const RootLocusResult r = RootLocus(g);
  EXPECT_EQ(r.diagnostics.jumps_detected, 0);
  EXPECT_EQ(r.diagnostics.certified, r.diagnostics.checkpoints);
  const double k = r.branches.front().back().gain;
  const ClosedLoopPolesAtGain cl = ClosedLoopPoles(g, k);
  std::vector<Complex> last;
  for (const auto& b : r.branches)
    if (b.back().gain == k) last.push_back(b.back().s);
  ASSERT_EQ(last.size(), cl.poles.size());
  for (Complex s : last) EXPECT_LT(Nearest(s, cl.poles), 1e-6 * std::max(1.0, std::abs(s))) << s;
}

}  // namespace
}  // namespace locus
