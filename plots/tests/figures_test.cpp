// Every figure kind drawn to PNG and SVG for loops known in closed form; the files are checked
// for their format, size, labels and (root locus) one drawn path group per branch.
#include <gtest/gtest.h>

#include "plot_test_util.hpp"

namespace locus::plots::testing {
namespace {

TEST(Figures, BodeWithMarginsPngAndSvg) {
  ScratchDir dir;
  const BodePlot bode = Loop3Bode();
  Draw(dir, bode, "bode.png");
  ExpectPng(dir.File("bode.png"), 800, 800);  // the style's Bode size: two panels

  Draw(dir, bode, "bode.svg");
  const SvgInfo svg = ReadSvg(dir.File("bode.svg"));
  ASSERT_TRUE(svg.well_formed);
  EXPECT_EQ(svg.width, "605");
  EXPECT_EQ(svg.height, "605");
  // GM = 20 log10 6 = 15.563 dB at sqrt 2 = 1.4142 rad/s; PM at the root of x^3+5x^2+4x-1.
  const double wgc = Loop3GainCrossover();
  const double pm = 90.0 - (std::atan(wgc) + std::atan(wgc / 2.0)) * 180.0 / kPi;
  char pm_text[64];
  std::snprintf(pm_text, sizeof pm_text, "PM = %.3g° at %.3g rad/s", pm, wgc);
  ExpectTexts(svg, {"Frequency ω (rad/s)", "Magnitude (dB)", "Phase (deg)",
                    "GM = 15.6 dB at 1.41 rad/s", pm_text});
  EXPECT_STREQ(pm_text, "PM = 53.4° at 0.446 rad/s");  // pins the test's own arithmetic
}

TEST(Figures, BodeOfADelayLoopMarksTheHeadlineMarginsOnly) {
  // L = 2 e^(-0.5 s)/s on 0.1..20 rad/s: its phase -pi/2 - w/2 (rad) crosses -180 - 360 k deg at
  // w = pi (1 + 4 k): pi (GM = 20 log10(pi/2) = 3.92 dB) and 5 pi (17.9 dB); |L| = 1 at w = 2,
  // PM = 90 - 57.3 deg. MATLAB's margin plot marks the smallest
  // |GM| and |PM| with an arrow and a label, the other crossover is a dot.
  BodePlot b;
  b.omega_rad_s = LogSpace(-1, std::log10(20.0), 300);
  b.omega_rad_s.front() = 0.1;  // the ends exactly (LogSpace rounds them)
  b.omega_rad_s.back() = 20.0;
  for (const double w : b.omega_rad_s) {
    b.magnitude_db.push_back(20.0 * std::log10(2.0 / w));
    b.phase_deg.push_back(-90.0 - 0.5 * w * 180.0 / kPi);
  }
  b.gain_crossovers.push_back({2.0, 90.0 - 180.0 / kPi, -180.0});
  b.phase_crossovers.push_back({kPi, 20.0 * std::log10(kPi / 2.0), -180.0});
  b.phase_crossovers.push_back({5.0 * kPi, 20.0 * std::log10(5.0 * kPi / 2.0), -540.0});
  ASSERT_TRUE(b.IsValid(nullptr));
  const std::string script = GnuplotScript(b, ImageFormat::kSvg, {});
  EXPECT_EQ(Count(script, "set label \"GM = "), 1) << script;
  EXPECT_EQ(Count(script, "set label \"GM = 3.92 dB at 3.14 rad/s\""), 1);
  EXPECT_EQ(Count(script, "set label \"PM = 32.7° at 2 rad/s\""), 1);
  // The two margin arrows, and the PM arrow again in the inset: on the phase axis it is 13.5 px
  // long (under kPmInsetMinArrowPx), 32.7 deg of the 616 deg shown.
  EXPECT_EQ(Count(script, " as 1 front"), 3);
  EXPECT_EQ(Count(script, "nohead ls 103"),
            5);  // two headline verticals in both panels, one in the inset
  // The frequency axis is the data's range, not the decades around it.
  EXPECT_NE(script.find("set xrange [0.10000000000000001:20]"), std::string::npos) << script;
  // Phase ticks start on a reference line -180 - 360 k.
  const std::size_t at = script.find("set ytics ", script.find("Phase (deg)"));
  ASSERT_NE(at, std::string::npos);
  const double first = std::strtod(script.c_str() + at + 10, nullptr);
  const double step = std::strtod(script.c_str() + script.find(", ", at) + 2, nullptr);
  EXPECT_EQ(std::fmod(360.0, step) == 0.0 || std::fmod(step, 360.0) == 0.0, true) << step;
  EXPECT_EQ(std::fmod(first + 180.0, step), 0.0) << first << " step " << step;
  // The PNG and the SVG carry the same labels.
  const std::string png = GnuplotScript(b, ImageFormat::kPng, {});
  EXPECT_EQ(Count(png, "set label \"GM = "), 1);
  EXPECT_EQ(Count(png, "set label \"PM = "), 1);
}

TEST(Figures, BodeTitleAndKeyAreLiteralText) {
  ScratchDir dir;
  BodePlot bode = Loop3Bode();
  bode.title = "L_1 = 1/(s(s+1)(s+2)) {x}";  // enhanced-text markup must print as written
  bode.curve_label = "K_e = 1";
  Draw(dir, bode, "bode_title.svg");
  const SvgInfo svg = ReadSvg(dir.File("bode_title.svg"));
  ASSERT_TRUE(svg.well_formed);
  ExpectTexts(svg, {"L_1 = 1/(s(s+1)(s+2)) {x}", "K_e = 1"});
}

TEST(Figures, NyquistPngAndSvg) {
  ScratchDir dir;
  NyquistPlot nyq;
  nyq.omega_rad_s = LogSpace(-2, 2, 600);
  for (const double w : nyq.omega_rad_s) nyq.response.push_back(Loop3({0.0, w}));
  nyq.title = "Nyquist diagram of 1/(s(s+1)(s+2))";
  Draw(dir, nyq, "nyquist.png");
  ExpectPng(dir.File("nyquist.png"), 800, 600);
  Draw(dir, nyq, "nyquist.svg");
  const SvgInfo svg = ReadSvg(dir.File("nyquist.svg"));
  ASSERT_TRUE(svg.well_formed);
  EXPECT_EQ(svg.width, "605");
  EXPECT_EQ(svg.height, "454");
  ExpectTexts(svg, {"Real part of L(jω)", "Imaginary part of L(jω)", "Critical point −1",
                    "L(jω), ω > 0", "L(jω), ω < 0", "|L| = 1"});
}

TEST(Figures, NicholsWithMContours) {
  ScratchDir dir;
  NicholsPlot nic;
  nic.omega_rad_s = LogSpace(-2, 2, 600);
  for (const double w : nic.omega_rad_s) {
    nic.magnitude_db.push_back(20.0 * std::log10(std::abs(Loop3({0.0, w}))));
    nic.phase_deg.push_back(-90.0 - (std::atan(w) + std::atan(w / 2.0)) * 180.0 / kPi);
  }
  nic.m_circles_db = DefaultMCirclesDb();
  Draw(dir, nic, "nichols.png");
  ExpectPng(dir.File("nichols.png"), 800, 600);
  Draw(dir, nic, "nichols.svg");
  const SvgInfo svg = ReadSvg(dir.File("nichols.svg"));
  ASSERT_TRUE(svg.well_formed);
  ExpectTexts(svg, {"Open-loop phase (deg)", "Open-loop magnitude (dB)", "6 dB", "3 dB", "−3 dB",
                    "Critical point (−180°, 0 dB)"});
}

TEST(Figures, RootLocusOfTwoPolesOneGroupPerBranch) {
  ScratchDir dir;
  RootLocusPlot locus = Loop2Locus();
  locus.damping_ratios = {0.5, 0.707};
  locus.natural_frequencies_rad_s = {1.0, 2.0};
  locus.title = "Root locus of K/(s(s+2))";
  Draw(dir, locus, "rlocus2.png");
  ExpectPng(dir.File("rlocus2.png"), 800, 600);
  Draw(dir, locus, "rlocus2.svg");
  const SvgInfo svg = ReadSvg(dir.File("rlocus2.svg"));
  ASSERT_TRUE(svg.well_formed);
  EXPECT_EQ(svg.PlotsTitled("gnuplot_plot_"), 2);
  ExpectTexts(
      svg, {"Real axis σ (1/s)", "Imaginary axis jω (rad/s)", "Open-loop poles", "Breakaway points",
            "Closed-loop poles, K = 2", "ζ = 0.5", "ζ = 0.707", "ωn = 2"});
}

TEST(Figures, RootLocusOfThreePolesLabelsTheCrossingGain) {
  ScratchDir dir;
  RootLocusPlot locus = Loop3Locus();
  locus.closed_loop_poles = {{1.0, {}}};
  // Closed-loop poles at K = 1: t^3 - t + 1 = 0 has the real root t = -1.3247 (the negative
  // plastic number), the other two from the quadratic t^2 + r t + (r^2 - 1) with r that root.
  const double r = -1.3247179572447460;
  const C disc = std::sqrt(C(r * r - 4.0 * (r * r - 1.0), 0.0));
  locus.closed_loop_poles[0].poles = {r - 1.0, (-r + disc) / 2.0 - 1.0, (-r - disc) / 2.0 - 1.0};
  Draw(dir, locus, "rlocus3.png");
  ExpectPng(dir.File("rlocus3.png"), 800, 600);
  Draw(dir, locus, "rlocus3.svg");
  const SvgInfo svg = ReadSvg(dir.File("rlocus3.svg"));
  ASSERT_TRUE(svg.well_formed);
  EXPECT_EQ(svg.PlotsTitled("gnuplot_plot_"), 3);
  // K = 10 on branch 1 at s = 0.1 + 1.73j (inside the view) is a gain tick with a label, in the
  // format of the crossing's gain; the branches have no key entries (untitled plot groups).
  ExpectTexts(svg, {"K = 6", "K = 10", "jω-axis crossings", "Asymptotes, σa = −1",
                    "Closed-loop poles, K = 1", "Open-loop poles"});
}

TEST(Figures, RootLocusDefaultViewFramesTheDominantRegion) {
  // The locus of 1/(s(s+1)(s+2)) (crossing at sqrt 2, K = 6) beside far poles at -40 +- 40j (as a
  // Pade approximant's): the view frames the crossing's region, 3 sqrt 2 with a quarter margin,
  // not the far poles.
  RootLocusPlot locus = Loop3Locus();
  locus.open_loop_poles.push_back(C(-40.0, 40.0));
  locus.open_loop_poles.push_back(C(-40.0, -40.0));
  const std::string script = GnuplotScript(locus, ImageFormat::kSvg, {});
  const std::size_t at = script.find("set yrange [");
  ASSERT_NE(at, std::string::npos);
  const double y0 = std::strtod(script.c_str() + at + 12, nullptr);
  const double y1 = std::strtod(script.c_str() + script.find(':', at) + 1, nullptr);
  EXPECT_LT(y1, 3.0 * std::sqrt(2.0) * 1.5 + 1e-9) << script.substr(at, 60);
  EXPECT_GT(y1, std::sqrt(2.0));  // the crossing is in view
  EXPECT_DOUBLE_EQ(y0, -y1);
  // Without crossings every point counts: the far poles come into view.
  locus.axis_crossings.clear();
  const std::string all = GnuplotScript(locus, ImageFormat::kSvg, {});
  const std::size_t at2 = all.find("set yrange [");
  EXPECT_GT(std::strtod(all.c_str() + all.find(':', at2) + 1, nullptr), 40.0);
}

// A straight real branch given by its two ends (the tracer leaves out the collinear points in
// between): the gain ticks come from the branch's marks, not from interpolating between the ends.
// The branch from -2 of 1/(s (s+1)(s+2)) is at s = -3.30890732 at K = 10 (real root of
// s^3 + 3 s^2 + 2 s + 10); log-K interpolation from K = 0 would put it at -2.02.
TEST(Figures, RootLocusGainTicksFromTheMarks) {
  RootLocusPlot locus;
  RootLocusBranch br;
  br.s = {C(-2.0, 0.0), C(-22.559818860439663, 0.0)};
  br.gain = {0.0, 1e4};
  br.mark_gain = {10.0};
  br.mark_s = {C(-3.3089073197650927, 0.0)};
  locus.branches.push_back(br);
  locus.open_loop_poles = {C(-2.0, 0.0)};
  locus.real_range_1_s = AxisRange{-6.0, 1.0};
  locus.imag_range_rad_s = AxisRange{-2.0, 2.0};
  const std::string script = GnuplotScript(locus, ImageFormat::kSvg, {});
  const std::size_t at = script.find("$gain_ticks << e\n");
  ASSERT_NE(at, std::string::npos);
  const std::string block = script.substr(at, script.find("\ne\n", at) - at);
  EXPECT_NE(block.find("-3.30890731976509"), std::string::npos) << block;
  // An invalid mark (no position for its gain) is refused.
  locus.branches[0].mark_s.clear();
  std::string why;
  EXPECT_FALSE(locus.IsValid(&why));
  EXPECT_NE(why.find("mark"), std::string::npos) << why;
}

TEST(Figures, RootLocusWithComplexPolesAndAZero) {
  // K (s + 2) / (s^2 + 2 s + 2): s^2 + (2 + K) s + 2 + 2K = 0, so
  // s = (-(2 + K) +- sqrt(K^2 - 4K - 4)) / 2: from -1 +- j along the circle |s + 2| = sqrt 2
  // to the real axis at -2 - sqrt 2 (K = 2 + 2 sqrt 2), then to the zero -2 and to -infinity.
  ScratchDir dir;
  RootLocusPlot locus;
  locus.branches.resize(2);
  const double k_in = 2.0 + 2.0 * std::sqrt(2.0);
  for (int i = 0; i <= 500; ++i) {
    const double k = i == 0 ? 0.0 : std::pow(10.0, -2.0 + 5.0 * i / 500.0);
    const C root = std::sqrt(C(k * k - 4.0 * k - 4.0, 0.0));
    const C a = (-(2.0 + k) + root) / 2.0, b = (-(2.0 + k) - root) / 2.0;
    // Above the break-in both are real: a goes to the zero, b to -infinity.
    locus.branches[0].s.push_back(k < k_in ? (a.imag() >= 0 ? a : b) : a);
    locus.branches[1].s.push_back(k < k_in ? (a.imag() >= 0 ? b : a) : b);
    locus.branches[0].gain.push_back(k);
    locus.branches[1].gain.push_back(k);
  }
  locus.open_loop_poles = {C(-1.0, 1.0), C(-1.0, -1.0)};
  locus.open_loop_zeros = {-2.0};
  locus.asymptotes = RootLocusAsymptotes{0.0, {180.0}};  // centroid irrelevant for one ray
  locus.breakaway_points = {{C(-2.0 - std::sqrt(2.0), 0.0), k_in}};
  locus.damping_ratios = {0.707};
  Draw(dir, locus, "rlocus_zero.png");
  ExpectPng(dir.File("rlocus_zero.png"), 800, 600);
  Draw(dir, locus, "rlocus_zero.svg");
  const SvgInfo svg = ReadSvg(dir.File("rlocus_zero.svg"));
  ASSERT_TRUE(svg.well_formed);
  EXPECT_EQ(svg.PlotsTitled("gnuplot_plot_"), 2);
  ExpectTexts(svg, {"Open-loop zeros", "Open-loop poles", "Breakaway points", "ζ = 0.707"});
}

TEST(Figures, RootLocusWithNineBranchesCyclesColours) {
  // Nine branches from poles on a circle (no closed form needed: the test checks the drawing,
  // so each branch is a ray from its pole, its gain the distance).
  ScratchDir dir;
  RootLocusPlot locus;
  for (int b = 0; b < 9; ++b) {
    RootLocusBranch br;
    const C pole = std::polar(2.0, kPi / 2.0 + kPi * b / 8.0);
    for (int i = 0; i <= 50; ++i) {
      br.s.push_back(pole * (1.0 + i / 25.0));
      br.gain.push_back(i / 5.0);
    }
    locus.open_loop_poles.push_back(pole);
    locus.branches.push_back(br);
  }
  Draw(dir, locus, "rlocus9.svg");
  const SvgInfo svg = ReadSvg(dir.File("rlocus9.svg"));
  ASSERT_TRUE(svg.well_formed);
  EXPECT_EQ(svg.PlotsTitled("gnuplot_plot_"), 9);
}

TEST(Figures, TimeHistoriesOnTwoAxes) {
  ScratchDir dir;
  TimePlot plot;
  TimeSignal theta{"Pitch attitude θ", "deg", {}, {}};
  TimeSignal q{"Pitch rate q", "deg/s", {}, {}};
  for (int i = 0; i <= 500; ++i) {
    const double t = 10.0 * i / 500.0;
    theta.time_s.push_back(t);
    theta.value.push_back(1.0 - std::exp(-t));  // step response of 1/(s + 1)
    q.time_s.push_back(t);
    q.value.push_back(std::exp(-t));  // its derivative
  }
  plot.signals = {theta, q};
  plot.y_label = "Attitude";
  plot.y2_label = "Rate";
  plot.title = "Step response of 1/(s+1)";
  Draw(dir, plot, "time.png");
  ExpectPng(dir.File("time.png"), 800, 600);
  Draw(dir, plot, "time.svg");
  const SvgInfo svg = ReadSvg(dir.File("time.svg"));
  ASSERT_TRUE(svg.well_formed);
  ExpectTexts(svg, {"Time (s)", "Attitude (deg)", "Rate (deg/s)", "Pitch attitude θ (left axis)",
                    "Pitch rate q (right axis)"});
  EXPECT_EQ(svg.PlotsTitled("Pitch"), 2);
}

TEST(Figures, SizeOverrideReachesThePng) {
  ScratchDir dir;
  RenderOptions options;
  options.width_px = 640;
  options.height_px = 480;
  Draw(dir, Loop2Locus(), "small.PNG", options);  // extension case does not matter
  ExpectPng(dir.File("small.PNG"), 640, 480);
}

}  // namespace
}  // namespace locus::plots::testing
