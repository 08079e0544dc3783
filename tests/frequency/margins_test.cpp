// Margins against closed forms (issue 3): every expected value is derived by hand below, and
// crossover frequencies that are roots of polynomials in w^2 are found by PositiveRoots (sign
// scan and long-double bisection), never by the code under test.
#include "locus/frequency/margins.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "locus/core/error.hpp"
#include "locus/delay/tolerances.hpp"
#include "margins_test_util.hpp"

namespace locus {
namespace {

using testing::DelayMargin;
using testing::ExpectRel;
using testing::PositiveRoots;
using testing::Tf;
using testing::WrapPm;

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = 180.0 / std::numbers::pi;
constexpr double kRel = 1e-11;    // frequencies and gain margins
constexpr double kDegAbs = 1e-9;  // phase margins, degrees

// K / (s (s+1) (s+2)): phase crossover at sqrt(2) (the phase -90 - atan w - atan(w/2) = -180
// there), |L| = K/6 there so GM = 6/K; the gain crossover solves x^3 + 5x^2 + 4x - K^2 = 0 with
// x = w^2; the closed loop s^3 + 3s^2 + 2s + K is stable iff K < 6 (Routh), else 2 RHP poles.
TEST(Margins, ThirdOrderWithIntegratorClosedForm) {
  for (double k : {0.5, 2.0, 5.9, 6.1, 10.0, 30.0}) {
    SCOPED_TRACE("K = " + std::to_string(k));
    const MarginReport r = Margins(testing::Tf({k}, {1, 3, 2, 0}));
    ASSERT_EQ(r.phase_crossovers.size(), 1u);
    ExpectRel(r.phase_crossovers[0].omega_rad_s, std::sqrt(2.0), kRel, "w_pc");
    ExpectRel(r.phase_crossovers[0].gain_margin, 6.0 / k, kRel, "GM");
    EXPECT_NEAR(r.phase_crossovers[0].gain_margin_db, 20.0 * std::log10(6.0 / k), 1e-10);
    EXPECT_DOUBLE_EQ(r.phase_crossovers[0].phase_deg, -180.0);
    const std::vector<double> x = PositiveRoots({-k * k, 4.0L, 5.0L, 1.0L}, 1e-8, 1e4);
    ASSERT_EQ(x.size(), 1u);
    const double wc = std::sqrt(x[0]);
    ASSERT_EQ(r.gain_crossovers.size(), 1u);
    ExpectRel(r.gain_crossovers[0].omega_rad_s, wc, kRel, "w_gc");
    const double pm = 90.0 - kDeg * (std::atan(wc) + std::atan(wc / 2.0));
    EXPECT_NEAR(r.gain_crossovers[0].phase_margin_deg, pm, kDegAbs);
    ExpectRel(r.gain_crossovers[0].delay_margin_s, DelayMargin(pm, wc), kRel, "DM");
    ExpectRel(r.gain_margin, 6.0 / k, kRel, "headline GM");
    EXPECT_NEAR(r.phase_margin_deg, pm, kDegAbs);
    ASSERT_TRUE(r.closed_loop_stable.has_value());
    EXPECT_EQ(*r.closed_loop_stable, k < 6.0);
    EXPECT_EQ(r.nyquist.closed_loop_rhp_poles, k < 6.0 ? 0 : 2);
    EXPECT_EQ(r.nyquist.open_loop_rhp_poles, 0);
    EXPECT_EQ(r.closed_loop_poles.rhp, k < 6.0 ? 0 : 2);
  }
}

// K e^(-sT) / s: |L| = K/w so w_c = K; PM = 90 - K T (deg); DM = pi/(2K) - T while PM >= 0,
// else (PM + 360 deg)/K (MATLAB); phase crossovers where -90 - w T = -180 - 360 k:
// w_k = (pi/2 + 2 pi k)/T with GM_k = w_k / K. Closed loop stable iff K T < pi/2.
TEST(Margins, IntegratorWithDelayClosedForm) {
  for (auto [k, t] : {std::pair{1.0, 0.1}, {2.0, 0.3}, {0.5, 2.0}, {10.0, 0.15}, {1.0, 2.0}}) {
    SCOPED_TRACE("K = " + std::to_string(k) + ", T = " + std::to_string(t));
    const MarginReport r = Margins(testing::Tf({k}, {1, 0}, t));
    ASSERT_EQ(r.gain_crossovers.size(), 1u);
    ExpectRel(r.gain_crossovers[0].omega_rad_s, k, kRel, "w_c");
    const double pm = WrapPm(-90.0 - k * t * kDeg);
    EXPECT_NEAR(r.gain_crossovers[0].phase_margin_deg, pm, kDegAbs);
    if (pm >= 0.0) {
      ExpectRel(r.gain_crossovers[0].delay_margin_s, kPi / (2.0 * k) - t, kRel, "DM");
    } else {
      ExpectRel(r.gain_crossovers[0].delay_margin_s, (pm + 360.0) / kDeg / k, kRel, "DM");
    }
    ExpectRel(r.delay_margin_s, r.gain_crossovers[0].delay_margin_s, 0.0, "headline DM");
    int expected = 0;
    for (int j = 0;; ++j) {
      const double wk = (kPi / 2.0 + 2.0 * kPi * j) / t;
      if (wk > r.range.hi_rad_s) break;
      if (wk < r.range.lo_rad_s) continue;
      ASSERT_LT(static_cast<std::size_t>(expected), r.phase_crossovers.size());
      const PhaseCrossover& p = r.phase_crossovers[static_cast<std::size_t>(expected)];
      ExpectRel(p.omega_rad_s, wk, kRel, "w_k");
      ExpectRel(p.gain_margin, wk / k, kRel, "GM_k");
      EXPECT_NEAR(p.phase_deg, -180.0 - 360.0 * j, 1e-9);
      ++expected;
    }
    EXPECT_EQ(r.phase_crossovers.size(), static_cast<std::size_t>(expected));
    EXPECT_GE(expected, 5);  // the default range shows the first turns of the delay
    ASSERT_TRUE(r.nyquist.stable.has_value());
    EXPECT_EQ(*r.nyquist.stable, k * t < kPi / 2.0);
    EXPECT_EQ(*r.closed_loop_stable, k * t < kPi / 2.0);
  }
}

// K (s + a) / (s^2 (s + b)): the gain crossover solves x^3 + b^2 x^2 - K^2 x - K^2 a^2 = 0
// (x = w^2), PM = atan(w/a) - atan(w/b); the phase never reaches -180 at finite w. Closed loop
// s^3 + b s^2 + K s + K a: stable iff b > a.
TEST(Margins, DoubleIntegratorClosedForm) {
  for (auto [k, a, b] : {std::tuple{5.0, 1.0, 10.0}, {1.0, 10.0, 1.0}, {0.2, 0.1, 3.0}}) {
    SCOPED_TRACE("K = " + std::to_string(k) + ", a = " + std::to_string(a));
    const MarginReport r = Margins(testing::Tf({k, k * a}, {1, b, 0, 0}));
    const std::vector<double> x = PositiveRoots({-k * k * a * a, -k * k, b * b, 1.0L}, 1e-10, 1e6);
    ASSERT_EQ(x.size(), 1u);
    const double wc = std::sqrt(x[0]);
    ASSERT_EQ(r.gain_crossovers.size(), 1u);
    ExpectRel(r.gain_crossovers[0].omega_rad_s, wc, kRel, "w_c");
    const double pm = kDeg * (std::atan(wc / a) - std::atan(wc / b));
    EXPECT_NEAR(r.gain_crossovers[0].phase_margin_deg, pm, kDegAbs);
    EXPECT_TRUE(r.phase_crossovers.empty());
    EXPECT_TRUE(std::isinf(r.gain_margin));
    ASSERT_TRUE(r.closed_loop_stable.has_value());
    EXPECT_EQ(*r.closed_loop_stable, b > a);
    EXPECT_EQ(r.nyquist.closed_loop_rhp_poles, b > a ? 0 : 2);
    EXPECT_EQ(r.closed_loop_poles.rhp, b > a ? 0 : 2);
  }
}

// K / s: w_c = K, PM = 90, no phase crossover; K / s^2 exactly: PM = 0 and the closed loop
// s^2 + K has poles on the axis (marginal, not stable).
TEST(Margins, PureIntegrators) {
  const MarginReport r1 = Margins(testing::Tf({3.0}, {1, 0}));
  ASSERT_EQ(r1.gain_crossovers.size(), 1u);
  ExpectRel(r1.gain_crossovers[0].omega_rad_s, 3.0, kRel, "w_c");
  EXPECT_NEAR(r1.phase_margin_deg, 90.0, kDegAbs);
  ExpectRel(r1.delay_margin_s, kPi / 6.0, kRel, "DM");
  EXPECT_TRUE(r1.phase_crossovers.empty());
  EXPECT_TRUE(*r1.closed_loop_stable);

  const MarginReport r2 = Margins(testing::Tf({4.0}, {1, 0, 0}));
  ASSERT_EQ(r2.gain_crossovers.size(), 1u);
  ExpectRel(r2.gain_crossovers[0].omega_rad_s, 2.0, kRel, "w_c");
  EXPECT_NEAR(r2.phase_margin_deg, 0.0, kDegAbs);
  ASSERT_TRUE(r2.closed_loop_stable.has_value());
  EXPECT_FALSE(*r2.closed_loop_stable);
  EXPECT_EQ(r2.closed_loop_poles.on_axis, 2);
}

// K / (s (s^2 + 2 zeta wn s + wn^2)), zeta = 1e-4, wn = 10: the phase is -180 exactly at wn,
// where |L| = K/(2 zeta wn^3); the gain crossovers solve
// x ((wn^2 - x)^2 + 4 zeta^2 wn^2 x) = K^2, i.e. x^3 + (4 zeta^2 - 2) wn^2 x^2 + wn^4 x - K^2 = 0;
// PM = 90 - atan2(2 zeta wn w, wn^2 - w^2).
// Closed loop stable iff K < 2 zeta wn^3 = 0.2.
TEST(Margins, LightlyDampedResonance) {
  const double zeta = 1e-4;
  const double wn = 10.0;
  for (double k : {0.1, 1.0}) {
    SCOPED_TRACE("K = " + std::to_string(k));
    const MarginReport r = Margins(testing::Tf({k}, {1, 2 * zeta * wn, wn * wn, 0}));
    ASSERT_EQ(r.phase_crossovers.size(), 1u);
    ExpectRel(r.phase_crossovers[0].omega_rad_s, wn, kRel, "w_pc");
    ExpectRel(r.phase_crossovers[0].gain_margin, 2 * zeta * wn * wn * wn / k, 1e-10, "GM");
    const long double w2 = wn * wn;
    const std::vector<double> x = PositiveRoots(
        {-static_cast<long double>(k) * k, w2 * w2, (4.0L * zeta * zeta - 2.0L) * w2, 1.0L}, 1e-10,
        1e4, 2000000);
    ASSERT_EQ(r.gain_crossovers.size(), x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double w = std::sqrt(x[i]);
      ExpectRel(r.gain_crossovers[i].omega_rad_s, w, kRel, "w_c");
      const double pm = 90.0 - kDeg * std::atan2(2 * zeta * wn * w, wn * wn - w * w);
      EXPECT_NEAR(r.gain_crossovers[i].phase_margin_deg, pm, 1e-8);
    }
    EXPECT_EQ(*r.closed_loop_stable, k < 2 * zeta * wn * wn * wn);
    EXPECT_EQ(r.closed_loop_poles.rhp, k < 0.2 ? 0 : 2);
  }
}

// K / (s (s^2 + 1)): poles on the axis at +-j. Phase -90 below 1 rad/s, -270 above. For K = 1
// the only gain crossover is the real root of w^3 - w - 1 (the plastic number), PM = -90; the
// closed loop s^3 + s + K has 2 RHP poles for every K > 0 (the s^2 coefficient is 0).
TEST(Margins, UndampedResonanceIndentation) {
  const MarginReport r = Margins(testing::Tf({1.0}, {1, 0, 1, 0}));
  ASSERT_EQ(r.gain_crossovers.size(), 1u);
  ExpectRel(r.gain_crossovers[0].omega_rad_s, 1.3247179572447460, kRel, "w_c");
  EXPECT_NEAR(r.gain_crossovers[0].phase_margin_deg, -90.0, kDegAbs);
  EXPECT_TRUE(r.phase_crossovers.empty());
  EXPECT_EQ(r.nyquist.closed_loop_rhp_poles, 2);
  EXPECT_FALSE(*r.closed_loop_stable);

  // K = 0.1: two crossovers below 1 (w - w^3 = 0.1, PM = 90) and one above (w^3 - w = 0.1).
  const MarginReport r2 = Margins(testing::Tf({0.1}, {1, 0, 1, 0}));
  const std::vector<double> below = PositiveRoots({0.1L, -1.0L, 0.0L, 1.0L}, 1e-6, 0.999999);
  const std::vector<double> above = PositiveRoots({-0.1L, -1.0L, 0.0L, 1.0L}, 1.000001, 10.0);
  ASSERT_EQ(below.size(), 2u);
  ASSERT_EQ(above.size(), 1u);
  ASSERT_EQ(r2.gain_crossovers.size(), 3u);
  ExpectRel(r2.gain_crossovers[0].omega_rad_s, below[0], kRel, "w_c1");
  ExpectRel(r2.gain_crossovers[1].omega_rad_s, below[1], kRel, "w_c2");
  ExpectRel(r2.gain_crossovers[2].omega_rad_s, above[0], kRel, "w_c3");
  EXPECT_NEAR(r2.gain_crossovers[0].phase_margin_deg, 90.0, kDegAbs);
  EXPECT_NEAR(r2.gain_crossovers[2].phase_margin_deg, -90.0, kDegAbs);
  EXPECT_EQ(r2.nyquist.closed_loop_rhp_poles, 2);
  EXPECT_EQ(r2.closed_loop_poles.rhp, 2);
}

// 0.5/(s + 1): |L| < 1 and arg L > -90 deg everywhere: every margin infinite, said in notes.
TEST(Margins, NoCrossoverAtAll) {
  const MarginReport r = Margins(testing::Tf({0.5}, {1, 1}));
  EXPECT_TRUE(r.gain_crossovers.empty());
  EXPECT_TRUE(r.phase_crossovers.empty());
  EXPECT_TRUE(std::isinf(r.gain_margin) && r.gain_margin > 0);
  EXPECT_TRUE(std::isinf(r.phase_margin_deg) && r.phase_margin_deg > 0);
  EXPECT_TRUE(std::isinf(r.delay_margin_s) && r.delay_margin_s > 0);
  EXPECT_TRUE(std::isnan(r.gain_margin_omega_rad_s));
  bool said_pm = false;
  bool said_gm = false;
  for (const auto& n : r.notes) {
    said_pm |= n.find("phase and delay margins are infinite") != std::string::npos;
    said_gm |= n.find("gain margin is infinite") != std::string::npos;
  }
  EXPECT_TRUE(said_pm);
  EXPECT_TRUE(said_gm);
  EXPECT_TRUE(*r.closed_loop_stable);
}

// K (1 - s) / (s (s + 1)): |L| = K/w, so w_c = K; arg L = -90 - 2 atan w: the phase crossover is
// at w = 1 with |L| = K, GM = 1/K; PM = 90 - 2 atan(K). Closed loop s^2 + (1 - K) s + K: stable
// iff 0 < K < 1.
TEST(Margins, NonMinimumPhaseZero) {
  for (double k : {0.5, 2.0}) {
    SCOPED_TRACE("K = " + std::to_string(k));
    const MarginReport r = Margins(testing::Tf({-k, k}, {1, 1, 0}));
    ASSERT_EQ(r.gain_crossovers.size(), 1u);
    ExpectRel(r.gain_crossovers[0].omega_rad_s, k, kRel, "w_c");
    EXPECT_NEAR(r.gain_crossovers[0].phase_margin_deg, 90.0 - 2.0 * kDeg * std::atan(k), kDegAbs);
    ASSERT_EQ(r.phase_crossovers.size(), 1u);
    ExpectRel(r.phase_crossovers[0].omega_rad_s, 1.0, kRel, "w_pc");
    ExpectRel(r.phase_crossovers[0].gain_margin, 1.0 / k, kRel, "GM");
    EXPECT_EQ(*r.closed_loop_stable, k < 1.0);
  }
}

// -K/(s + 1): L(0) = -K lies on the negative real axis: a phase crossover at w = 0 with
// GM = 1/K. For K = 2, |L| = 1 at sqrt(3) where arg L = 180 - 60 deg, PM = -60; closed loop
// s + 1 - K. -1/(s (s + 1)): closed loop s^2 + s - 1 has one RHP pole (the origin's arc).
TEST(Margins, NegativeGain) {
  const MarginReport r = Margins(testing::Tf({-2.0}, {1, 1}));
  ASSERT_EQ(r.phase_crossovers.size(), 1u);
  EXPECT_EQ(r.phase_crossovers[0].omega_rad_s, 0.0);
  ExpectRel(r.phase_crossovers[0].gain_margin, 0.5, kRel, "GM");
  ASSERT_EQ(r.gain_crossovers.size(), 1u);
  ExpectRel(r.gain_crossovers[0].omega_rad_s, std::sqrt(3.0), kRel, "w_c");
  EXPECT_NEAR(r.gain_crossovers[0].phase_margin_deg, -60.0, kDegAbs);
  EXPECT_FALSE(*r.closed_loop_stable);
  EXPECT_EQ(r.nyquist.closed_loop_rhp_poles, 1);

  const MarginReport r2 = Margins(testing::Tf({-0.5}, {1, 1}));
  ExpectRel(r2.gain_margin, 2.0, kRel, "GM");
  EXPECT_TRUE(r2.gain_crossovers.empty());
  EXPECT_TRUE(*r2.closed_loop_stable);

  const MarginReport r3 = Margins(testing::Tf({-1.0}, {1, 1, 0}));
  EXPECT_TRUE(r3.phase_crossovers.empty());
  EXPECT_EQ(r3.nyquist.closed_loop_rhp_poles, 1);
  EXPECT_EQ(r3.closed_loop_poles.rhp, 1);
}

// 2 e^(-0.1 s)/(s + 1): the rational part never reaches -90 deg, so every phase crossover is the
// delay's: atan(w) + 0.1 w = (2k + 1) pi, GM = sqrt(1 + w^2)/2. |L| = 1 at sqrt(3), where
// PM = 180 - 60 - 0.1 sqrt(3) rad.
TEST(Margins, PhaseCrossoversFromTheDelayAlone) {
  const double t = 0.1;
  const MarginReport r = Margins(testing::Tf({2.0}, {1, 1}, t));
  ASSERT_EQ(r.gain_crossovers.size(), 1u);
  ExpectRel(r.gain_crossovers[0].omega_rad_s, std::sqrt(3.0), kRel, "w_c");
  const double pm = 120.0 - kDeg * t * std::sqrt(3.0);
  EXPECT_NEAR(r.gain_crossovers[0].phase_margin_deg, pm, kDegAbs);
  ASSERT_GE(r.phase_crossovers.size(), 5u);
  for (std::size_t j = 0; j < r.phase_crossovers.size(); ++j) {
    const double level = (2.0 * static_cast<double>(j) + 1.0) * kPi;
    // atan(w) + t w - level is increasing: bisection in long double.
    long double a = 0.0L;
    long double b = 1e6L;
    for (int it = 0; it < 200; ++it) {
      const long double m = 0.5L * (a + b);
      (std::atan(m) + t * m < level ? a : b) = m;
    }
    const double w = static_cast<double>(a);
    ExpectRel(r.phase_crossovers[j].omega_rad_s, w, kRel, "w_k");
    ExpectRel(r.phase_crossovers[j].gain_margin, std::sqrt(1.0 + w * w) / 2.0, kRel, "GM_k");
  }
  EXPECT_TRUE(*r.closed_loop_stable);
}

// Open-loop unstable: 2/(s - 1) is stabilised (closed loop s + 1): P = 1, one counterclockwise
// crossing at w = 0 (L(0) = -2); 0.5/(s - 1) is not (closed loop s - 0.5).
TEST(Margins, UnstableOpenLoop) {
  const MarginReport r = Margins(testing::Tf({2.0}, {1, -1}));
  EXPECT_EQ(r.nyquist.open_loop_rhp_poles, 1);
  EXPECT_EQ(r.nyquist.clockwise_encirclements, -1);
  EXPECT_TRUE(*r.closed_loop_stable);
  ExpectRel(r.gain_margin, 0.5, kRel, "GM at w = 0");
  EXPECT_NEAR(r.phase_margin_deg, 60.0, kDegAbs);
  const MarginReport r2 = Margins(testing::Tf({0.5}, {1, -1}));
  EXPECT_FALSE(*r2.closed_loop_stable);
  EXPECT_EQ(r2.nyquist.closed_loop_rhp_poles, 1);
}

// -2 (s + 1)/(s + 3): biproper with L(inf) = -2 < -1; the closed loop (s + 3) - 2 (s + 1) = 1 - s
// has a RHP pole, seen as the crossing at w = inf.
TEST(Margins, BiproperCrossingAtInfinity) {
  const MarginReport r = Margins(testing::Tf({-2.0, -2.0}, {1, 3}));
  EXPECT_EQ(r.nyquist.closed_loop_rhp_poles, 1);
  EXPECT_EQ(r.closed_loop_poles.rhp, 1);
  EXPECT_FALSE(*r.closed_loop_stable);
}

TEST(Margins, UserRangeLimitsTheListsNotTheVerdict) {
  MarginOptions o;
  o.omega_min_rad_s = 1.0;
  o.omega_max_rad_s = 30.0;
  const MarginReport r = Margins(testing::Tf({2.0}, {1, 0}, 0.3), o);
  EXPECT_EQ(r.range.lo_rad_s, 1.0);
  EXPECT_EQ(r.range.hi_rad_s, 30.0);
  ASSERT_EQ(r.phase_crossovers.size(), 2u);  // (pi/2 + 2 pi k)/0.3 = 5.24, 26.18
  ExpectRel(r.phase_crossovers[1].omega_rad_s, (kPi / 2 + 2 * kPi) / 0.3, kRel, "w_1");
  EXPECT_TRUE(*r.nyquist.stable);
}

TEST(Margins, OptionsAreValidated) {
  std::string why;
  MarginOptions o;
  EXPECT_TRUE(o.IsValid(&why));
  o.omega_min_rad_s = 10.0;
  o.omega_max_rad_s = 1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THROW(Margins(testing::Tf({1.0}, {1, 1}), o), InputError);
  o.omega_min_rad_s = std::nan("");
  EXPECT_FALSE(o.IsValid(&why));
  o.omega_min_rad_s = -1.0;
  o.omega_max_rad_s = 10.0;
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  o.pade_order = -1;
  EXPECT_FALSE(o.IsValid(&why));
  o.pade_order = 41;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("pade_order"), std::string::npos);
}

// An improper loop has gain crossovers but no Nyquist verdict: the rest of the report stands.
// 0.1 (s + 1)^2/(s + 10): |L|^2 = 0.01 (1 + w^2)^2/(100 + w^2) = 1 at w^2 = x with
// 0.01 x^2 + 0.02 x + 0.01 = 100 + x.
TEST(Margins, OneFailingQuantityDoesNotSinkTheRest) {
  const MarginReport r = Margins(testing::Tf({0.1, 0.2, 0.1}, {1, 10}));
  const std::vector<double> x = PositiveRoots({0.01L - 100.0L, 0.02L - 1.0L, 0.01L}, 1e-6, 1e8);
  ASSERT_EQ(x.size(), 1u);
  ASSERT_EQ(r.gain_crossovers.size(), 1u);
  ExpectRel(r.gain_crossovers[0].omega_rad_s, std::sqrt(x[0]), kRel, "w_c");
  EXPECT_FALSE(r.nyquist.applied);
  EXPECT_FALSE(r.closed_loop_stable.has_value());
  EXPECT_FALSE(r.nyquist.reason.empty());
}

// --delay pade:N: the margins are those of the rational substitute. For K e^(-sT)/s with the
// crossover well inside the Pade band, the phase margin is within the band's phase error
// (tol::kPadePhaseErrorDeg = 1 deg) of the exact 90 - K T, the phase crossovers are finitely
// many, and the two verdicts (Nyquist, closed-loop poles of the same rational loop) agree.
TEST(Margins, PadeDelayModel) {
  MarginOptions o;
  o.pade_order = 6;
  const double k = 2.0;
  const double t = 0.3;
  const MarginReport r = Margins(testing::Tf({k}, {1, 0}, t), o);
  EXPECT_EQ(r.delay_model, "pade:6");
  EXPECT_EQ(r.closed_loop_poles.model, "rational");
  ASSERT_EQ(r.gain_crossovers.size(), 1u);
  EXPECT_NEAR(r.gain_crossovers[0].omega_rad_s, k, 1e-12);  // an all-pass keeps |L|
  EXPECT_NEAR(r.phase_margin_deg, 90.0 - k * t * kDeg, 1.0);
  EXPECT_LE(r.phase_crossovers.size(), 6u);
  ASSERT_TRUE(r.nyquist.stable.has_value());
  ASSERT_TRUE(r.closed_loop_poles.stable.has_value());
  EXPECT_EQ(*r.nyquist.stable, *r.closed_loop_poles.stable);
  EXPECT_TRUE(*r.closed_loop_stable);
  const MarginReport exact = Margins(testing::Tf({k}, {1, 0}, t));
  EXPECT_EQ(exact.delay_model, "exact");
  EXPECT_EQ(exact.closed_loop_poles.model.rfind("pade:", 0), 0u);  // second opinion
  EXPECT_EQ(*exact.closed_loop_poles.stable, true);
}

}  // namespace
}  // namespace locus
