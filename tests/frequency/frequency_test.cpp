// Frequency response: unwrapped phase against closed forms (branch conventions of
// frequency.hpp), exact delays, the default range, and the Bode grid.
#include "locus/frequency/frequency.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "locus/core/error.hpp"
#include "margins_test_util.hpp"

namespace locus {
namespace {

using testing::ExpectRel;
using testing::Tf;

constexpr double kDeg = 180.0 / std::numbers::pi;

TEST(Frequency, PhaseBranchConventions) {
  for (double w : {1e-3, 0.3, 1.0, 7.0, 1e3}) {
    SCOPED_TRACE("w = " + std::to_string(w));
    // K (1 - s)/s: -90 - atan(w)
    EXPECT_NEAR(FrequencyEvaluator(Tf({-2, 2}, {1, 0})).PhaseDeg(w), -90.0 - kDeg * std::atan(w),
                1e-10);
    // 1/(s - 1): -180 + atan(w)
    EXPECT_NEAR(FrequencyEvaluator(Tf({1}, {1, -1})).PhaseDeg(w), -180.0 + kDeg * std::atan(w),
                1e-10);
    // -1/(s + 1): 180 - atan(w)
    EXPECT_NEAR(FrequencyEvaluator(Tf({-1}, {1, 1})).PhaseDeg(w), 180.0 - kDeg * std::atan(w),
                1e-10);
    // (1 - s)/(1 + s): -2 atan(w)
    EXPECT_NEAR(FrequencyEvaluator(Tf({-1, 1}, {1, 1})).PhaseDeg(w), -2.0 * kDeg * std::atan(w),
                1e-10);
    // (s^2 - 2 s + 5) / (s + 3)^2: a right-half-plane pair turns 0 -> -180 deg
    const double pair = -kDeg * std::atan2(2.0 * w, 5.0 - w * w);
    EXPECT_NEAR(FrequencyEvaluator(Tf({1, -2, 5}, {1, 6, 9})).PhaseDeg(w),
                pair - 2.0 * kDeg * std::atan(w / 3.0), 1e-10);
  }
}

// (s + 1)^-10: phase -10 atan(w) (to -900 deg), magnitude -10 log10(1 + w^2) dB.
TEST(Frequency, HighOrderUnwrapped) {
  const FrequencyEvaluator ev(
      TransferFunction(Polynomial::Constant(1.0), Polynomial::FromAscending({1, 1}).Pow(10)));
  for (double w : {1e-4, 0.5, 1.0, 3.0, 100.0, 1e5}) {
    EXPECT_NEAR(ev.PhaseDeg(w), -10.0 * kDeg * std::atan(w), 1e-9);
    EXPECT_NEAR(ev.MagnitudeDb(w), -100.0 * std::log10(1.0 + w * w), 1e-9);
  }
}

// e^(-T s)/(s + 1): the delay's phase is exact at any frequency, -atan(w) - w T.
TEST(Frequency, ExactDelayPhase) {
  const FrequencyEvaluator ev(Tf({1}, {1, 1}, 0.5));
  for (double w : {0.1, 10.0, 1e3, 1e5}) {
    const double expected = -std::atan(w) - 0.5 * w;
    EXPECT_NEAR(ev.PhaseRad(w), expected, 1e-12 * std::abs(expected) + 1e-12);
  }
}

// 1/(s^2 + 1): 0 deg below 1 rad/s, -180 above (the poles are on the axis).
TEST(Frequency, AxisPolesStepThePhase) {
  const FrequencyEvaluator ev(Tf({1}, {1, 0, 1}));
  EXPECT_NEAR(ev.PhaseDeg(0.5), 0.0, 1e-12);
  EXPECT_NEAR(ev.PhaseDeg(2.0), -180.0, 1e-12);
  EXPECT_NEAR(ev.RootPhaseRad(1.0, -1), 0.0, 1e-15);
  EXPECT_NEAR(ev.RootPhaseRad(1.0, 1), -std::numbers::pi, 1e-15);
}

// Order-32 product at 1e6 rad/s: |L| ~ 1e-160 is below no double's range here, but the log is
// evaluated without forming it.
TEST(Frequency, ExtremeMagnitudeStaysFinite) {
  Polynomial den = Polynomial::Constant(1.0);
  for (int i = 0; i < 40; ++i) den *= Polynomial::FromAscending({10.0, 1.0});
  const FrequencyEvaluator ev(TransferFunction(Polynomial::Constant(1.0), den));
  const double w = 1e9;
  const double expected = -20.0 * std::log10(std::hypot(10.0, w));  // per factor, dB
  EXPECT_NEAR(ev.MagnitudeDb(w), 40.0 * expected, 1e-9 * std::abs(40.0 * expected));
}

TEST(Frequency, DefaultRange) {
  const FrequencyRange r = DefaultFrequencyRange(Tf({2}, {1, 3, 2, 0}));
  EXPECT_DOUBLE_EQ(r.lo_rad_s, 0.01);
  EXPECT_DOUBLE_EQ(r.hi_rad_s, 200.0);
  EXPECT_TRUE(r.certified);
  // 1e-3/s: no nonzero root; the range is built around the crossover 1e-3 rad/s.
  const FrequencyRange r2 = DefaultFrequencyRange(Tf({1e-3}, {1, 0}));
  EXPECT_LT(r2.lo_rad_s, 1e-3);
  EXPECT_GT(r2.hi_rad_s, 1e-3);
  // A gain crossover far below the poles: 1e-4 (s + 1)/(s (s + 10)) crosses at ~1e-5 rad/s.
  const FrequencyRange r3 = DefaultFrequencyRange(Tf({1e-4, 1e-4}, {1, 10, 0}));
  EXPECT_LT(r3.lo_rad_s, 1e-5);
  EXPECT_NE(r3.rule.find("widened"), std::string::npos);
  // With a delay T the top covers (2 * 5 + 1) pi / T.
  const FrequencyRange r4 = DefaultFrequencyRange(Tf({1}, {1, 1}, 0.2));
  EXPECT_GE(r4.hi_rad_s, 11.0 * std::numbers::pi / 0.2 * (1 - 1e-15));
  EXPECT_NE(r4.rule.find("delay"), std::string::npos);
}

TEST(Frequency, BodeGrid) {
  const double zeta = 1e-4;
  const double wn = 10.0;
  const BodeData b = Bode(Tf({0.1}, {1, 2 * zeta * wn, wn * wn, 0}));
  ASSERT_EQ(b.omega_rad_s.size(), b.magnitude_db.size());
  ASSERT_EQ(b.omega_rad_s.size(), b.phase_deg.size());
  EXPECT_TRUE(std::is_sorted(b.omega_rad_s.begin(), b.omega_rad_s.end()));
  EXPECT_GT(b.added_points, 0);
  // Denser near the resonance: many points within +-10 zeta wn of wn.
  const auto near = std::count_if(b.omega_rad_s.begin(), b.omega_rad_s.end(),
                                  [&](double w) { return std::abs(w - wn) <= 10 * zeta * wn; });
  EXPECT_GE(near, 20);
  // The phase crossover (exactly wn) is a grid point; phase and magnitude steps are bounded.
  EXPECT_TRUE(std::any_of(b.omega_rad_s.begin(), b.omega_rad_s.end(),
                          [&](double w) { return std::abs(w - wn) <= 1e-11 * wn; }));
  for (std::size_t i = 0; i + 1 < b.omega_rad_s.size(); ++i) {
    EXPECT_LE(std::abs(b.phase_deg[i + 1] - b.phase_deg[i]), 5.0 + 1e-9);
    EXPECT_LE(std::abs(b.magnitude_db[i + 1] - b.magnitude_db[i]), 1.0 + 1e-9);
  }
  // Values against the closed form at every point.
  for (std::size_t i = 0; i < b.omega_rad_s.size(); i += 7) {
    const double w = b.omega_rad_s[i];
    const double mag = 0.1 / (w * std::hypot(wn * wn - w * w, 2 * zeta * wn * w));
    EXPECT_NEAR(b.magnitude_db[i], 20 * std::log10(mag), 1e-9);
    EXPECT_NEAR(b.phase_deg[i], -90.0 - kDeg * std::atan2(2 * zeta * wn * w, wn * wn - w * w),
                1e-8);
  }
}

TEST(Frequency, BodeOptions) {
  BodeOptions o;
  o.omega_min_rad_s = 1.0;
  o.omega_max_rad_s = 10.0;
  o.points = 11;
  o.adaptive = false;
  const BodeData b = Bode(Tf({1}, {1, 1}), o);
  ASSERT_EQ(b.omega_rad_s.size(), 11u);
  EXPECT_DOUBLE_EQ(b.omega_rad_s.front(), 1.0);
  EXPECT_DOUBLE_EQ(b.omega_rad_s.back(), 10.0);
  ExpectRel(b.omega_rad_s[5], std::sqrt(10.0), 1e-14, "log spacing");
  std::string why;
  o.omega_min_rad_s = 10.0;
  o.omega_max_rad_s = 1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THROW(Bode(Tf({1}, {1, 1}), o), InputError);
  o.omega_min_rad_s = 1.0;
  o.omega_max_rad_s = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(o.IsValid(&why));
  o.omega_max_rad_s = 10.0;
  o.points = 1;
  EXPECT_FALSE(o.IsValid(&why));
}

// Points exactly on an axis pole are left out; the response around it is finite.
TEST(Frequency, BodeLeavesOutAxisRoots) {
  BodeOptions o;
  o.omega_min_rad_s = 0.1;
  o.omega_max_rad_s = 10.0;
  o.points = 3;  // 0.1, 1, 10: the middle one is the pole
  const BodeData b = Bode(Tf({1}, {1, 0, 1}), o);
  for (std::size_t i = 0; i < b.omega_rad_s.size(); ++i) {
    EXPECT_NE(b.omega_rad_s[i], 1.0);
    EXPECT_TRUE(std::isfinite(b.magnitude_db[i]));
  }
}

}  // namespace
}  // namespace locus
