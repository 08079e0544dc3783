// Nyquist and Nichols data against closed forms, and their CSV/JSON writers.
#include "locus/frequency/frequency_curves.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "locus/io/curves_io.hpp"
#include "margins_test_util.hpp"

namespace locus {
namespace {

using testing::Tf;

// 2 exp(-0.5 s)/(s + 1): L(jw) = 2 (cos 0.5w - j sin 0.5w)(1 - jw)/(1 + w^2).
TEST(FrequencyCurves, NyquistMatchesClosedFormWithExactDelay) {
  const NyquistData d = NyquistCurve(Tf({2}, {1, 1}, 0.5));
  ASSERT_GT(d.omega_rad_s.size(), 100u);
  ASSERT_EQ(d.real.size(), d.omega_rad_s.size());
  ASSERT_EQ(d.imag.size(), d.omega_rad_s.size());
  for (std::size_t i = 0; i < d.omega_rad_s.size(); ++i) {
    const double w = d.omega_rad_s[i];
    const double c = std::cos(0.5 * w), s = std::sin(0.5 * w), m = 2.0 / (1.0 + w * w);
    const double re = m * (c - w * s);   // Re[(c - j s)(1 - j w)] = c - w s
    const double im = m * (-s - w * c);  // Im = -s - w c
    const double scale = 2.0 / std::sqrt(1.0 + w * w);
    EXPECT_NEAR(d.real[i], re, 1e-13 * scale) << "w = " << w;
    EXPECT_NEAR(d.imag[i], im, 1e-13 * scale) << "w = " << w;
  }
}

TEST(FrequencyCurves, NyquistUsesTheBodeGridAndRange) {
  BodeOptions o;
  o.omega_min_rad_s = 0.1;
  o.omega_max_rad_s = 10.0;
  o.points = 50;
  const NyquistData d = NyquistCurve(Tf({1}, {1, 2, 1}), o);
  const BodeData b = Bode(Tf({1}, {1, 2, 1}), o);
  EXPECT_EQ(d.omega_rad_s, b.omega_rad_s);
  EXPECT_DOUBLE_EQ(d.omega_rad_s.front(), 0.1);
  EXPECT_DOUBLE_EQ(d.omega_rad_s.back(), 10.0);
  EXPECT_EQ(d.base_points, 50);
}

// Nichols of 1/(s (s + 1)): magnitude -10 log10(w^2 (1 + w^2)), phase -90 - atan(w) deg.
TEST(FrequencyCurves, NicholsMatchesClosedForm) {
  const BodeData d = NicholsCurve(Tf({1}, {1, 1, 0}));
  ASSERT_GT(d.omega_rad_s.size(), 100u);
  for (std::size_t i = 0; i < d.omega_rad_s.size(); ++i) {
    const double w = d.omega_rad_s[i];
    EXPECT_NEAR(d.magnitude_db[i], -10.0 * std::log10(w * w * (1.0 + w * w)), 1e-10);
    EXPECT_NEAR(d.phase_deg[i], -90.0 - std::atan(w) * 180.0 / std::numbers::pi, 1e-10);
  }
}

TEST(FrequencyCurves, CsvAndJsonCarryUnitsInNames) {
  BodeOptions o;
  o.omega_min_rad_s = 1.0;
  o.omega_max_rad_s = 2.0;
  o.points = 2;
  o.adaptive = false;
  const TransferFunction l = Tf({1}, {1, 1});
  const NyquistData n = NyquistCurve(l, o);
  const std::string csv = io::NyquistCsv(n);
  // 1/(1 + j): 0.5 - 0.5 j, exactly representable.
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "omega_rad_s,real,imag");
  EXPECT_NE(csv.find("\n1,0.5,-0.5\n"), std::string::npos) << csv;
  const auto j = io::NyquistToJson(n);
  EXPECT_DOUBLE_EQ(j["points"][0]["omega_rad_s"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["points"][0]["real"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j["range_rad_s"][1].get<double>(), 2.0);
  const BodeData b = NicholsCurve(l, o);
  const std::string ncsv = io::NicholsCsv(b);
  EXPECT_EQ(ncsv.substr(0, ncsv.find('\n')), "omega_rad_s,phase_deg,magnitude_db");
  const auto nj = io::NicholsToJson(b);
  EXPECT_NEAR(nj["points"][0]["phase_deg"].get<double>(), -45.0, 1e-12);
  EXPECT_NEAR(nj["points"][0]["magnitude_db"].get<double>(), -10.0 * std::log10(2.0), 1e-12);
}

}  // namespace
}  // namespace locus
