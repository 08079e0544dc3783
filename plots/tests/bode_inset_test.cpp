// The Bode phase panel's inset (plots/src/bode_inset.hpp), read back from the gnuplot script
// (script_geometry.hpp): when it is drawn, what it shows and where it goes.
#include <gtest/gtest.h>

#include <cstring>

#include "plot_test_util.hpp"
#include "script_geometry.hpp"

namespace locus::plots::testing {
namespace {

// 2 e^(-T s) / s, T = 2 pi / 9 s, on 0.1..200 rad/s: |L| = 1 at w = 2, where the phase is
// -90 - 2 T (180 / pi) = -170 deg, PM = 10 deg. The phase falls 40 deg per rad/s and spans 22
// turns, so on the phase axis the PM arrow is under a pixel. It is also drawn in an inset,
// magnified: the band of the arrow +- 60 % of PM.
constexpr double kLongDelay = 2.0 * kPi / 9.0;
constexpr double kLongDelayPm = 90.0 - 2.0 * kLongDelay * 180.0 / kPi;

BodePlot LongDelayBode() {
  BodePlot b;
  b.omega_rad_s = LogSpace(-1, std::log10(200.0), 2000);
  const double lag = kLongDelay * 180.0 / kPi;  // deg per rad/s
  for (const double w : b.omega_rad_s) {
    b.magnitude_db.push_back(20.0 * std::log10(2.0 / w));
    b.phase_deg.push_back(-90.0 - lag * w);
  }
  b.gain_crossovers.push_back({2.0, kLongDelayPm, -180.0});
  for (int k = 0; (90.0 + 360.0 * k) / lag <= 200.0; ++k) {
    const double w = (90.0 + 360.0 * k) / lag;
    b.phase_crossovers.push_back({w, 20.0 * std::log10(w / 2.0), -180.0 - 360.0 * k});
  }
  return b;
}

/// The box (pixels) of the first "set object 2 rect from screen a, screen b to screen c,
/// screen d" of `script`.
PixelBox InsetGround(const std::string& script, const ScriptGeometry& g) {
  const std::size_t at = script.find("set object 2 rect from screen ");
  if (at == std::string::npos) return {};
  const char* c = script.c_str() + at + 30;
  char* end = nullptr;
  const double a = std::strtod(c, &end);
  const double b = std::strtod(std::strstr(end, "screen ") + 7, &end);
  const double cc = std::strtod(std::strstr(end, "to screen ") + 10, &end);
  const double d = std::strtod(std::strstr(end, "screen ") + 7, &end);
  return {a * g.width_px, cc * g.width_px, b * g.height_px, d * g.height_px};
}

TEST(BodeInset, MagnifiesAPhaseMarginTooShortToRead) {
  const double pm = kLongDelayPm;
  for (const ImageFormat f : {ImageFormat::kPng, ImageFormat::kSvg}) {
    const BodePlot b = LongDelayBode();
    ASSERT_TRUE(b.IsValid(nullptr));
    const std::string script = GnuplotScript(b, f, {});
    const ScriptGeometry g = ReadGeometry(script);
    ASSERT_EQ(g.panels.size(), 3u) << script;  // magnitude, phase, the phase inset
    const ScriptPanel& phase = g.panels[1];
    const ScriptPanel& inset = g.panels[2];
    // On the phase axis the arrow is shorter than the threshold ...
    double ax = 0, ay0 = 0, ay1 = 0;
    g.ToPixels(phase, 2.0, -180.0, &ax, &ay0);
    g.ToPixels(phase, 2.0, -180.0 + pm, &ax, &ay1);
    EXPECT_LT(ay1 - ay0, 20.0);
    // ... and in the inset it is long: 1 / (1 + 2 * 0.6) of the inset's height.
    EXPECT_FALSE(inset.log_x);
    EXPECT_DOUBLE_EQ(inset.y0, -180.0 - 0.6 * pm);
    EXPECT_DOUBLE_EQ(inset.y1, -180.0 + 1.6 * pm);
    EXPECT_LT(inset.x0, 2.0);
    EXPECT_GT(inset.x1, 2.0);
    double ix = 0, iy0 = 0, iy1 = 0;
    g.ToPixels(inset, 2.0, -180.0, &ix, &iy0);
    g.ToPixels(inset, 2.0, -180.0 + pm, &ix, &iy1);
    EXPECT_NEAR(iy1 - iy0, (inset.top - inset.bottom) * g.height_px / 2.2, 1e-9);
    EXPECT_GT(iy1 - iy0, 40.0);
    // The frequency range is 1.5 times the curve's passage through the band: 2.2 PM wide at
    // 40 deg per rad/s (the slope between the samples around w = 2 is that slope exactly, up
    // to rounding), centred on the crossover.
    EXPECT_NEAR(inset.x1 - inset.x0, 1.5 * 2.2 * pm / 40.0, 1e-9);
    EXPECT_NEAR(0.5 * (inset.x0 + inset.x1), 2.0, 1e-12);
    // Three margin arrows: GM, PM, and PM again in the inset; one PM label.
    EXPECT_EQ(Count(script, " as 1 front"), 3);
    EXPECT_EQ(Count(script, "set label \"PM = "), 1);
    // The inset's ground lies inside the phase panel and hides neither the arrow nor any label.
    const PixelBox ground = InsetGround(script, g);
    EXPECT_GE(ground.x0, phase.left * g.width_px);
    EXPECT_LE(ground.x1, phase.right * g.width_px);
    EXPECT_GE(ground.y0, phase.bottom * g.height_px);
    EXPECT_LE(ground.y1, phase.top * g.height_px);
    EXPECT_FALSE(ground.Overlaps({ax - 5.0, ax + 5.0, ay0 - 5.0, ay1 + 5.0}));
    for (const ScriptLabel& l : g.AllLabels()) EXPECT_FALSE(ground.Overlaps(l.box)) << l.text;
    ExpectNoLabelOverlaps(g);
    ExpectLabelsInside(g);
    EXPECT_EQ(LabelsOnCurve(g, 1, b.omega_rad_s, b.phase_deg, "the phase curve"), 0);
    // The inset draws the curve's detail and the crossover's dot.
    EXPECT_EQ(Count(inset.plot, "$phase_detail "), 1) << inset.plot;
    EXPECT_EQ(Count(inset.plot, "$phase_detail_crossover "), 1) << inset.plot;
  }
  // Given phase limits are the view: no inset. (A long arrow has none either: Loop3Bode's
  // has two panels in BodeLabelsOverlapNothing.)
  BodePlot limited = LongDelayBode();
  limited.phase_range_deg = AxisRange{-6000.0, 0.0};
  EXPECT_EQ(ReadGeometry(GnuplotScript(limited, ImageFormat::kPng, {})).panels.size(), 2u);
}

}  // namespace
}  // namespace locus::plots::testing
