// Root locus special points and the free functions, against closed forms and hand
// computations (each derivation in the comment above its check), and the paper's inner loop
// (Fig. 11) against a 40-digit mpmath root.
#include "locus/rootlocus/root_locus.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "locus/core/error.hpp"

namespace locus {
namespace {

constexpr double kPi = std::numbers::pi;

Polynomial Asc(std::vector<double> a) {
  return Polynomial::FromAscending(std::move(a));
}

// 1 / (s (s + 1) (s + 2)) = 1 / (s^3 + 3 s^2 + 2 s)
TransferFunction Third() {
  return TransferFunction(Asc({1.0}), Asc({0.0, 2.0, 3.0, 1.0}));
}

void ExpectAngles(std::vector<double> got, std::vector<double> want, double tol) {
  std::sort(got.begin(), got.end());
  std::sort(want.begin(), want.end());
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], tol) << i;
}

TEST(RootLocusSpecial, ThirdOrderClosedForms) {
  // D(jw) = -3 w^2 + j (2 w - w^3): Im(D conj N) = 0 at w = sqrt(2), K = -D(j sqrt 2) = 6.
  // N D' - N' D = 3 s^2 + 6 s + 2 = 0 at s = -1 +- 1/sqrt(3); K = -D(s) = 2 / (3 sqrt 3) at
  // -1 + 1/sqrt(3) (the other root has K < 0 and belongs to the 0-degree locus).
  const RootLocusResult r = RootLocus(Third());
  ASSERT_EQ(r.jw_crossings.size(), 1u);
  EXPECT_NEAR(r.jw_crossings[0].omega_rad_s, std::sqrt(2.0), 4e-16);
  EXPECT_NEAR(r.jw_crossings[0].gain, 6.0, 6e-15);
  ASSERT_EQ(r.breakaway.size(), 1u);
  EXPECT_NEAR(r.breakaway[0].s.real(), -1.0 + 1.0 / std::sqrt(3.0), 2e-16);
  EXPECT_EQ(r.breakaway[0].s.imag(), 0.0);
  EXPECT_NEAR(r.breakaway[0].gain, 2.0 / (3.0 * std::sqrt(3.0)), 2e-16);
  EXPECT_EQ(r.breakaway[0].multiplicity, 2);
  // centroid (0 - 1 - 2) / 3 = -1, angles (2k + 1) 180 / 3
  ASSERT_TRUE(r.asymptotes.centroid);
  EXPECT_DOUBLE_EQ(*r.asymptotes.centroid, -1.0);
  ExpectAngles(r.asymptotes.angles_deg, {-60.0, 60.0, 180.0}, 1e-12);
  EXPECT_TRUE(r.departure.empty());  // only simple real poles
}

TEST(RootLocusSpecial, NegativeLocusOfTheThirdOrderLoop) {
  // The 0-degree locus keeps the other root of N D' - N' D: s = -1 - 1/sqrt(3),
  // K = -D(s) = -2 / (3 sqrt 3); asymptote angles k 360 / 3; no j omega crossing for K < 0
  // except none (Im = 0 only at w = sqrt 2 with K = 6 > 0).
  RootLocusOptions o;
  o.negative = true;
  const RootLocusResult r = RootLocus(Third(), o);
  ASSERT_EQ(r.breakaway.size(), 1u);
  EXPECT_NEAR(r.breakaway[0].s.real(), -1.0 - 1.0 / std::sqrt(3.0), 4e-16);
  EXPECT_NEAR(r.breakaway[0].gain, -2.0 / (3.0 * std::sqrt(3.0)), 2e-16);
  ExpectAngles(r.asymptotes.angles_deg, {-120.0, 0.0, 120.0}, 1e-12);
  EXPECT_TRUE(r.jw_crossings.empty());
  for (const auto& b : r.branches)
    for (const LocusPoint& p : b) EXPECT_LE(p.gain, 0.0);
}

TEST(RootLocusSpecial, DepartureAnglesByHand) {
  // G = 1/(s (s^2 + 2 s + 2)), poles 0, -1 +- j. At p = -1 + j:
  // 180 - angle(p - 0) - angle(p - (-1 - j)) = 180 - 135 - 90 = -45 degrees.
  const RootLocusResult a = RootLocus(TransferFunction(Asc({1.0}), Asc({0.0, 2.0, 2.0, 1.0})));
  ASSERT_EQ(a.departure.size(), 2u);
  for (const DepartureAngle& d : a.departure) {
    EXPECT_NEAR(d.angle_deg, d.pole.imag() > 0 ? -45.0 : 45.0, 1e-12);
    EXPECT_EQ(d.multiplicity, 1);
  }
  // D(jw) = -2 w^2 + j (2 w - w^3): crossing at w = sqrt 2 with K = 4.
  ASSERT_EQ(a.jw_crossings.size(), 1u);
  EXPECT_NEAR(a.jw_crossings[0].gain, 4.0, 4e-15);
  // The traced branch leaves -1 + j in that direction.
  bool checked = false;
  for (const auto& b : a.branches) {
    if (b.front().s != Complex(-1.0, 1.0) && std::abs(b.front().s - Complex(-1.0, 1.0)) > 1e-12)
      continue;
    // The first chord turns off the departure direction by about r kappa = sqrt(2 chord |p|
    // kappa) (the start radius r, see tolerances.hpp; kappa = |Im(e q)| = 0.354 here, with e the
    // departure direction and q = 1/(p - 0) + 1/(p - conj p) = -0.5 - j): 1.8 degrees. Within 3
    // it is the departure of this branch and no other.
    const Complex step = b[1].s - b[0].s;
    EXPECT_NEAR(std::arg(step) * 180.0 / kPi, -45.0, 3.0);
    checked = true;
  }
  EXPECT_TRUE(checked);

  // G = (s + 2)/(s^2 + 2 s + 2): 180 - angle(p - conj p) + angle(p + 2) = 180 - 90 + 45 = 135.
  const RootLocusResult b = RootLocus(TransferFunction(Asc({2.0, 1.0}), Asc({2.0, 2.0, 1.0})));
  ASSERT_EQ(b.departure.size(), 2u);
  for (const DepartureAngle& d : b.departure)
    EXPECT_NEAR(d.angle_deg, d.pole.imag() > 0 ? 135.0 : -135.0, 1e-12);

  // Double pole at the origin, G = 1/(s^2 (s + 4)): s^2 ~ -K/4, so +-90 degrees.
  const RootLocusResult c = RootLocus(TransferFunction(Asc({1.0}), Asc({0.0, 0.0, 4.0, 1.0})));
  std::vector<double> at_origin;
  for (const DepartureAngle& d : c.departure) {
    if (std::abs(d.pole) < 1e-12) {
      at_origin.push_back(d.angle_deg);
      EXPECT_EQ(d.multiplicity, 2);
    }
  }
  ExpectAngles(at_origin, {-90.0, 90.0}, 1e-9);
}

TEST(RootLocusSpecial, ArrivalAnglesAndBreakInByHand) {
  // G = (s^2 + 2 s + 2)/(s (s + 3)). Arrival at z = -1 + j:
  // 180 - angle(z - conj z) + angle(z - 0) + angle(z + 3) = 180 - 90 + 135 + atan(1/2)
  //   = 251.565... = -108.434948822922 degrees.
  // N D' - N' D = -s^2 + 4 s + 6 -> s = 2 - sqrt(10), K = -s (s + 3)/(s^2 + 2 s + 2).
  const TransferFunction g(Asc({2.0, 2.0, 1.0}), Asc({0.0, 3.0, 1.0}));
  const RootLocusResult r = RootLocus(g);
  const double arrival = 180.0 - 90.0 + 135.0 + std::atan(0.5) * 180.0 / kPi - 360.0;
  ASSERT_EQ(r.arrival.size(), 2u);
  for (const ArrivalAngle& a : r.arrival)
    EXPECT_NEAR(a.angle_deg, a.zero.imag() > 0 ? arrival : -arrival, 1e-12);
  ASSERT_EQ(r.breakaway.size(), 1u);
  const long double s = 2.0L - std::sqrt(10.0L);
  const long double k = -s * (s + 3) / (s * s + 2 * s + 2);
  EXPECT_NEAR(r.breakaway[0].s.real(), static_cast<double>(s), 4e-16);
  EXPECT_NEAR(r.breakaway[0].gain, static_cast<double>(k), 1e-15);
  EXPECT_FALSE(r.asymptotes.centroid);  // n = m: no asymptote
  // Both branches end at the complex zeros.
  ASSERT_EQ(r.branch_ends.size(), 2u);
  for (const BranchEnd& e : r.branch_ends) EXPECT_EQ(e.kind, BranchEnd::Kind::kZero);
}

TEST(RootLocusSpecial, SixFoldPoleCrossesAtTan30) {
  // 1 + K/(s+1)^6 = 0: s = -1 + K^(1/6) e^(j (2k+1) 30 deg). On the j omega axis -1 +
  // K^(1/6) cos 30 = 0, so K = 1/cos(30)^6 = 64/27 and omega = K^(1/6) sin 30 = tan 30.
  const TransferFunction g(Asc({1.0}), Asc({1.0, 1.0}).Pow(6));
  const RootLocusResult r = RootLocus(g);
  ASSERT_EQ(r.jw_crossings.size(), 1u);
  EXPECT_NEAR(r.jw_crossings[0].omega_rad_s, std::tan(kPi / 6), 1e-15);
  EXPECT_NEAR(r.jw_crossings[0].gain, 64.0 / 27.0, 4e-15);
  ASSERT_TRUE(r.asymptotes.centroid);
  EXPECT_NEAR(*r.asymptotes.centroid, -1.0, 1e-15);
  ExpectAngles(r.asymptotes.angles_deg, {-150, -90, -30, 30, 90, 150}, 1e-12);
  // Departure from the 6-fold pole: the same six directions.
  std::vector<double> dep;
  for (const DepartureAngle& d : r.departure) {
    EXPECT_EQ(d.multiplicity, 6);
    EXPECT_NEAR(std::abs(d.pole + 1.0), 0.0, 1e-15);
    dep.push_back(d.angle_deg);
  }
  ExpectAngles(dep, {-150, -90, -30, 30, 90, 150}, 1e-12);
  EXPECT_TRUE(r.breakaway.empty());
}

TEST(RootLocusSpecial, TripleBreakawayPoint) {
  // D = s^3 + 3 s^2 + 3 s = (s + 1)^3 - 1, N = 1: D + K N = (s + 1)^3 + K - 1 has a triple root
  // at s = -1 for K = 1; the branches are the rays s = -1 + (1 - K)^(1/3).
  const TransferFunction g(Asc({1.0}), Asc({0.0, 3.0, 3.0, 1.0}));
  const RootLocusResult r = RootLocus(g);
  ASSERT_EQ(r.breakaway.size(), 1u);
  EXPECT_NEAR(r.breakaway[0].s.real(), -1.0, 1e-15);
  EXPECT_EQ(r.breakaway[0].s.imag(), 0.0);
  EXPECT_NEAR(r.breakaway[0].gain, 1.0, 4e-16);
  EXPECT_EQ(r.breakaway[0].multiplicity, 3);
  for (const auto& b : r.branches) {
    for (const LocusPoint& p : b) {
      const Complex c = p.s + 1.0;
      // |s + 1|^3 = |1 - K|
      EXPECT_NEAR(std::pow(std::abs(c), 3), std::abs(1.0 - p.gain), 1e-9 * (1 + std::abs(p.gain)));
    }
  }
}

TEST(RootLocusSpecial, PaperInnerLoopFig11) {
  // Table 1 row 6 inner loop: G = Ypn Yf Ym / K2 with Ypn = 100/(s^2 + 14.14 s + 100),
  // Yf = s/(s + 5) (K1 = 1, T1 = 0.2) and Ym = K2 (k = 1): G = 100 s / ((s^2 + 14.14 s +
  // 100)(s+5)).
  const TransferFunction g(Asc({0.0, 100.0}), Asc({100.0, 14.14, 1.0}) * Asc({5.0, 1.0}));
  RootLocusOptions o;
  o.at_gain = 10.0;
  const RootLocusResult r = RootLocus(g, o);
  // Poles -5 and -7.07 +- j sqrt(100 - 7.07^2), zero at the origin.
  const double wi = std::sqrt(100.0 - 7.07 * 7.07);
  std::vector<Complex> want = {-5.0, {-7.07, wi}, {-7.07, -wi}};
  ASSERT_EQ(r.poles.size(), 3u);
  for (Complex w : want) {
    double best = 1e9;
    for (Complex p : r.poles) best = std::min(best, std::abs(p - w));
    EXPECT_LT(best, 1e-13) << w;
  }
  ASSERT_EQ(r.zeros.size(), 1u);
  EXPECT_EQ(r.zeros[0], 0.0);
  ASSERT_TRUE(r.asymptotes.centroid);
  EXPECT_NEAR(*r.asymptotes.centroid, (-5.0 - 14.14) / 2.0, 1e-14);
  ExpectAngles(r.asymptotes.angles_deg, {-90.0, 90.0}, 1e-12);
  // At K2 = 10: s^3 + 19.14 s^2 + 1170.7 s + 500 = 0; the real root, by mpmath (40 digits,
  // /usr/bin/python3 -c "from mpmath import *; mp.dps=40; print(polyroots([1,'19.14',
  // '1170.7',500]))"): -0.4300506402272465254847967164642321624412617.
  const double real_root = -0.4300506402272465254847967164642321624412617;
  ASSERT_TRUE(r.at_gain);
  double best = 1e9;
  for (Complex p : r.at_gain->poles) best = std::min(best, std::abs(p - real_root));
  EXPECT_LT(best, 1e-14);
  // The branch from -5 passes there: the root lies on the segment of the branch whose gains
  // bracket K2 = 10 (within the chord tolerance 1e-3 of the local scale, 5 here), and the
  // branch ends at the zero.
  bool found = false;
  for (std::size_t i = 0; i < r.branches.size(); ++i) {
    const auto& b = r.branches[i];
    if (std::abs(b.front().s + 5.0) > 1e-12) continue;
    EXPECT_EQ(r.branch_ends[i].kind, BranchEnd::Kind::kZero);
    for (std::size_t k = 0; k + 1 < b.size(); ++k) {
      if (b[k].gain <= 10.0 && b[k + 1].gain >= 10.0) {
        EXPECT_EQ(b[k].s.imag(), 0.0);
        EXPECT_LE(b[k].s.real(), real_root);
        EXPECT_GE(b[k + 1].s.real(), real_root - 5e-3);
        found = true;
      }
    }
  }
  EXPECT_TRUE(found);
}

TEST(RootLocusSpecial, ExactDelayCrossings) {
  // K e^(-sT)/s: arg G(jw) = -pi/2 - w T = -pi (mod 2 pi) at w T = pi/2 + 2 pi l, K = 1/|G| = w.
  // Breakaway: K = -s e^(sT), dK/ds = -(1 + sT) e^(sT) = 0 at s = -1/T, K = e^(-1)/T.
  const double t = 0.5;
  const TransferFunction g(Asc({1.0}), Asc({0.0, 1.0}), t);
  RootLocusOptions o;
  o.max_delay_crossings = 5;
  const RootLocusResult r = RootLocus(g, o);
  EXPECT_FALSE(r.diagnostics.traced);
  EXPECT_FALSE(r.diagnostics.why_not_traced.empty());
  EXPECT_TRUE(r.branches.empty());
  ASSERT_EQ(r.jw_crossings.size(), 5u);
  for (int l = 0; l < 5; ++l) {
    const double w = (kPi / 2 + 2 * kPi * l) / t;
    EXPECT_NEAR(r.jw_crossings[static_cast<std::size_t>(l)].omega_rad_s, w, 4e-15 * w);
    EXPECT_NEAR(r.jw_crossings[static_cast<std::size_t>(l)].gain, w, 4e-15 * w);
  }
  ASSERT_EQ(r.breakaway.size(), 1u);
  EXPECT_NEAR(r.breakaway[0].s.real(), -1.0 / t, 1e-15);
  EXPECT_NEAR(r.breakaway[0].gain, std::exp(-1.0) / t, 1e-15);
  // A gain range keeps the crossings inside it: K = w <= 30 leaves w = pi, 5 pi, 9 pi.
  RootLocusOptions ranged;
  ranged.gain_max = 30.0;
  const std::vector<JwCrossing> c = JwCrossings(g, ranged);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_NEAR(c[2].omega_rad_s, 9 * kPi, 1e-13);
}

TEST(RootLocusSpecial, DelayDepartureAngle) {
  // e^(-sT)/(s^2 + 2 s + 2) at p = -1 + j: 180 - 90 - Im(p) T (in degrees).
  const double t = 0.5;
  const RootLocusResult r = RootLocus(TransferFunction(Asc({1.0}), Asc({2.0, 2.0, 1.0}), t));
  ASSERT_EQ(r.departure.size(), 2u);
  for (const DepartureAngle& d : r.departure) {
    const double want = 90.0 - t * 180.0 / kPi;
    EXPECT_NEAR(d.angle_deg, d.pole.imag() > 0 ? want : -want, 1e-12);
  }
}

// The [N/N] Pade approximant of e^(-x), from the closed form of its coefficients
// c_k = (2N - k)! N! / ((2N)! k! (N - k)!): P(-x) / P(x), built here for the test.
TransferFunction PadeByHand(double delay, int order) {
  std::vector<double> num, den;
  auto fact = [](int n) {
    double f = 1;
    for (int k = 2; k <= n; ++k) f *= k;
    return f;
  };
  for (int k = 0; k <= order; ++k) {
    const double c = fact(2 * order - k) * fact(order) /
                     (fact(2 * order) * fact(k) * fact(order - k)) * std::pow(delay, k);
    den.push_back(c);
    num.push_back(k % 2 ? -c : c);
  }
  return TransferFunction(Asc(num), Asc(den));
}

TEST(RootLocusSpecial, PadeCrossingConvergesToTheExactOne) {
  // K e^(-sT)/s with T = 0.5: exact crossing w = pi/(2T), K = w. The Pade-N loop's lowest
  // crossing must converge to it.
  const double t = 0.5, exact = kPi / (2 * t);
  double previous = 1e9;
  for (int order : {1, 2, 3, 4, 6}) {
    const TransferFunction g = TransferFunction(Asc({1.0}), Asc({0.0, 1.0})) * PadeByHand(t, order);
    const std::vector<JwCrossing> c = JwCrossings(g);
    ASSERT_FALSE(c.empty()) << order;
    const double err = std::abs(c.front().omega_rad_s - exact) + std::abs(c.front().gain - exact);
    EXPECT_LT(err, previous) << order;
    previous = err;
  }
  EXPECT_LT(previous, 1e-6);
}

TEST(RootLocusSpecial, GainsOnTheDampingRay) {
  // 1/(s (s+1)(s+2)) on zeta = 0.5, s = r e^(j 120 deg): Im D = -3 r^2 sin 60 + 2 r sin 60 = 0
  // -> r = 2/3, and D = 8/27 - 4/3 = -28/27, so K = 28/27.
  const std::vector<DampingPoint> p = GainsOnDampingRay(Third(), 0.5);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NEAR(p[0].omega_n_rad_s, 2.0 / 3.0, 1e-15);
  EXPECT_NEAR(p[0].gain, 28.0 / 27.0, 2e-15);
  EXPECT_NEAR(std::arg(p[0].s) * 180.0 / kPi, 120.0, 1e-12);
  EXPECT_NEAR(p[0].zeta, 0.5, 1e-15);
  // zeta = 0 is the j omega axis.
  const std::vector<DampingPoint> q = GainsOnDampingRay(Third(), 0.0);
  ASSERT_EQ(q.size(), 1u);
  EXPECT_NEAR(q[0].gain, 6.0, 6e-15);
  EXPECT_THROW(GainsOnDampingRay(Third(), 1.0), InputError);
  EXPECT_THROW(GainsOnDampingRay(Third(), -0.1), InputError);
}

TEST(RootLocusSpecial, GainForPointAndClosedLoopPoles) {
  // At s = j sqrt 2 the gain is 6 exactly on the locus; at -1 + j it is complex.
  const GainAtPoint on = GainForPoint(Third(), {0.0, std::sqrt(2.0)});
  EXPECT_NEAR(on.gain, 6.0, 1e-14);
  EXPECT_TRUE(on.on_locus);
  const GainAtPoint off = GainForPoint(Third(), {-1.0, 1.0});
  // -D(-1 + j) = -((-1+j)^3 + 3(-1+j)^2 + 2(-1+j)) = -(2 + 2j - 6j - 2 + 2j) = 2j
  EXPECT_NEAR(off.gain, 0.0, 1e-15);
  EXPECT_NEAR(off.gain_imag, 2.0, 1e-15);
  EXPECT_FALSE(off.on_locus);
  // (s + 1)/(s (s + 2)) has a zero at -1: no finite gain puts a pole there.
  EXPECT_THROW(GainForPoint(TransferFunction(Asc({1.0, 1.0}), Asc({0.0, 2.0, 1.0})), -1.0),
               InputError);
  // Closed loop at K = 6: s^3 + 3 s^2 + 2 s + 6 = (s + 3)(s^2 + 2).
  const ClosedLoopPolesAtGain cl = ClosedLoopPoles(Third(), 6.0);
  ASSERT_EQ(cl.poles.size(), 3u);
  for (Complex w :
       {Complex(-3.0, 0.0), Complex(0.0, std::sqrt(2.0)), Complex(0.0, -std::sqrt(2.0))}) {
    double best = 1e9;
    for (Complex p : cl.poles) best = std::min(best, std::abs(p - w));
    EXPECT_LT(best, 1e-14);
  }
  EXPECT_THROW(ClosedLoopPoles(TransferFunction(Asc({1.0}), Asc({0.0, 1.0}), 0.1), 1.0),
               InputError);
}

TEST(RootLocusSpecial, RefusesImproperAndZeroLoops) {
  EXPECT_THROW(RootLocus(TransferFunction(Asc({1.0, 0.0, 1.0}), Asc({1.0, 1.0}))), InputError);
  EXPECT_THROW(RootLocus(TransferFunction()), InputError);
  RootLocusOptions bad;
  bad.gain_min = 10.0;
  bad.gain_max = 1.0;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("gain_max"), std::string::npos);
  EXPECT_THROW(RootLocus(Third(), bad), InputError);
  RootLocusOptions turn;
  turn.max_turn_deg = 120.0;
  EXPECT_FALSE(turn.IsValid(nullptr));
  RootLocusOptions nan_gain;
  nan_gain.at_gain = std::nan("");
  EXPECT_FALSE(nan_gain.IsValid(nullptr));
}

}  // namespace
}  // namespace locus
