// The --plot / --show helper of the locus command (apps/locus/plot_option.cpp): a bad --plot
// file is refused while parsing, before any analysis would run, with a message naming it.
#include "plot_option.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <tuple>

#include "locus/core/error.hpp"
#include "plot_test_util.hpp"

namespace locus::cli {
namespace {

/// Parses `args` for a subcommand "draw" set up with AddPlotOptions; returns the CLI11 error
/// message, or "" when parsing succeeded. *ran tells whether the analysis callback ran.
std::string Parse(std::vector<std::string> args, PlotRequest* request, bool* ran,
                  const PlotAxes& axes = {}) {
  CLI::App app{"test"};
  CLI::App* sub = app.add_subcommand("draw");
  AddPlotOptions(*sub, request, axes);
  *ran = false;
  sub->callback([ran] { *ran = true; });
  std::vector<std::string> all = {"draw"};
  all.insert(all.end(), args.begin(), args.end());
  std::reverse(all.begin(), all.end());  // CLI11's vector form takes them last first
  try {
    app.parse(all);
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  return "";
}

TEST(PlotOption, AcceptsPngAndSvg) {
  plots::testing::ScratchDir dir;
  for (const std::string name : {"a.png", "b.SVG"}) {
    PlotRequest request;
    bool ran = false;
    EXPECT_EQ(Parse({"--plot", dir.File(name), "--show"}, &request, &ran), "");
    EXPECT_TRUE(ran);
    EXPECT_EQ(request.path, dir.File(name));
    EXPECT_TRUE(request.show);
  }
  PlotRequest none;
  bool ran = false;
  EXPECT_EQ(Parse({}, &none, &ran), "");
  EXPECT_FALSE(none.Requested());
}

TEST(PlotOption, RefusesBadExtensionBeforeTheAnalysis) {
  plots::testing::ScratchDir dir;
  PlotRequest request;
  bool ran = true;
  const std::string what = Parse({"--plot", dir.File("locus.pdf")}, &request, &ran);
  EXPECT_FALSE(ran);
  EXPECT_NE(what.find("locus.pdf"), std::string::npos) << what;
  EXPECT_NE(what.find(".png, .svg"), std::string::npos) << what;
  EXPECT_TRUE(dir.Kept() || dir.Entries().empty());
}

TEST(PlotOption, RefusesMissingDirectory) {
  PlotRequest request;
  bool ran = true;
  const std::string what = Parse({"--plot", "/nonexistent/dir/locus.png"}, &request, &ran);
  EXPECT_FALSE(ran);
  EXPECT_NE(what.find("'/nonexistent/dir' does not exist"), std::string::npos) << what;
}

TEST(PlotOption, AxisLimitsAreCheckedWhileParsing) {
  PlotRequest request;
  bool ran = false;
  EXPECT_EQ(Parse({"--xlim", "-2:1.5", "--ylim", "-1e3:-10"}, &request, &ran), "");
  EXPECT_TRUE(ran);
  EXPECT_EQ(request.xlim, "-2:1.5");
  EXPECT_EQ(request.ylim, "-1e3:-10");
  // Bad texts: each refused before the analysis, naming the option and the text.
  for (const auto& [option, text, why] :
       std::vector<std::tuple<std::string, std::string, std::string>>{
           {"--xlim", "1", "expected LO:HI"},
           {"--xlim", "1:2:3", "expected LO:HI"},
           {"--ylim", "2:1", "LO must be below HI"},
           {"--ylim", "1:1", "LO must be below HI"},
           {"--xlim", "a:2", "'a' is not a number"},
           {"--xlim", "0:inf", "not a finite number"},
           {"--ylim", "nan:1", "not a finite number"},
           {"--ylim", ":1", "'' is not a number"},
       }) {
    PlotRequest r;
    ran = true;
    const std::string what = Parse({option, text}, &r, &ran);
    EXPECT_FALSE(ran) << option << " " << text;
    EXPECT_NE(what.find(option), std::string::npos) << what;
    EXPECT_NE(what.find(text), std::string::npos) << what;
    EXPECT_NE(what.find(why), std::string::npos) << what;
  }
  // A logarithmic frequency axis needs LO > 0; the magnitude axis does not.
  PlotRequest bode;
  const std::string what = Parse({"--xlim", "0:10"}, &bode, &ran, BodeAxes());
  EXPECT_FALSE(ran);
  EXPECT_NE(what.find("LO must be > 0"), std::string::npos) << what;
  EXPECT_EQ(Parse({"--xlim", "0.1:10", "--ylim", "-60:0"}, &bode, &ran, BodeAxes()), "");
}

TEST(PlotOption, ApplyAxisLimitsSetsTheViewOrNamesTheInput) {
  plots::Figure bode = plots::testing::Loop3Bode();
  ApplyAxisLimits("0.1:10", "-40:20", "--xlim", "--ylim", &bode);
  const auto& b = std::get<plots::BodePlot>(bode);
  ASSERT_TRUE(b.omega_range_rad_s && b.magnitude_range_db);
  EXPECT_EQ(b.omega_range_rad_s->min, 0.1);
  EXPECT_EQ(b.omega_range_rad_s->max, 10.0);
  EXPECT_EQ(b.magnitude_range_db->min, -40.0);
  EXPECT_EQ(b.magnitude_range_db->max, 20.0);
  EXPECT_FALSE(b.phase_range_deg.has_value());
  // Empty: not given, nothing changes.
  plots::Figure locus = plots::testing::Loop2Locus();
  ApplyAxisLimits("", "", "plot[1].xlim", "plot[1].ylim", &locus);
  EXPECT_FALSE(std::get<plots::RootLocusPlot>(locus).real_range_1_s.has_value());
  // The names given are in the message: a scenario's [[plot]] keys.
  try {
    ApplyAxisLimits("-1:10", "", "plot[2].xlim", "plot[2].ylim", &bode);
    ADD_FAILURE() << "a negative frequency was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("plot[2].xlim"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("LO must be > 0"), std::string::npos) << e.what();
  }
  try {
    ApplyAxisLimits("", "3:2", "plot[2].xlim", "plot[2].ylim", &locus);
    ADD_FAILURE() << "LO > HI was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("plot[2].ylim"), std::string::npos) << e.what();
  }
  // A line plot: x on its shared axis, y on the top panel.
  plots::LinePlot line;
  line.log_x = true;
  line.panels.push_back({"a", {{"", {1.0, 2.0}, {3.0, 1.0}}}});
  ApplyAxisLimits("1:2", "0:5", "--xlim", "--ylim", &line);
  ASSERT_TRUE(line.x_range && line.top_y_range);
  EXPECT_EQ(line.top_y_range->max, 5.0);
  EXPECT_THROW(ApplyAxisLimits("-1:2", "", "--xlim", "--ylim", &line), InputError);
}

TEST(PlotOption, EmitPlotWritesTheFile) {
  plots::testing::ScratchDir dir;
  PlotRequest request;
  request.path = dir.File("emitted.svg");
  EmitPlot(request, plots::testing::Loop2Locus());
  EXPECT_TRUE(plots::testing::ReadSvg(request.path).well_formed);
}

}  // namespace
}  // namespace locus::cli
