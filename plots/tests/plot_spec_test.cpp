// The plot specifications, read back from the gnuplot scripts (script_geometry.hpp): view
// limits, marked points and the label boxes of every figure kind. No label may overlap another
// or a curve; limits given by the user are the view.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <chrono>

#include "plot_test_util.hpp"
#include "script_geometry.hpp"

namespace locus::plots::testing {
namespace {

/// The rows of the datablock `name` in `script`, or none.
std::vector<std::vector<double>> DataBlock(const std::string& script, const std::string& name) {
  std::vector<std::vector<double>> rows;
  const std::size_t at = script.find("$" + name + " << e\n");
  if (at == std::string::npos) return rows;
  std::istringstream in(script.substr(script.find('\n', at) + 1));
  std::string line;
  while (std::getline(in, line) && line != "e") {
    std::istringstream fields(line);
    std::vector<double> row;
    std::string f;
    while (fields >> f) row.push_back(f == "nan" ? std::nan("") : std::strtod(f.c_str(), nullptr));
    rows.push_back(row);
  }
  return rows;
}

// --- The checks can fail ------------------------------------------------------------------

TEST(PlotSpec, TheOverlapChecksFailOnOverlappingLabels) {
  // Two labels at one point, and a curve through a third: each check reports it.
  const std::string script =
      "locus_width = 800\nlocus_height = 600\n"
      "set lmargin at screen 0.1\nset rmargin at screen 0.9\n"
      "set bmargin at screen 0.1\nset tmargin at screen 0.9\n"
      "set xrange [0:10]\nset yrange [0:10]\n"
      "set label \"first\" at first 5, first 5 left offset 0, 0 front\n"
      "set label \"second\" at first 5.1, first 5 left offset 0, 0 front\n"
      "set label \"third\" at first 1, first 1 center offset 0, 0 front\n"
      "plot sin(x)\n";
  const ScriptGeometry g = ReadGeometry(script);
  ASSERT_EQ(g.panels.size(), 1u);
  ASSERT_EQ(g.panels[0].labels.size(), 3u);
  EXPECT_NONFATAL_FAILURE(ExpectNoLabelOverlaps(g), "'first' overlaps 'second'");
  int hits = 0;
  EXPECT_NONFATAL_FAILURE(hits = LabelsOnCurve(g, 0, {0.0, 2.0}, {0.0, 2.0}, "the diagonal"),
                          "label 'third' lies on the diagonal");
  EXPECT_EQ(hits, 1);
  // The pixel box of "third": 5 characters of 7.2 px + 6, centred on (0.1 + 0.08) * 800 px.
  const PixelBox& b = g.panels[0].labels[2].box;
  EXPECT_DOUBLE_EQ(b.x1 - b.x0, 42.0);
  EXPECT_DOUBLE_EQ(0.5 * (b.x0 + b.x1), 144.0);
  EXPECT_DOUBLE_EQ(0.5 * (b.y0 + b.y1), 108.0);
}

// --- Bode ---------------------------------------------------------------------------------

void ExpectBodeLabelsClear(const BodePlot& b, ImageFormat format, std::size_t panels = 2) {
  const ScriptGeometry g = ReadGeometry(GnuplotScript(b, format, {}));
  ASSERT_EQ(g.panels.size(), panels);  // magnitude, phase (and the phase margin's inset)
  EXPECT_GE(g.AllLabels().size(), 1u);
  ExpectNoLabelOverlaps(g);
  ExpectLabelsInside(g);
  EXPECT_EQ(LabelsOnCurve(g, 0, b.omega_rad_s, b.magnitude_db, "the magnitude curve"), 0);
  EXPECT_EQ(LabelsOnCurve(g, 1, b.omega_rad_s, b.phase_deg, "the phase curve"), 0);
  // The 0 dB line and the -180 deg reference line.
  const std::vector<double> ends = {b.omega_rad_s.front(), b.omega_rad_s.back()};
  EXPECT_EQ(LabelsOnCurve(g, 0, ends, {0.0, 0.0}, "the 0 dB line"), 0);
}

TEST(PlotSpec, BodeLabelsOverlapNothing) {
  for (const ImageFormat f : {ImageFormat::kPng, ImageFormat::kSvg}) {
    ExpectBodeLabelsClear(Loop3Bode(), f);
    // A delay loop 2 e^(-0.5 s) / s: the headline margins GM 3.92 dB at pi, PM 32.7 deg at 2.
    BodePlot b;
    b.omega_rad_s = LogSpace(-1, std::log10(20.0), 300);
    for (const double w : b.omega_rad_s) {
      b.magnitude_db.push_back(20.0 * std::log10(2.0 / w));
      b.phase_deg.push_back(-90.0 - 0.5 * w * 180.0 / kPi);
    }
    b.gain_crossovers.push_back({2.0, 90.0 - 180.0 / kPi, -180.0});
    b.phase_crossovers.push_back({kPi, 20.0 * std::log10(kPi / 2.0), -180.0});
    b.phase_crossovers.push_back({5.0 * kPi, 20.0 * std::log10(5.0 * kPi / 2.0), -540.0});
    // The PM arrow is 13.5 px long on the phase axis (32.7 of 616 deg on 254 px): an inset.
    ExpectBodeLabelsClear(b, f, 3);
  }
}

TEST(PlotSpec, BodeAxisLimitsAreTheView) {
  Figure f = Loop3Bode();
  SetAxisLimits(&f, AxisRange{0.1, 10.0}, AxisRange{-40.0, 20.0});
  const ScriptGeometry g = ReadGeometry(GnuplotScript(f, ImageFormat::kPng, {}));
  ASSERT_EQ(g.panels.size(), 2u);
  for (const auto& p : g.panels) {
    EXPECT_DOUBLE_EQ(p.x0, 0.1);
    EXPECT_DOUBLE_EQ(p.x1, 10.0);
    EXPECT_TRUE(p.log_x);
  }
  EXPECT_DOUBLE_EQ(g.panels[0].y0, -40.0);  // the magnitude panel
  EXPECT_DOUBLE_EQ(g.panels[0].y1, 20.0);
  // The margins are still marked and labelled inside the new view.
  ExpectNoLabelOverlaps(g);
  ExpectLabelsInside(g);
}

// --- Nyquist ------------------------------------------------------------------------------

NyquistPlot NyquistOf(C (*loop)(C), double lo_exp, double hi_exp, int n) {
  NyquistPlot p;
  p.omega_rad_s = LogSpace(lo_exp, hi_exp, n);
  for (const double w : p.omega_rad_s) p.response.push_back(loop({0.0, w}));
  return p;
}

C Cubic20(C s) {
  return 20.0 / ((s + 1.0) * (s + 1.0) * (s + 1.0));
}
C Small(C s) {
  return 1.5 / ((s + 1.0) * (s + 1.0) * (s + 1.0));
}

TEST(PlotSpec, NyquistOfALargeCurveShowsItWholeWithAnInsetAroundMinusOne) {
  // 20 / (s + 1)^3 starts at +20 (w -> 0) and crosses the negative real axis at w = sqrt 3,
  // L = -20/8 = -2.5: the curve is 22.5 wide, the critical region (-2.5..1) 3.5.
  const NyquistPlot p = NyquistOf(Cubic20, -3, 2, 800);
  const std::string script = GnuplotScript(p, ImageFormat::kPng, {});
  const ScriptGeometry g = ReadGeometry(script);
  ASSERT_EQ(g.panels.size(), 2u) << script;  // the main view and the inset
  const ScriptPanel& main = g.panels[0];
  const ScriptPanel& inset = g.panels[1];
  double re0 = 0, re1 = 0, im1 = 0;
  for (const C z : p.response) {
    re0 = std::min(re0, z.real());
    re1 = std::max(re1, z.real());
    im1 = std::max(im1, std::abs(z.imag()));
  }
  EXPECT_NEAR(re1, 20.0, 1e-3);
  EXPECT_LT(main.x0, re0);
  EXPECT_GT(main.x1, re1);
  EXPECT_LT(main.y0, -im1);
  EXPECT_GT(main.y1, im1);
  // The inset frames -2.5..1 and the unit circle, smaller than the main view.
  EXPECT_LT(inset.x0, -2.5);
  EXPECT_GT(inset.x1, 1.0);
  EXPECT_LT(inset.y0, -1.0);
  EXPECT_GT(inset.y1, 1.0);
  EXPECT_LT(inset.x1 - inset.x0, 0.5 * (main.x1 - main.x0));
  // It lies inside the main plotting area and does not hide -1 there.
  EXPECT_GT(inset.left, main.left);
  EXPECT_LT(inset.right, main.right);
  EXPECT_GT(inset.bottom, main.bottom);
  EXPECT_LT(inset.top, main.top);
  double px = 0, py = 0;
  g.ToPixels(main, -1.0, 0.0, &px, &py);
  EXPECT_FALSE(px > inset.left * g.width_px - 44 && px < inset.right * g.width_px + 6 &&
               py > inset.bottom * g.height_px - 22 && py < inset.top * g.height_px + 6);
  // The critical point is drawn in both, the key only under the main view.
  EXPECT_EQ(Count(inset.plot, "$critical"), 1);
  EXPECT_EQ(Count(main.plot, " title "), 4);
  EXPECT_EQ(Count(inset.plot, " title "), 0);
}

C LagLoop(C s) {  // examples/lag-loop.toml: 10 e^(-0.05 s) / ((2 s + 1)(0.1 s + 1))
  return 10.0 * std::exp(-0.05 * s) / ((2.0 * s + 1.0) * (0.1 * s + 1.0));
}

/// How many samples of the curve and its mirror the inset (its axes box with its tick-label
/// ground: 44 px left, 22 px below, 6 px right and above) hides in the main view, and whether it
/// hides -1 or the dashed box of its own region.
struct InsetCover {
  int samples = 0;
  bool critical = false, region_box = false;
};
InsetCover Covered(const NyquistPlot& p, const ScriptGeometry& g) {
  const ScriptPanel& main = g.panels[0];
  const ScriptPanel& inset = g.panels[1];
  const double bx0 = inset.left * g.width_px - 44, bx1 = inset.right * g.width_px + 6;
  const double by0 = inset.bottom * g.height_px - 22, by1 = inset.top * g.height_px + 6;
  const auto hidden = [&](double x, double y) {
    double px = 0, py = 0;
    g.ToPixels(main, x, y, &px, &py);
    return px >= bx0 && px <= bx1 && py >= by0 && py <= by1;
  };
  InsetCover c;
  for (const C z : p.response)
    c.samples += hidden(z.real(), z.imag()) + hidden(z.real(), -z.imag());
  c.critical = hidden(-1.0, 0.0);
  double ax = 0, ay = 0, bx = 0, by = 0;
  g.ToPixels(main, inset.x0, inset.y0, &ax, &ay);
  g.ToPixels(main, inset.x1, inset.y1, &bx, &by);
  c.region_box = ax <= bx1 && bx >= bx0 && ay <= by1 && by >= by0;
  return c;
}

TEST(PlotSpec, NyquistInsetHidesNoPartOfTheCurve) {
  // The equal-scale fit leaves slack beside the curve; the inset goes there, not over the
  // mirror curve, -1 or the dashed box of its region.
  // The most samples of the curve and its mirror (1600, log-spaced in w) the inset may hide.
  // With the view centred on the curve, the inset lay over a stretch of the mirror curve of
  // 20/(s+1)^3 and over the dashed box of the lag loop.
  const std::pair<C (*)(C), int> loops[] = {{Cubic20, 60}, {LagLoop, 250}};
  for (const auto& [loop, most] : loops) {
    const NyquistPlot p = NyquistOf(loop, -3, 2, 800);
    const ScriptGeometry g = ReadGeometry(GnuplotScript(p, ImageFormat::kPng, {}));
    ASSERT_EQ(g.panels.size(), 2u);
    const InsetCover c = Covered(p, g);
    EXPECT_LE(c.samples, most);
    EXPECT_FALSE(c.critical);
    EXPECT_FALSE(c.region_box);
    // The whole curve stays in the main view.
    for (const C z : p.response) {
      EXPECT_TRUE(z.real() > g.panels[0].x0 && z.real() < g.panels[0].x1 &&
                  std::abs(z.imag()) < std::min(-g.panels[0].y0, g.panels[0].y1))
          << z;
    }
  }
}

TEST(PlotSpec, NyquistOfALongDelayJoinsOnlyResolvedSamples) {
  // e^(-1e6 s) / (s + 1): between samples 0.404 % apart in w, the phase turns by 1e6 w 0.00404
  // rad, more than 45 deg above w = 1.94e-4: those samples are dots, not chords across the disc.
  NyquistPlot p;
  p.omega_rad_s = LogSpace(-5, 2, 4000);
  for (const double w : p.omega_rad_s) p.response.push_back(std::exp(C(0.0, -1e6 * w)) / C(1.0, w));
  const std::string script = GnuplotScript(p, ImageFormat::kPng, {});
  EXPECT_NE(script.find("with dots"), std::string::npos);
  const auto line = DataBlock(script, "nyquist_line");
  int joined = 0;
  for (std::size_t i = 1; i < line.size(); ++i) {
    if (!std::isfinite(line[i][0]) || !std::isfinite(line[i - 1][0])) continue;
    ++joined;
    // Each joined segment turns by at most 45 deg about the origin.
    const C a(line[i - 1][0], line[i - 1][1]), b(line[i][0], line[i][1]);
    ASSERT_LE(std::abs(std::arg(b / a)), kPi / 4.0 + 1e-12) << i;
  }
  // Up to w = 1.94e-4 (log10 -3.71: 737 of the 4000 samples) the curve is joined; above, only
  // aliased stretches whose sampled turn happens to vary slowly (the stroboscopic effect: just
  // above the limit the turn grows by 0.4 % a sample, through 180 deg, and comes back as a
  // small backward turn), each segment of them at most 45 deg of arc: no chord across the disc.
  EXPECT_GT(joined, 720);
  EXPECT_LT(joined, 1200);
  // A curve sampled finely enough has no dots.
  EXPECT_EQ(GnuplotScript(NyquistOf(Cubic20, -3, 2, 400), ImageFormat::kPng, {}).find("with dots"),
            std::string::npos);
}

TEST(PlotSpec, NyquistNearMinusOneKeepsOneView) {
  // 1.5 / (s + 1)^3: from 1.5 to the crossing -1.5/8 at sqrt 3, within the unit circle region.
  const NyquistPlot p = NyquistOf(Small, -3, 2, 400);
  const ScriptGeometry g = ReadGeometry(GnuplotScript(p, ImageFormat::kSvg, {}));
  ASSERT_EQ(g.panels.size(), 1u);
  EXPECT_LT(g.panels[0].x0, -1.0);
  EXPECT_GT(g.panels[0].x1, 1.5);
  EXPECT_LT(g.panels[0].y0, -1.0);
  EXPECT_GT(g.panels[0].y1, 1.0);
}

TEST(PlotSpec, NyquistLimitsAreTheViewWithoutAnInset) {
  Figure f = NyquistOf(Cubic20, -3, 2, 400);
  SetAxisLimits(&f, AxisRange{-3.0, 1.0}, std::nullopt);
  const ScriptGeometry g = ReadGeometry(GnuplotScript(f, ImageFormat::kPng, {}));
  ASSERT_EQ(g.panels.size(), 1u);
  EXPECT_DOUBLE_EQ(g.panels[0].x0, -3.0);
  EXPECT_DOUBLE_EQ(g.panels[0].x1, 1.0);
  // y fitted to the area at equal scales, centred as the whole curve's view (on 0).
  const double area_w = (g.panels[0].right - g.panels[0].left) * g.width_px;
  const double area_h = (g.panels[0].top - g.panels[0].bottom) * g.height_px;
  EXPECT_NEAR(g.panels[0].y1 - g.panels[0].y0, 4.0 * area_h / area_w, 1e-9);
  EXPECT_NEAR(g.panels[0].y0 + g.panels[0].y1, 0.0, 1e-9);
  SetAxisLimits(&f, std::nullopt, AxisRange{-2.0, 0.5});
  const ScriptGeometry both = ReadGeometry(GnuplotScript(f, ImageFormat::kPng, {}));
  EXPECT_DOUBLE_EQ(both.panels[0].y0, -2.0);
  EXPECT_DOUBLE_EQ(both.panels[0].y1, 0.5);
  EXPECT_DOUBLE_EQ(both.panels[0].x0, -3.0);
}

// --- Nichols ------------------------------------------------------------------------------

NicholsPlot Loop3Nichols() {
  NicholsPlot nic;
  nic.omega_rad_s = LogSpace(-2, 2, 600);
  for (const double w : nic.omega_rad_s) {
    nic.magnitude_db.push_back(20.0 * std::log10(std::abs(Loop3({0.0, w}))));
    nic.phase_deg.push_back(-90.0 - (std::atan(w) + std::atan(w / 2.0)) * 180.0 / kPi);
  }
  nic.m_circles_db = DefaultMCirclesDb();
  return nic;
}

TEST(PlotSpec, NicholsCoversTheDataAndLabelsOverlapNothing) {
  const NicholsPlot nic = Loop3Nichols();
  // |L(j 100)| = 1 / (100 * 100.005 * 100.02) -> -120.0 dB; |L(j 0.01)| = 33.98 dB.
  EXPECT_NEAR(nic.magnitude_db.back(), -120.0, 0.01);
  for (const ImageFormat format : {ImageFormat::kPng, ImageFormat::kSvg}) {
    const std::string script = GnuplotScript(nic, format, {});
    const ScriptGeometry g = ReadGeometry(script);
    ASSERT_EQ(g.panels.size(), 1u);
    EXPECT_LE(g.panels[0].y0, -120.0);
    EXPECT_GE(g.panels[0].y1, 33.98);
    EXPECT_LE(g.panels[0].x0, -270.0);
    EXPECT_GE(g.panels[0].x1, -90.0);
    // Every contour labelled (9 of them), clear of each other and of the curve.
    EXPECT_EQ(g.panels[0].labels.size(), 9u) << script;
    ExpectNoLabelOverlaps(g);
    ExpectLabelsInside(g);
    EXPECT_EQ(LabelsOnCurve(g, 0, nic.phase_deg, nic.magnitude_db, "the Nichols curve"), 0);
    // The one critical point (-180, 0).
    const auto critical = DataBlock(script, "critical");
    ASSERT_EQ(critical.size(), 1u);
    EXPECT_EQ(critical[0][0], -180.0);
    EXPECT_EQ(critical[0][1], 0.0);
  }
}

TEST(PlotSpec, NicholsContoursOnlyWhereTheCurveIs) {
  // 2 e^(-0.5 s) / s on 0.1..20 rad/s: phase -92.9 .. -663 deg, magnitude 26 .. -20 dB. Every
  // drawn contour point lies in the curve's box (15 deg / 3 dB around, or 3 % / 5 % of the
  // view) within its own period of 360 deg around a critical point.
  NicholsPlot nic;
  nic.omega_rad_s = LogSpace(-1, std::log10(20.0), 400);
  for (const double w : nic.omega_rad_s) {
    nic.magnitude_db.push_back(20.0 * std::log10(2.0 / w));
    nic.phase_deg.push_back(-90.0 - 0.5 * w * 180.0 / kPi);
  }
  nic.m_circles_db = DefaultMCirclesDb();
  const std::string script = GnuplotScript(nic, ImageFormat::kPng, {});
  const ScriptGeometry g = ReadGeometry(script);
  const ScriptPanel& v = g.panels.at(0);
  const double pf = std::max(15.0, 0.03 * (v.x1 - v.x0));
  const double pm = std::max(3.0, 0.05 * (v.y1 - v.y0));
  const auto contours = DataBlock(script, "m_contours");
  int drawn = 0;
  for (const auto& row : contours) {
    if (!std::isfinite(row[0]) || !std::isfinite(row[1])) continue;
    ++drawn;
    const double k = std::floor((row[0] + 360.0) / 360.0);
    double f0 = HUGE_VAL, f1 = -HUGE_VAL, m0 = HUGE_VAL, m1 = -HUGE_VAL;
    for (std::size_t i = 0; i < nic.phase_deg.size(); ++i) {
      if (std::floor((nic.phase_deg[i] + 360.0) / 360.0) != k) continue;
      f0 = std::min(f0, nic.phase_deg[i]);
      f1 = std::max(f1, nic.phase_deg[i]);
      m0 = std::min(m0, nic.magnitude_db[i]);
      m1 = std::max(m1, nic.magnitude_db[i]);
    }
    ASSERT_TRUE(row[0] >= f0 - pf - 1e-9 && row[0] <= f1 + pf + 1e-9 && row[1] >= m0 - pm - 1e-9 &&
                row[1] <= m1 + pm + 1e-9)
        << "contour point (" << row[0] << ", " << row[1] << ") away from the curve";
  }
  EXPECT_GT(drawn, 1000);
  // Both critical points the curve passes near 0 dB: -180 (at w = pi) and -540 (w = 5 pi has
  // -18 dB: outside the box of that period, [-20 - 3, -15.9 + 3] dB, so not marked).
  const auto critical = DataBlock(script, "critical");
  ASSERT_EQ(critical.size(), 1u) << script;
  EXPECT_EQ(critical[0][0], -180.0);
  ExpectNoLabelOverlaps(g);
  EXPECT_EQ(LabelsOnCurve(g, 0, nic.phase_deg, nic.magnitude_db, "the Nichols curve"), 0);
}

TEST(PlotSpec, NicholsOfALongDelayIsBounded) {
  // e^(-1e6 s) / (s + 1) on 1e-3..1e2 rad/s winds through about 1.6e6 critical points near
  // 0 dB: the script (once millions of contours) stays small, with a note instead.
  NicholsPlot nic;
  nic.omega_rad_s = LogSpace(-3, 2, 3000);
  for (const double w : nic.omega_rad_s) {
    nic.magnitude_db.push_back(-10.0 * std::log10(1.0 + w * w));
    nic.phase_deg.push_back((-1e6 * w - std::atan(w)) * 180.0 / kPi);
  }
  nic.m_circles_db = DefaultMCirclesDb();
  const auto start = std::chrono::steady_clock::now();
  const std::string script = GnuplotScript(nic, ImageFormat::kPng, {});
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 2.0);
  EXPECT_LT(script.size(), 1000000u);
  EXPECT_TRUE(DataBlock(script, "m_contours").empty());
  EXPECT_TRUE(DataBlock(script, "critical").empty());
  EXPECT_NE(script.find("M contours and critical points not drawn"), std::string::npos);
  const ScriptGeometry g = ReadGeometry(script);
  EXPECT_LE(g.panels.at(0).y0, -40.0);  // the data's magnitude range: down to -40 dB
  ExpectNoLabelOverlaps(g);
  ExpectLabelsInside(g);
}

TEST(PlotSpec, NicholsLimitsAreTheView) {
  Figure f = Loop3Nichols();
  SetAxisLimits(&f, AxisRange{-270.0, -90.0}, AxisRange{-30.0, 30.0});
  const ScriptGeometry g = ReadGeometry(GnuplotScript(f, ImageFormat::kPng, {}));
  EXPECT_DOUBLE_EQ(g.panels.at(0).x0, -270.0);
  EXPECT_DOUBLE_EQ(g.panels.at(0).x1, -90.0);
  EXPECT_DOUBLE_EQ(g.panels.at(0).y0, -30.0);
  EXPECT_DOUBLE_EQ(g.panels.at(0).y1, 30.0);
  ExpectNoLabelOverlaps(g);
  ExpectLabelsInside(g);
}

// --- Root locus ---------------------------------------------------------------------------

void ExpectLocusLabelsClear(const RootLocusPlot& locus, bool of_branches) {
  const std::string script = GnuplotScript(locus, ImageFormat::kPng, {});
  const ScriptGeometry g = ReadGeometry(script);
  ASSERT_GE(g.panels.size(), 1u);
  ExpectNoLabelOverlaps(g);
  ExpectLabelsInside(g);
  if (!of_branches) return;
  for (std::size_t b = 0; b < locus.branches.size(); ++b) {
    std::vector<double> x, y;
    for (const C z : locus.branches[b].s) {
      x.push_back(z.real());
      y.push_back(z.imag());
    }
    EXPECT_EQ(LabelsOnCurve(g, 0, x, y, "branch " + std::to_string(b + 1)), 0);
  }
}

TEST(PlotSpec, RootLocusLabelsOverlapNothing) {
  RootLocusPlot three = Loop3Locus();
  const std::string script = GnuplotScript(three, ImageFormat::kPng, {});
  // The crossing K = 6 at +-j sqrt 2 is marked and labelled.
  EXPECT_NE(script.find("\"K = 6\""), std::string::npos) << script;
  ExpectLocusLabelsClear(three, false);
  RootLocusPlot two = Loop2Locus();
  two.damping_ratios = {0.5, 0.707};
  two.natural_frequencies_rad_s = {1.0, 2.0};
  ExpectLocusLabelsClear(two, false);
}

TEST(PlotSpec, RootLocusKeyHasNoBranchEntriesAndTakesUnderFifteenPercent) {
  // Nine branches and the fullest key locus rlocus draws (an exact-delay locus with
  // --compare-pade, --zeta, --wn, zeros and the closed-loop poles at one gain; no asymptotes):
  // 10 entries, none per branch.
  RootLocusPlot p = Loop3Locus();
  for (int copy = 0; copy < 6; ++copy) p.branches.push_back(p.branches[copy % 3]);
  p.asymptotes.reset();
  p.open_loop_zeros = {C(-4.0, 0.0)};
  p.damping_ratios = {0.5};
  p.natural_frequencies_rad_s = {1.0};
  p.closed_loop_poles = {{0.5, {C(-0.3, 0.5)}}};
  p.comparison_branches = p.branches;
  p.branches_label = "exact delay";
  p.comparison_label = "Padé(3)";
  const std::string script = GnuplotScript(p, ImageFormat::kPng, {});
  const std::size_t plot_at = script.find("\nplot ");  // the main panel
  ASSERT_NE(plot_at, std::string::npos);
  const std::string main_plot = script.substr(plot_at, script.find('\n', plot_at + 1) - plot_at);
  // The key entries: every plotted item with a title; gnuplot's column is (the longest title in
  // bytes + 7.5) characters wide, its rows 1.1 characters high (as the layout reckons).
  std::size_t longest = 0;
  int titled = 0;
  for (std::size_t at = main_plot.find(" title \""); at != std::string::npos;
       at = main_plot.find(" title \"", at + 1)) {
    const std::size_t q0 = at + 8, q1 = main_plot.find('"', q0);
    longest = std::max(longest, q1 - q0);
    ++titled;
  }
  EXPECT_EQ(titled, 10) << main_plot;
  EXPECT_EQ(Count(main_plot, "Branch"), 0);
  const std::size_t cols_at = script.find(" maxcols ");
  ASSERT_NE(cols_at, std::string::npos);
  const int columns = std::atoi(script.c_str() + cols_at + 9);
  ASSERT_GE(columns, 1);
  const ScriptGeometry g = ReadGeometry(script);
  const int rows = (titled + columns - 1) / columns;
  const double key_w = columns * g.char_w * (static_cast<double>(longest) + 7.5);
  const double key_h = 1.1 * g.char_h * rows + 8.0;
  EXPECT_LE(key_w, (g.panels[0].right - g.panels[0].left) * g.width_px);
  EXPECT_LT(key_w * key_h, 0.15 * g.width_px * g.height_px)
      << "key " << key_w << " x " << key_h << " px of " << g.width_px << " x " << g.height_px;
}

// The branches are reserved for the labels (LabelPlacer::AddCurve of each branch, as bode.cpp
// and nichols.cpp do): without that "ω_n = 1" of Loop2Locus lay on branch 2.
TEST(PlotSpec, RootLocusLabelsOffTheBranches) {
  ExpectLocusLabelsClear(Loop3Locus(), true);
  RootLocusPlot two = Loop2Locus();
  two.damping_ratios = {0.5, 0.707};
  two.natural_frequencies_rad_s = {1.0, 2.0};
  ExpectLocusLabelsClear(two, true);
}

TEST(PlotSpec, RootLocusLimitsAreTheView) {
  Figure f = Loop3Locus();
  SetAxisLimits(&f, AxisRange{-4.0, 1.0}, AxisRange{-3.0, 3.0});
  const ScriptGeometry g = ReadGeometry(GnuplotScript(f, ImageFormat::kPng, {}));
  // The given box is the view, widened about its centre only to the area's aspect ratio (the
  // axes are equally scaled): one axis exactly as given, the other holding it.
  const ScriptPanel& v = g.panels.at(0);
  const bool x_exact = v.x0 == -4.0 && v.x1 == 1.0, y_exact = v.y0 == -3.0 && v.y1 == 3.0;
  EXPECT_TRUE(x_exact || y_exact) << v.x0 << ":" << v.x1 << ", " << v.y0 << ":" << v.y1;
  EXPECT_LE(v.x0, -4.0);
  EXPECT_GE(v.x1, 1.0);
  EXPECT_LE(v.y0, -3.0);
  EXPECT_GE(v.y1, 3.0);
  EXPECT_NEAR(v.x0 + v.x1, -3.0, 1e-9);
  EXPECT_NEAR(v.y0 + v.y1, 0.0, 1e-9);
  // x alone: y symmetric about the real axis, holding the branch points inside -4..1.
  Figure x_only = Loop3Locus();
  SetAxisLimits(&x_only, AxisRange{-4.0, 1.0}, std::nullopt);
  const auto& r = std::get<RootLocusPlot>(x_only);
  ASSERT_TRUE(r.imag_range_rad_s.has_value());
  EXPECT_DOUBLE_EQ(r.imag_range_rad_s->min, -r.imag_range_rad_s->max);
  EXPECT_GT(r.imag_range_rad_s->max, std::sqrt(2.0));
}

// --- Time histories -----------------------------------------------------------------------

TEST(PlotSpec, TimeLimitsAreTheView) {
  TimePlot plot;
  TimeSignal y{"y", "", {}, {}};
  for (int i = 0; i <= 200; ++i) {
    y.time_s.push_back(0.05 * i);
    y.value.push_back(1.0 - std::exp(-0.05 * i));
  }
  plot.signals = {y};
  Figure f = plot;
  const ScriptGeometry before = ReadGeometry(GnuplotScript(f, ImageFormat::kPng, {}));
  EXPECT_DOUBLE_EQ(before.panels.at(0).x0, 0.0);
  EXPECT_DOUBLE_EQ(before.panels.at(0).x1, 10.0);
  // The data 0 .. 1 - e^-10, 5 % of the span around.
  EXPECT_NEAR(before.panels.at(0).y0, -0.05 * (1.0 - std::exp(-10.0)), 1e-12);
  SetAxisLimits(&f, AxisRange{2.0, 4.0}, AxisRange{0.5, 1.0});
  const ScriptGeometry g = ReadGeometry(GnuplotScript(f, ImageFormat::kPng, {}));
  EXPECT_DOUBLE_EQ(g.panels.at(0).x0, 2.0);
  EXPECT_DOUBLE_EQ(g.panels.at(0).x1, 4.0);
  EXPECT_DOUBLE_EQ(g.panels.at(0).y0, 0.5);
  EXPECT_DOUBLE_EQ(g.panels.at(0).y1, 1.0);
  EXPECT_TRUE(g.AllLabels().empty());
}

TEST(PlotSpec, LinePlotLimitsSetTheSharedXAndTheTopPanel) {
  LinePlot plot;
  plot.x_label = "T1 (s)";
  for (const char* name : {"a", "b"}) {
    LinePanel panel{name, {{"", {1.0, 2.0, 3.0}, {3.0, 1.0, 2.0}}}};
    plot.panels.push_back(panel);
  }
  SetAxisLimits(&plot, AxisRange{1.5, 2.5}, AxisRange{0.0, 4.0});
  const ScriptGeometry g = ReadGeometry(LinePlotScript(plot, ImageFormat::kPng, {}));
  ASSERT_EQ(g.panels.size(), 2u);
  for (const auto& p : g.panels) {
    EXPECT_DOUBLE_EQ(p.x0, 1.5);
    EXPECT_DOUBLE_EQ(p.x1, 2.5);
  }
  EXPECT_DOUBLE_EQ(g.panels[0].y0, 0.0);
  EXPECT_DOUBLE_EQ(g.panels[0].y1, 4.0);
  const std::string script = LinePlotScript(plot, ImageFormat::kPng, {});
  EXPECT_EQ(Count(script, "set yrange"), 1);  // the second panel autoscales
  plot.log_x = true;
  plot.x_range = AxisRange{-1.0, 2.0};
  std::string why;
  EXPECT_FALSE(plot.IsValid(&why));
  EXPECT_NE(why.find("logarithmic"), std::string::npos) << why;
}

TEST(PlotSpec, LinePlotLimitsBetweenTheSamplesKeepEveryPanel) {
  // A sweep over K = 1, 1.5, 2 viewed on 1.3..1.4: no sample inside, which gnuplot cannot
  // autoscale ("all points y value undefined"); each panel gets the range of its data instead.
  LinePlot plot;
  plot.x_label = "K";
  plot.panels.push_back(LinePanel{"a", {{"", {1.0, 1.5, 2.0}, {3.0, 1.0, 2.0}}}});
  plot.panels.push_back(LinePanel{"b", {{"", {1.0, 1.5, 2.0}, {5.0, 5.0, 5.0}}}});
  SetAxisLimits(&plot, AxisRange{1.3, 1.4}, std::nullopt);
  const ScriptGeometry g = ReadGeometry(LinePlotScript(plot, ImageFormat::kPng, {}));
  ASSERT_EQ(g.panels.size(), 2u);
  EXPECT_DOUBLE_EQ(g.panels[0].x0, 1.3);
  EXPECT_NEAR(g.panels[0].y0, 1.0 - 0.1, 1e-12);  // 1..3, 5 % around
  EXPECT_NEAR(g.panels[0].y1, 3.0 + 0.1, 1e-12);
  EXPECT_NEAR(g.panels[1].y0, 4.0, 1e-12);  // one value: +-1
  EXPECT_NEAR(g.panels[1].y1, 6.0, 1e-12);
  // With a sample in the view, gnuplot autoscales over the samples there.
  SetAxisLimits(&plot, AxisRange{1.4, 1.6}, std::nullopt);
  EXPECT_EQ(Count(LinePlotScript(plot, ImageFormat::kPng, {}), "set yrange"), 0);
}

}  // namespace
}  // namespace locus::plots::testing
