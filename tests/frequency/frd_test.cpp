// Frequency-response data (frd.hpp): margins of the interpolated data against closed forms.
//
// The loop L = K e^(-T s) / (s (s + 1)), sampled at given frequencies from its closed form
//   dB(x) = 20 log10 K - 20 log10(e) (x + ln(1 + e^(2x)) / 2),   x = ln w,
//   phase(x) = -90 - atan(e^x) 180/pi - T e^x 180/pi  deg,
// has its gain crossover at w_c^2 = (sqrt(1 + 4 K^2) - 1)/2 with PM = 90 - atan(w_c) - T w_c (deg)
// and its phase crossovers where atan(w) + T w = pi/2 + 2 pi k, with GM = w sqrt(1 + w^2) / K.
// The error bound tested is the one frd.hpp states: the crossing of the interpolant is within
// (h^2/8) max|f''| / min|f'| in ln w of the true one (f = dB or phase as a function of x; the
// max and min taken over the crossing's neighbourhood, here from the closed-form derivatives).
#include "locus/frequency/frd.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "locus/core/error.hpp"
#include "locus/frequency/closed_loop.hpp"
#include "locus/frequency/margins.hpp"
#include "margins_test_util.hpp"

namespace locus {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = 180.0 / kPi;
const double kDbPerNeper = 20.0 / std::log(10.0);

struct Loop {
  double k = 2.0, t = 0.1;
  double Db(double w) const { return 20.0 * std::log10(k / (w * std::sqrt(1.0 + w * w))); }
  double Deg(double w) const { return -90.0 - std::atan(w) * kDeg - t * w * kDeg; }
  // Derivatives in x = ln w.
  double DbDx(double w) const { return -kDbPerNeper * (1.0 + w * w / (1.0 + w * w)); }
  double DbDx2(double w) const {
    const double u = w * w;
    return -kDbPerNeper * 2.0 * u / ((1.0 + u) * (1.0 + u));
  }
  double DegDx(double w) const { return -(w / (1.0 + w * w) + t * w) * kDeg; }
  double DegDx2(double w) const {
    return -(w * (1.0 - w * w) / ((1.0 + w * w) * (1.0 + w * w)) + t * w) * kDeg;
  }
  double GainCrossover() const { return std::sqrt((std::sqrt(1.0 + 4.0 * k * k) - 1.0) / 2.0); }
  double PhaseMargin() const {
    const double wc = GainCrossover();
    return 90.0 - std::atan(wc) * kDeg - t * wc * kDeg;
  }
  // The k-th phase crossover (bisection to the last bit: the left side increases in w).
  double PhaseCrossover(int turn) const {
    double lo = 1e-6, hi = 1e6;
    const double target = kPi / 2.0 + 2.0 * kPi * turn;
    for (int i = 0; i < 200; ++i) {
      const double mid = std::sqrt(lo * hi);
      (std::atan(mid) + t * mid < target ? lo : hi) = mid;
    }
    return std::sqrt(lo * hi);
  }
  double GainMarginDb(double wp) const { return -Db(wp); }
};

// Samples at w_i = w0 e^(i h), i = 0 .. n - 1.
FrequencyResponseData Sample(const Loop& l, double w0, double h, int n) {
  std::vector<double> w, db, deg;
  for (int i = 0; i < n; ++i) {
    w.push_back(w0 * std::exp(i * h));
    db.push_back(l.Db(w.back()));
    deg.push_back(l.Deg(w.back()));
  }
  return FrdFromPolar(w, db, deg, "sampled loop");
}

// Log grid over [lo, hi] with `per_decade` points per decade.
FrequencyResponseData SampleDecades(const Loop& l, double lo, double hi, int per_decade) {
  const double h = std::log(10.0) / per_decade;
  const int n = static_cast<int>(std::round(std::log(hi / lo) / h)) + 1;
  return Sample(l, lo, h, n);
}

// max |f| over [w e^-h, w e^h] (201 samples of a closed form).
template <class F>
double MaxAround(double w, double h, F f) {
  double m = 0.0;
  for (int i = -100; i <= 100; ++i) m = std::max(m, std::abs(f(w * std::exp(h * i / 100.0))));
  return m;
}
template <class F>
double MinAround(double w, double h, F f) {
  double m = INFINITY;
  for (int i = -100; i <= 100; ++i) m = std::min(m, std::abs(f(w * std::exp(h * i / 100.0))));
  return m;
}

TEST(FrdMargins, CrossoversConvergeAsHSquared) {
  // Grids placed so that the gain crossover is mid-interval at every step: the error is then
  // (h^2/8) g''/g' to leading order and falls by 4 each time h halves.
  const Loop l;
  const double wc = l.GainCrossover();
  double previous = 0.0;
  for (double h : {0.2, 0.1, 0.05}) {
    const int below = static_cast<int>(std::ceil(std::log(wc / 0.01) / h));
    const double w0 = wc * std::exp(-(below - 0.5) * h);
    const FrequencyResponseData d =
        Sample(l, w0, h, below + static_cast<int>(std::log(100.0 / wc) / h));
    const MarginReport r = FrdMargins(d);
    ASSERT_EQ(r.gain_crossovers.size(), 1u);
    const double err = std::abs(std::log(r.gain_crossovers[0].omega_rad_s / wc));
    const double predicted = h * h / 8.0 * std::abs(l.DbDx2(wc) / l.DbDx(wc));
    EXPECT_NEAR(err / predicted, 1.0, 0.05) << "h = " << h;
    if (previous > 0.0) {
      EXPECT_NEAR(previous / err, 4.0, 0.2) << "h = " << h;
    }
    previous = err;
  }
}

TEST(FrdMargins, ErrorWithinTheStatedBoundOnCoarseAndDenseGrids) {
  const Loop l;
  const double wc = l.GainCrossover();
  for (int per_decade : {3, 5, 10, 40, 200}) {
    const double h = std::log(10.0) / per_decade;
    // The data must turn less than 180 deg per row (frd.hpp): the delay's 0.1 w (e^h - 1) rad
    // between rows limits the top frequency of a coarse grid.
    const double top = std::min(1000.0, 0.5 * kPi / (0.1 * (std::exp(h) - 1.0)));
    const MarginReport r = FrdMargins(SampleDecades(l, 0.01, top, per_decade));
    ASSERT_EQ(r.gain_crossovers.size(), 1u) << per_decade;
    // Gain crossover and phase margin.
    const double dx_bound = h * h / 8.0 * MaxAround(wc, h, [&](double w) { return l.DbDx2(w); }) /
                            MinAround(wc, h, [&](double w) { return l.DbDx(w); });
    const GainCrossover& g = r.gain_crossovers[0];
    EXPECT_LE(std::abs(std::log(g.omega_rad_s / wc)), dx_bound) << per_decade;
    const double pm_bound = h * h / 8.0 * MaxAround(wc, h, [&](double w) { return l.DegDx2(w); }) +
                            MaxAround(wc, h, [&](double w) { return l.DegDx(w); }) * dx_bound;
    EXPECT_LE(std::abs(g.phase_margin_deg - l.PhaseMargin()), pm_bound) << per_decade;
    EXPECT_NEAR(g.delay_margin_s, g.phase_margin_deg / kDeg / g.omega_rad_s, 1e-15);
    // Every phase crossover well inside the data, with its gain margin.
    int listed = 0;
    while (l.PhaseCrossover(listed) < top / 2.0) ++listed;
    ASSERT_GE(listed, 1);
    ASSERT_GE(r.phase_crossovers.size(), static_cast<std::size_t>(listed)) << per_decade;
    for (int k = 0; k < listed; ++k) {
      const double wp = l.PhaseCrossover(k);
      const PhaseCrossover& p = r.phase_crossovers[static_cast<std::size_t>(k)];
      EXPECT_EQ(p.phase_deg, -180.0 - 360.0 * k);
      const double px_bound = h * h / 8.0 *
                              MaxAround(wp, h, [&](double w) { return l.DegDx2(w); }) /
                              MinAround(wp, h, [&](double w) { return l.DegDx(w); });
      EXPECT_LE(std::abs(std::log(p.omega_rad_s / wp)), px_bound) << per_decade << " k " << k;
      const double gm_bound = h * h / 8.0 * MaxAround(wp, h, [&](double w) { return l.DbDx2(w); }) +
                              MaxAround(wp, h, [&](double w) { return l.DbDx(w); }) * px_bound;
      EXPECT_LE(std::abs(p.gain_margin_db - l.GainMarginDb(wp)), gm_bound) << per_decade;
    }
    if (per_decade == 200) {  // dense: close to the exact values
      EXPECT_NEAR(g.omega_rad_s / wc, 1.0, 1e-5);
      EXPECT_NEAR(g.phase_margin_deg, l.PhaseMargin(), 1e-3);
      EXPECT_NEAR(r.gain_margin_db, l.GainMarginDb(l.PhaseCrossover(0)), 1e-3);
    }
  }
}

TEST(FrdMargins, AgreesWithTheModelMarginsWhenDense) {
  // The same loop through Margins(TransferFunction) (verified against closed forms elsewhere).
  const Loop l;
  const MarginReport model = Margins(testing::Tf({2.0}, {1.0, 1.0, 0.0}, 0.1));
  const MarginReport data = FrdMargins(SampleDecades(l, 0.01, 100.0, 400));
  EXPECT_NEAR(data.phase_margin_deg, model.phase_margin_deg, 2e-4);
  EXPECT_NEAR(data.gain_margin_db, model.gain_margin_db, 2e-4);
  EXPECT_NEAR(data.delay_margin_s, model.delay_margin_s, 1e-5);
  EXPECT_EQ(data.delay_model, "data");
}

TEST(FrdMargins, StabilityNeedsPAndBothEnds) {
  const Loop l;
  FrequencyResponseData d = SampleDecades(l, 0.01, 100.0, 20);
  MarginReport r = FrdMargins(d);
  EXPECT_FALSE(r.closed_loop_stable.has_value());
  ASSERT_TRUE(r.nyquist.clockwise_encirclements.has_value());
  EXPECT_EQ(*r.nyquist.clockwise_encirclements, 0);
  EXPECT_NE(r.nyquist.reason.find("open-loop-rhp-poles"), std::string::npos);
  d.open_loop_rhp_poles = 0;
  r = FrdMargins(d);
  ASSERT_TRUE(r.closed_loop_stable.has_value());
  EXPECT_TRUE(*r.closed_loop_stable);
  // The data end at |L| > 1: the high end is not known.
  FrequencyResponseData top = SampleDecades(l, 0.01, 1.0, 20);
  top.open_loop_rhp_poles = 0;
  r = FrdMargins(top);
  EXPECT_FALSE(r.closed_loop_stable.has_value());
  EXPECT_NE(r.nyquist.reason.find("|L| >= 1"), std::string::npos) << r.nyquist.reason;
  // The data start above the low asymptote (slope -1.6 at 1 rad/s).
  FrequencyResponseData bottom = SampleDecades(l, 1.0, 100.0, 20);
  bottom.open_loop_rhp_poles = 0;
  r = FrdMargins(bottom);
  EXPECT_FALSE(r.closed_loop_stable.has_value());
  EXPECT_NE(r.nyquist.reason.find("low end"), std::string::npos) << r.nyquist.reason;
}

TEST(FrdMargins, UnstableClosedLoopCountsItsPoles) {
  // K = 20: PM < 0; the model says 2 closed-loop poles in the right half-plane.
  Loop l;
  l.k = 20.0;
  const MarginReport model = Margins(testing::Tf({20.0}, {1.0, 1.0, 0.0}, 0.1));
  ASSERT_TRUE(model.closed_loop_stable.has_value());
  EXPECT_FALSE(*model.closed_loop_stable);
  FrequencyResponseData d = SampleDecades(l, 0.01, 1000.0, 20);
  d.open_loop_rhp_poles = 0;
  const MarginReport r = FrdMargins(d);
  ASSERT_TRUE(r.closed_loop_stable.has_value());
  EXPECT_FALSE(*r.closed_loop_stable);
  EXPECT_EQ(r.nyquist.closed_loop_rhp_poles, model.nyquist.closed_loop_rhp_poles);
  EXPECT_EQ(r.nyquist.closed_loop_rhp_poles, 2);
}

// L = K/(s - 1): one open-loop pole at +1; 1 + L = (s - 1 + K)/(s - 1) is stable iff K > 1.
FrequencyResponseData UnstablePole(double k) {
  std::vector<double> w;
  std::vector<Complex> l;
  for (int i = 0; i <= 120; ++i) {
    w.push_back(1e-3 * std::pow(10.0, i / 20.0));
    l.push_back(k / Complex(-1.0, w.back()));
  }
  return FrdFromComplex(w, l, "K/(s - 1)");
}

TEST(FrdMargins, OpenLoopUnstablePoleCountedWithTheStatedP) {
  FrequencyResponseData d = UnstablePole(2.0);
  d.open_loop_rhp_poles = 1;
  MarginReport r = FrdMargins(d);
  ASSERT_TRUE(r.closed_loop_stable.has_value());
  EXPECT_TRUE(*r.closed_loop_stable);
  EXPECT_EQ(r.nyquist.clockwise_encirclements, -1);
  d.open_loop_rhp_poles = 0;  // wrong P: Z = -1 is impossible, said so
  r = FrdMargins(d);
  EXPECT_FALSE(r.closed_loop_stable.has_value());
  EXPECT_NE(r.nyquist.reason.find("contradict"), std::string::npos);
  FrequencyResponseData weak = UnstablePole(0.5);
  weak.open_loop_rhp_poles = 1;
  r = FrdMargins(weak);
  ASSERT_TRUE(r.closed_loop_stable.has_value());
  EXPECT_FALSE(*r.closed_loop_stable);
  EXPECT_EQ(r.nyquist.closed_loop_rhp_poles, 1);
}

// max over w of f(L(jw)) for the closed-form loop: golden-section search in ln w on [lo, hi]
// (one maximum there), to the last bits.
template <class F>
double ClosedFormPeak(const Loop& l, double lo, double hi, F f) {
  auto value = [&](double x) {
    const double w = std::exp(x);
    return f(std::polar(std::pow(10.0, l.Db(w) / 20.0), l.Deg(w) / kDeg));
  };
  double a = std::log(lo), b = std::log(hi);
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int i = 0; i < 200; ++i) {
    const double c = b - g * (b - a), e = a + g * (b - a);
    if (value(c) >= value(e)) {
      b = e;
    } else {
      a = c;
    }
  }
  return value(0.5 * (a + b));
}

TEST(FrdClosedLoop, PeaksConvergeToTheModelValues) {
  const Loop l;
  // The closed forms' peaks (50-digit mpmath: Ms = 2.19619548509 at 1.48921431249 rad/s, Mt =
  // 1.85023550706 at 1.29059959584 rad/s, tests/frequency/closed_loop_test.cpp).
  const double ms = ClosedFormPeak(l, 0.5, 3.0, [](Complex x) { return 1.0 / std::abs(1.0 + x); });
  const double mt = ClosedFormPeak(l, 0.5, 3.0, [](Complex x) { return std::abs(x / (1.0 + x)); });
  EXPECT_NEAR(ms, 2.19619548509, 1e-10);
  EXPECT_NEAR(mt, 1.85023550706, 1e-10);

  double previous = INFINITY;
  for (int per_decade : {10, 40, 160}) {
    const auto [c, disk] = FrdClosedLoop(SampleDecades(l, 0.01, 100.0, per_decade), 0.0, true);
    const double err = std::abs(c.sensitivity.value / ms - 1.0);
    EXPECT_LT(err, previous / 4.0) << per_decade;  // O(h^2): about x16 per 4x denser grid
    previous = err;
    EXPECT_EQ(c.sensitivity.where, "interior");
    EXPECT_NEAR(c.stability_margin * c.sensitivity.value, 1.0, 1e-15);
    EXPECT_NEAR(c.complementary.value / mt, 1.0, 40.0 / (per_decade * per_decade));
    EXPECT_TRUE(std::isnan(c.bandwidth_rad_s));
    EXPECT_TRUE(disk.margin.alpha > 0.0);
  }
  EXPECT_LT(previous, 1e-5);
}

TEST(FrdClosedLoop, DiskMarginOfTheSkewsMatchesMsAndMt) {
  // sigma = 1: alpha = 1/Ms; sigma = -1: alpha = 1/Mt (disk_margins.hpp).
  const Loop l;
  const FrequencyResponseData d = SampleDecades(l, 0.01, 100.0, 40);
  const auto [c, s_disk] = FrdClosedLoop(d, 1.0, true);
  EXPECT_NEAR(s_disk.margin.alpha * c.sensitivity.value, 1.0, 1e-12);
  const auto [c2, t_disk] = FrdClosedLoop(d, -1.0, true);
  EXPECT_NEAR(t_disk.margin.alpha * c2.complementary.value, 1.0, 1e-12);
  const auto [c3, unstable] = FrdClosedLoop(d, 0.0, false);
  EXPECT_EQ(unstable.margin.alpha, 0.0);
}

TEST(FrdData, PhaseUnwrappedAlongTheRows) {
  // A delay makes the wrapped phase jump by 360 deg; the unwrapped phase is the closed form.
  const Loop l;
  std::vector<double> w, db, wrapped, exact;
  for (int i = 0; i <= 60; ++i) {
    w.push_back(0.1 * std::pow(10.0, i / 20.0));
    db.push_back(l.Db(w.back()));
    exact.push_back(l.Deg(w.back()));
    wrapped.push_back(std::remainder(exact.back(), 360.0));
  }
  wrapped[0] = exact[0];
  const FrequencyResponseData d = FrdFromPolar(w, db, wrapped, "wrapped");
  for (std::size_t i = 0; i < w.size(); ++i) EXPECT_NEAR(d.phase_deg[i], exact[i], 1e-9) << i;
}

TEST(FrdData, InterpolantPassesThroughThePointsAndNeverExtrapolates) {
  const FrequencyResponseData d = FrdFromPolar({1.0, 10.0}, {0.0, -20.0}, {-90.0, -180.0}, "two");
  const auto [db, deg] = d.PolarAt(std::sqrt(10.0));
  EXPECT_DOUBLE_EQ(db, -10.0);
  EXPECT_DOUBLE_EQ(deg, -135.0);
  EXPECT_EQ(d.PolarAt(10.0).first, -20.0);
  const BodeData b = FrdBode(d);
  EXPECT_EQ(b.omega_rad_s, (std::vector<double>{1.0, 10.0}));
  EXPECT_THROW(FrdBode(d, 20.0, 30.0), InputError);
  EXPECT_THROW(FrdMargins(d, {.omega_min_rad_s = 20.0, .omega_max_rad_s = 30.0}), InputError);
  // A point exactly on 0 dB and on -180 deg is one crossover each.
  const MarginReport r = FrdMargins(d);
  ASSERT_EQ(r.gain_crossovers.size(), 1u);
  EXPECT_EQ(r.gain_crossovers[0].omega_rad_s, 1.0);
  ASSERT_EQ(r.phase_crossovers.size(), 1u);
  EXPECT_EQ(r.phase_crossovers[0].omega_rad_s, 10.0);
  EXPECT_DOUBLE_EQ(r.phase_crossovers[0].gain_margin_db, 20.0);
}

TEST(FrdData, BadDataRefused) {
  EXPECT_THROW(FrdFromPolar({1.0}, {0.0}, {0.0}, "one"), InputError);
  EXPECT_THROW(FrdFromPolar({1.0, 1.0}, {0.0, 0.0}, {0.0, 0.0}, "dup"), InputError);
  EXPECT_THROW(FrdFromPolar({2.0, 1.0}, {0.0, 0.0}, {0.0, 0.0}, "down"), InputError);
  EXPECT_THROW(FrdFromPolar({0.0, 1.0}, {0.0, 0.0}, {0.0, 0.0}, "zero"), InputError);
  EXPECT_THROW(FrdFromPolar({1.0, 2.0}, {NAN, 0.0}, {0.0, 0.0}, "nan"), InputError);
  EXPECT_THROW(FrdFromComplex({1.0, 2.0}, {Complex(0.0, 0.0), Complex(1.0, 0.0)}, "0"), InputError);
}

}  // namespace
}  // namespace locus
