// The root-locus figure's views (root_locus_views.hpp): the main view and when the full view
// (overview) appears beside it, with which limits; and the comparison overlay (the Pade branches
// over the exact-delay ones) with its two key entries.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "plot_test_util.hpp"

namespace locus::plots::testing {
namespace {

bool Inside(const RootLocusView& outer, const RootLocusView& inner) {
  return outer.real_1_s.min <= inner.real_1_s.min && inner.real_1_s.max <= outer.real_1_s.max &&
         outer.imag_rad_s.min <= inner.imag_rad_s.min &&
         inner.imag_rad_s.max <= outer.imag_rad_s.max;
}

bool Shows(const RootLocusView& v, C z) {
  return v.real_1_s.min <= z.real() && z.real() <= v.real_1_s.max && v.imag_rad_s.min <= z.imag() &&
         z.imag() <= v.imag_rad_s.max;
}

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(RootLocusViews, NoOverviewWhenEverythingIsInTheMainView) {
  // 1/(s(s+1)(s+2)): poles 0, -1, -2, breakaway -0.42, crossing at sqrt 2 (K = 6), centroid -1,
  // the branches up to K = 6 within |s| < 2.2: all inside the dominant view of half-height
  // <= 3 sqrt 2 * 1.5.
  const RootLocusViews v = PlanRootLocusViews(Loop3Locus());
  EXPECT_TRUE(v.main_automatic);
  EXPECT_FALSE(v.overview.has_value());
  EXPECT_TRUE(v.outside.empty());
  EXPECT_EQ(v.width_px, 800);
  EXPECT_EQ(v.height_px, 600);
  EXPECT_TRUE(Shows(v.main, C(0.0, std::sqrt(2.0))));
  EXPECT_TRUE(Shows(v.main, C(-2.0, 0.0)));
  const std::string script = GnuplotScript(Loop3Locus(), ImageFormat::kPng);
  EXPECT_EQ(script.find("set multiplot"), std::string::npos);
  EXPECT_EQ(Count(script, "set yrange ["), 1u);
}

TEST(RootLocusViews, FarPolesGetAnOverviewBesideTheUnchangedDetail) {
  // The same locus with poles at -40 +- 40j (as a Pade approximant's): the main view still
  // frames the dominant region (the far poles outside it); the overview, drawn in a second
  // panel of an image 1.35 times as wide, shows them and the main view.
  RootLocusPlot locus = Loop3Locus();
  locus.open_loop_poles.push_back(C(-40.0, 40.0));
  locus.open_loop_poles.push_back(C(-40.0, -40.0));
  const RootLocusViews v = PlanRootLocusViews(locus);
  ASSERT_TRUE(v.overview.has_value());
  EXPECT_EQ(v.outside, std::vector<std::string>{"open-loop poles"});
  EXPECT_EQ(v.width_px, 1080);
  EXPECT_EQ(v.height_px, 600);
  EXPECT_LT(v.main.imag_rad_s.max, 3.0 * std::sqrt(2.0) * 1.5 + 1e-9);
  EXPECT_FALSE(Shows(v.main, C(-40.0, 40.0)));
  EXPECT_TRUE(Shows(*v.overview, C(-40.0, 40.0)));
  EXPECT_TRUE(Shows(*v.overview, C(-40.0, -40.0)));
  EXPECT_TRUE(Inside(*v.overview, v.main));
  // Symmetric about the real axis, the far poles within the tenth-of-the-extent margin: the
  // extent is at least 80 (Im from -40 to 40), so the margin is at least 8.
  EXPECT_DOUBLE_EQ(v.overview->imag_rad_s.min, -v.overview->imag_rad_s.max);
  EXPECT_GE(v.overview->imag_rad_s.max, 48.0 - 1e-9);
  EXPECT_LE(v.overview->real_1_s.min, -48.0 + 1e-9);
  // The script: two panels, the second titled and with the main view outlined, no key.
  const std::string script = GnuplotScript(locus, ImageFormat::kPng);
  EXPECT_NE(script.find("set multiplot"), std::string::npos);
  EXPECT_NE(script.find("unset multiplot"), std::string::npos);
  EXPECT_EQ(Count(script, "set yrange ["), 2u);
  EXPECT_NE(script.find("set title \"Full view\""), std::string::npos);
  EXPECT_NE(script.find("set object 1 rect"), std::string::npos);
  // An explicit view, or overview = false: one panel whatever lies outside.
  RootLocusPlot given = locus;
  given.real_range_1_s = AxisRange{-3.0, 1.0};
  given.imag_range_rad_s = AxisRange{-2.0, 2.0};
  EXPECT_FALSE(PlanRootLocusViews(given).overview.has_value());
  EXPECT_FALSE(PlanRootLocusViews(given).main_automatic);
  // The given 4 x 4 view widened about its centre to the plotting area's aspect ratio: Im kept,
  // Re wider, centred on -1.
  const RootLocusView g = PlanRootLocusViews(given).main;
  EXPECT_DOUBLE_EQ(g.imag_rad_s.min, -2.0);
  EXPECT_DOUBLE_EQ(g.imag_rad_s.max, 2.0);
  EXPECT_LT(g.real_1_s.min, -3.0);
  EXPECT_GT(g.real_1_s.max, 1.0);
  EXPECT_NEAR(g.real_1_s.min + g.real_1_s.max, -2.0, 1e-12);
  RootLocusPlot off = locus;
  off.overview = false;
  EXPECT_FALSE(PlanRootLocusViews(off).overview.has_value());
  EXPECT_EQ(PlanRootLocusViews(off).width_px, 800);
  // A caller's width is kept.
  RenderOptions wide;
  wide.width_px = 900;
  EXPECT_EQ(PlanRootLocusViews(locus, ImageFormat::kPng, wide).width_px, 900);
}

TEST(RootLocusViews, BranchPartsCountUpToTheGainsOfInterest) {
  // A pole at 0 and a crossing at j1 with K = 1 (the dominant view is about +-3.75 across). A
  // branch that swings out to -30 at K = 0.5 before it reaches the crossing is outside the
  // view: overview. The same swing at K = 100, past every gain of interest (a branch on its way
  // to infinity), is not.
  RootLocusPlot p;
  p.open_loop_poles = {0.0};
  p.axis_crossings = {{1.0, 1.0}};
  RootLocusBranch br;
  br.s = {C(0.0, 0.0), C(-30.0, 0.5), C(0.0, 1.0)};
  br.gain = {0.0, 0.5, 1.0};
  p.branches = {br};
  const RootLocusViews swing = PlanRootLocusViews(p);
  ASSERT_TRUE(swing.overview.has_value());
  EXPECT_EQ(swing.outside, std::vector<std::string>{"branches"});
  EXPECT_TRUE(Shows(*swing.overview, C(-30.0, 0.5)));
  p.branches[0].s = {C(0.0, 0.0), C(0.0, 1.0), C(-30.0, 0.5)};
  p.branches[0].gain = {0.0, 1.0, 100.0};
  const RootLocusViews away = PlanRootLocusViews(p);
  EXPECT_FALSE(away.overview.has_value());
  // The asymptote centroid counts as well.
  p.asymptotes = RootLocusAsymptotes{-25.0, {180.0}};
  const RootLocusViews centroid = PlanRootLocusViews(p);
  ASSERT_TRUE(centroid.overview.has_value());
  EXPECT_EQ(centroid.outside, std::vector<std::string>{"asymptote centroid"});
  EXPECT_TRUE(Shows(*centroid.overview, C(-25.0, 0.0)));
}

TEST(RootLocusViews, ComparisonBranchesDashedWithOneKeyEntryEach) {
  // Two "exact" branches and three "Pade" ones: one key entry per locus, no entry per branch,
  // the Pade branches in one dashed datablock with a NaN row after each.
  RootLocusPlot p = Loop2Locus();
  for (int b = 0; b < 3; ++b) {
    RootLocusBranch br;
    br.s = {C(-1.0 - b, 0.0), C(-1.0 - b, 1.0), C(-1.5 - b, 2.0)};
    br.gain = {0.0, 1.0, 2.0};
    p.comparison_branches.push_back(br);
  }
  std::string why;
  EXPECT_FALSE(p.IsValid(&why));  // the labels are needed
  EXPECT_NE(why.find("comparison_label"), std::string::npos) << why;
  p.comparison_label = "Padé(3)";
  p.branches_label = "exact delay";
  ASSERT_TRUE(p.IsValid(&why)) << why;
  const std::string script = GnuplotScript(p, ImageFormat::kSvg);
  EXPECT_EQ(Count(script, "title \"Padé(3)\""), 1u);
  EXPECT_EQ(Count(script, "title \"exact delay\""), 1u);
  EXPECT_EQ(Count(script,
                  "$comparison using 1:2 with lines lc rgb '#000000' lw 1 dt (3, 4) "
                  "notitle"),
            1u);
  const std::size_t at = script.find("$comparison << e\n");
  ASSERT_NE(at, std::string::npos);
  const std::string block = script.substr(at, script.find("\ne\n", at) - at);
  EXPECT_EQ(Count(block, "nan nan"), 3u);
  EXPECT_EQ(Count(block, "\n"), 3u * 4u);  // header line ends, 3 points + 1 gap per branch
  // Every branch of the main locus is untitled.
  EXPECT_EQ(Count(script, "$branch_1 using 1:2 with lines lt 1 notitle"), 1u);
  EXPECT_EQ(Count(script, "$branch_2 using 1:2 with lines lt 2 notitle"), 1u);
  ScratchDir dir;
  Draw(dir, p, "comparison.svg");
  const SvgInfo svg = ReadSvg(dir.File("comparison.svg"));
  ASSERT_TRUE(svg.well_formed);
  ExpectTexts(svg, {"Padé(3)", "exact delay", "Open-loop poles"});
}

TEST(RootLocusViews, TallNarrowDataGetSeparateScalesThatHugIt) {
  // The paper's Fig. 11 constellation: poles at -5 and -7.5 +- 7j, a zero at 0, closed-loop
  // poles at -9.6 +- 33j, asymptote centroid -9.57. Equal scales on the 4:3 plotting area would
  // draw the real axis about 160 wide for data 9.6 wide (the old -80..70); past a widening of 2
  // the axes are scaled separately, each with a quarter of its own span as margin.
  RootLocusPlot p;
  p.open_loop_poles = {C(-5.0, 0.0), C(-7.5, 7.0), C(-7.5, -7.0)};
  p.open_loop_zeros = {C(0.0, 0.0)};
  p.asymptotes = RootLocusAsymptotes{-9.57, {90.0, 270.0}};
  p.closed_loop_poles = {{10.0, {C(-9.6, 33.0), C(-9.6, -33.0), C(-0.44, 0.0)}}};
  const RootLocusViews v = PlanRootLocusViews(p);
  EXPECT_FALSE(v.main_equal_scale);
  EXPECT_FALSE(v.overview.has_value());
  EXPECT_NEAR(v.main.real_1_s.min, -9.6 - 0.25 * 9.6, 1e-12);
  EXPECT_NEAR(v.main.real_1_s.max, 0.25 * 9.6, 1e-12);
  EXPECT_NEAR(v.main.imag_rad_s.max, 33.0 + 0.25 * 66.0, 1e-12);
  EXPECT_DOUBLE_EQ(v.main.imag_rad_s.min, -v.main.imag_rad_s.max);
  // A unit of Re is drawn several times as long as a unit of Im (the figure is 12 wide and 99
  // high on a plotting area wider than high).
  EXPECT_GT(v.scale_ratio, 99.0 / 12.0);
  EXPECT_EQ(PlanRootLocusViews(Loop3Locus()).scale_ratio, 1.0);
  const std::string script = GnuplotScript(p, ImageFormat::kPng);
  EXPECT_NE(script.find("set size noratio"), std::string::npos);
  EXPECT_EQ(script.find("set size ratio -1"), std::string::npos);
  // A given view of the same shape is drawn exactly as given; one close to the plotting area's
  // shape is widened to equal scales (as the square-ish loop's default view is).
  RootLocusPlot given = p;
  given.real_range_1_s = AxisRange{-12.0, 2.0};
  given.imag_range_rad_s = AxisRange{-40.0, 40.0};
  const RootLocusViews g = PlanRootLocusViews(given);
  EXPECT_FALSE(g.main_equal_scale);
  EXPECT_DOUBLE_EQ(g.main.real_1_s.min, -12.0);
  EXPECT_DOUBLE_EQ(g.main.real_1_s.max, 2.0);
  EXPECT_DOUBLE_EQ(g.main.imag_rad_s.max, 40.0);
  given.real_range_1_s = AxisRange{-80.0, 40.0};
  EXPECT_TRUE(PlanRootLocusViews(given).main_equal_scale);
  EXPECT_TRUE(PlanRootLocusViews(Loop3Locus()).main_equal_scale);
  EXPECT_NE(GnuplotScript(Loop3Locus(), ImageFormat::kPng).find("set size ratio -1"),
            std::string::npos);
}

TEST(RootLocusViews, ASinglePanelsKeyListsOnlyWhatItShows) {
  // Loop3 with a zero at -10 and a second asymptote centroid far left, in a given view around
  // the poles: the zero, the centroid's rays (vertical at -31) and the closed-loop poles at -30
  // are outside, so the key names none of them; the poles and crossings it shows stay.
  RootLocusPlot p = Loop3Locus();
  p.open_loop_zeros = {C(-10.0, 0.0)};
  p.asymptotes = RootLocusAsymptotes{-31.0, {90.0, 270.0}};
  p.closed_loop_poles = {{5.0, {C(-30.0, 0.0)}}};
  p.real_range_1_s = AxisRange{-3.0, 1.0};
  p.imag_range_rad_s = AxisRange{-2.0, 2.0};
  const std::string script = GnuplotScript(p, ImageFormat::kSvg);
  EXPECT_EQ(script.find("Open-loop zeros"), std::string::npos);
  EXPECT_EQ(script.find("Asymptotes"), std::string::npos);
  EXPECT_EQ(script.find("Closed-loop poles, K"), std::string::npos);
  EXPECT_NE(script.find("title \"Open-loop poles\""), std::string::npos);
  EXPECT_NE(script.find("jω-axis crossings"), std::string::npos);
  // Rays at 60 deg from a centroid at -1 cross the view: kept.
  p.asymptotes = RootLocusAsymptotes{-1.0, {60.0, 180.0, 300.0}};
  EXPECT_NE(GnuplotScript(p, ImageFormat::kSvg).find("Asymptotes, σ_a = −1"), std::string::npos);
}

TEST(RootLocusViews, GainsInOneFormat) {
  // 4 significant digits from 1e-3 to 1e4, m·10^n beyond (10^n for a power of ten).
  const auto key = [](double k) {
    RootLocusPlot q = Loop3Locus();
    q.closed_loop_poles = {{k, {C(-0.5, 0.0)}}};
    const std::string script = GnuplotScript(q, ImageFormat::kSvg);
    const std::size_t at = script.find("Closed-loop poles, K = ");
    return at == std::string::npos ? std::string() : script.substr(at, script.find('"', at) - at);
  };
  EXPECT_EQ(key(1000.0), "Closed-loop poles, K = 1000");
  EXPECT_EQ(key(1e4), "Closed-loop poles, K = 10^{4}");
  EXPECT_EQ(key(2.5e6), "Closed-loop poles, K = 2.5·10^{6}");
  EXPECT_EQ(key(1.8132), "Closed-loop poles, K = 1.813");
  EXPECT_EQ(key(9.99996e5), "Closed-loop poles, K = 10^{6}");
  EXPECT_EQ(key(4e-4), "Closed-loop poles, K = 4·10^{−4}");
  EXPECT_EQ(key(0.01234567), "Closed-loop poles, K = 0.01235");
}

TEST(RootLocusViews, OverviewImageDraws) {
  // The two-panel image is drawn (PNG 1080 x 600 and SVG), with the overview's title.
  RootLocusPlot locus = Loop3Locus();
  locus.open_loop_poles.push_back(C(-40.0, 40.0));
  locus.open_loop_poles.push_back(C(-40.0, -40.0));
  locus.title = "Loop3 with far poles";
  ScratchDir dir;
  Draw(dir, locus, "overview.png");
  ExpectPng(dir.File("overview.png"), 1080, 600);
  Draw(dir, locus, "overview.svg");
  const SvgInfo svg = ReadSvg(dir.File("overview.svg"));
  ASSERT_TRUE(svg.well_formed);
  ExpectTexts(svg, {"Full view", "K = 6", "Open-loop poles"});
}

}  // namespace
}  // namespace locus::plots::testing
