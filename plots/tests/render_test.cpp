// Render's contract: the format follows the extension, bad input and gnuplot failures throw
// the documented errors with useful messages, and a failure leaves no file (nor a temporary)
// behind and an existing file untouched.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <limits>

#include "locus/core/error.hpp"
#include "locus/plots/line_plot.hpp"
#include "plot_test_util.hpp"

namespace locus::plots::testing {
namespace {

std::string Expect(const std::function<void()>& f, bool input_error) {
  try {
    f();
  } catch (const InputError& e) {
    EXPECT_TRUE(input_error) << "InputError: " << e.what();
    return e.what();
  } catch (const NumericalError& e) {
    EXPECT_FALSE(input_error) << "NumericalError: " << e.what();
    return e.what();
  }
  ADD_FAILURE() << "nothing thrown";
  return "";
}

TEST(FormatFromPath, ExtensionsCaseInsensitive) {
  EXPECT_EQ(FormatFromPath("a.png"), ImageFormat::kPng);
  EXPECT_EQ(FormatFromPath("dir.svg/b.PNG"), ImageFormat::kPng);
  EXPECT_EQ(FormatFromPath("c.Svg"), ImageFormat::kSvg);
  for (const char* bad : {"x.pdf", "x", "x.png.txt", ".png", "x.svgz"}) {
    const std::string what = Expect([&] { FormatFromPath(bad); }, true);
    EXPECT_NE(what.find(bad), std::string::npos) << what;
    EXPECT_NE(what.find(".png, .svg"), std::string::npos) << what;
  }
}

TEST(RenderFailures, BadExtensionWritesNothing) {
  ScratchDir dir;
  if (dir.Kept()) GTEST_SKIP() << "needs an empty directory";
  const std::string what = Expect([&] { Render(Loop3Bode(), dir.File("bode.pdf")); }, true);
  EXPECT_NE(what.find("bode.pdf"), std::string::npos) << what;
  EXPECT_TRUE(dir.Entries().empty());
}

TEST(RenderFailures, MissingGnuplotIsNumericalErrorAndWritesNothing) {
  ScratchDir dir;
  if (dir.Kept()) GTEST_SKIP() << "needs an empty directory";
  RenderOptions options;
  options.gnuplot_program = "/nonexistent/bin/gnuplot";
  const std::string what =
      Expect([&] { Render(Loop3Bode(), dir.File("bode.png"), options); }, false);
  EXPECT_NE(what.find("/nonexistent/bin/gnuplot"), std::string::npos) << what;
  EXPECT_NE(what.find("No such file"), std::string::npos) << what;
  EXPECT_TRUE(dir.Entries().empty());
}

TEST(RenderFailures, GnuplotErrorGivesItsMessageAndKeepsTheOldFile) {
  ScratchDir dir;
  if (dir.Kept()) GTEST_SKIP() << "needs an empty directory";
  const std::string path = dir.File("bode.svg");
  {
    std::ofstream old(path);
    old << "previous plot";
  }
  // The real gnuplot, fed Render's script followed by a command it must reject (as it would
  // reject data it cannot draw): it draws, then fails with status 1 and its own message.
  const std::string wrapper = dir.File("failing_gnuplot.sh");
  {
    std::ofstream sh(wrapper);
    sh << "#!/bin/sh\n{ cat; echo 'plot $no_such_block'; } | exec gnuplot \"$@\"\n";
  }
  fs::permissions(wrapper, fs::perms::owner_all);
  RenderOptions options;
  options.gnuplot_program = wrapper;
  const std::string what = Expect([&] { Render(Loop3Bode(), path, options); }, false);
  EXPECT_NE(what.find("no datablock named $no_such_block"), std::string::npos) << what;
  EXPECT_NE(what.find("gnuplot exited with status 1"), std::string::npos) << what;
  EXPECT_NE(what.find(path), std::string::npos) << what;
  EXPECT_TRUE(ReadAll(path) == "previous plot");
  std::vector<std::string> entries = dir.Entries();
  std::sort(entries.begin(), entries.end());
  EXPECT_EQ(entries, (std::vector<std::string>{"bode.svg", "failing_gnuplot.sh"}));
}

TEST(RenderFailures, CurveWithoutFinitePointsIsInputError) {
  ScratchDir dir;
  if (dir.Kept()) GTEST_SKIP() << "needs an empty directory";
  BodePlot bode = Loop3Bode();
  for (double& m : bode.magnitude_db) m = std::numeric_limits<double>::quiet_NaN();
  bode.magnitude_db[7] = 0.0;  // one point is not a curve
  const std::string what = Expect([&] { Render(bode, dir.File("bode.png")); }, true);
  EXPECT_NE(what.find("magnitude_db has 1 finite points"), std::string::npos) << what;
  EXPECT_TRUE(dir.Entries().empty());
}

TEST(Render, ScriptFileInTmpdirIsRemovedAndLargeDataIsFast) {
  // gnuplot loads the script from a temporary file in $TMPDIR (it reads a pipe a byte at a time):
  // the file is gone afterwards, on success and on failure, and 200,000 points draw in seconds
  // (through the pipe they took about 30 s on this machine).
  ScratchDir out;
  ScratchDir tmp;
  if (out.Kept() || tmp.Kept()) GTEST_SKIP() << "needs empty directories";
  // TMPDIR restored however the test ends (later tests draw through it too).
  struct RestoreTmpdir {
    bool had;
    std::string value;
    ~RestoreTmpdir() { had ? setenv("TMPDIR", value.c_str(), 1) : unsetenv("TMPDIR"); }
  } restore{std::getenv("TMPDIR") != nullptr,
            std::getenv("TMPDIR") != nullptr ? std::getenv("TMPDIR") : ""};
  setenv("TMPDIR", tmp.File("").c_str(), 1);
  BodePlot big = Loop3Bode();
  const std::size_t n = 200000;
  big.omega_rad_s.resize(n);
  big.magnitude_db.resize(n);
  big.phase_deg.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double w = std::pow(10.0, -2.0 + 4.0 * static_cast<double>(i) / (n - 1));
    big.omega_rad_s[i] = w;
    big.magnitude_db[i] = -20.0 * std::log10(w);
    big.phase_deg[i] = -90.0;
  }
  big.gain_crossovers.clear();
  big.phase_crossovers.clear();
  const auto start = std::chrono::steady_clock::now();
  Render(big, out.File("big.png"));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 20.0);
  EXPECT_TRUE(tmp.Entries().empty());
  RenderOptions failing;
  failing.gnuplot_program = "true";
  EXPECT_THROW(Render(Loop3Bode(), out.File("none.png"), failing), NumericalError);
  EXPECT_TRUE(tmp.Entries().empty());
}

TEST(RenderFailures, GnuplotThatDrawsNothingIsAnError) {
  ScratchDir dir;
  if (dir.Kept()) GTEST_SKIP() << "needs an empty directory";
  RenderOptions options;
  options.gnuplot_program = "true";  // exits 0 at once, without reading or writing
  const std::string what =
      Expect([&] { Render(Loop2Locus(), dir.File("locus.png"), options); }, false);
  EXPECT_NE(what.find("produced no image"), std::string::npos) << what;
  EXPECT_TRUE(dir.Entries().empty());
}

TEST(RenderFailures, InvalidFigureIsInputError) {
  ScratchDir dir;
  if (dir.Kept()) GTEST_SKIP() << "needs an empty directory";
  BodePlot bode = Loop3Bode();
  bode.phase_deg.pop_back();
  std::string what = Expect([&] { Render(bode, dir.File("bode.png")); }, true);
  EXPECT_NE(what.find("omega_rad_s has 400 values but phase_deg has 399"), std::string::npos)
      << what;
  RootLocusPlot locus = Loop2Locus();
  locus.branches[1].gain[5] = 0.0;  // gains must not decrease along a branch
  what = Expect([&] { Render(locus, dir.File("locus.svg")); }, true);
  EXPECT_NE(what.find("branch 2"), std::string::npos) << what;
  BodePlot zero_frequency = Loop3Bode();
  zero_frequency.omega_rad_s[0] = 0.0;  // not on a log axis
  what = Expect([&] { Render(zero_frequency, dir.File("bode.png")); }, true);
  EXPECT_NE(what.find("omega_rad_s[0]"), std::string::npos) << what;
  EXPECT_TRUE(dir.Entries().empty());
}

TEST(RenderFailures, MissingDirectoryIsInputError) {
  ScratchDir dir;
  const std::string path = dir.File("no/such/dir/bode.png");
  const std::string what = Expect([&] { Render(Loop3Bode(), path); }, true);
  EXPECT_NE(what.find(path), std::string::npos) << what;
}

TEST(RenderFailures, SucceedingReplacesTheOldFileWholly) {
  ScratchDir dir;
  if (dir.Kept()) GTEST_SKIP() << "needs an empty directory";
  const std::string path = dir.File("locus.png");
  {
    std::ofstream old(path);
    old << "previous plot";
  }
  Render(Loop2Locus(), path);
  EXPECT_TRUE(ReadPng(path).signature_ok);
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"locus.png"});
}

class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    const char* old = std::getenv(name);
    had_ = old != nullptr;
    if (had_) old_ = old;
    if (value) {
      setenv(name, value, 1);
    } else {
      unsetenv(name);
    }
  }
  ~ScopedEnv() {
    if (had_) {
      setenv(name_, old_.c_str(), 1);
    } else {
      unsetenv(name_);
    }
  }

 private:
  const char* name_;
  bool had_ = false;
  std::string old_;
};

// Whether this gnuplot has a window terminal (the "no window terminal" notices are testable only
// where it has none: gnuplot-nox, as in CI).
bool GnuplotHasWindowTerminal() {
  return std::system(
             "gnuplot -d -e \"exit status (strstrt(GPVAL_TERMINALS, ' qt ') + "
             "strstrt(GPVAL_TERMINALS, ' wxt ') + strstrt(GPVAL_TERMINALS, ' x11 ') > 0 ? 0 : "
             "1)\" 2>/dev/null") == 0;
}

TEST(Show, WithoutDisplaySaysSoAndStillWritesTheFile) {
  ScopedEnv display("DISPLAY", nullptr);
  ScopedEnv wayland("WAYLAND_DISPLAY", nullptr);
  ScratchDir dir;
  RenderOptions options;
  options.show = true;
  const RenderReport report = Render(Loop2Locus(), dir.File("locus.png"), options);
  EXPECT_FALSE(report.window_opened);
  EXPECT_NE(report.notice.find("DISPLAY is not set"), std::string::npos) << report.notice;
  EXPECT_TRUE(ReadPng(dir.File("locus.png")).signature_ok);
  const RenderReport alone = Show(Loop3Bode(), {});
  EXPECT_FALSE(alone.window_opened);
  EXPECT_FALSE(alone.notice.empty());
}

LinePlot SmallLinePlot() {
  LinePlot plot;
  plot.x_label = "K";
  LinePanel panel;
  panel.y_label = "Phase margin (deg)";
  panel.series.push_back({"", {1.0, 2.0, 3.0}, {50.0, 40.0, 30.0}});
  plot.panels.push_back(panel);
  return plot;
}

TEST(Show, LinePlotWithoutDisplaySaysSoAndStillWritesTheFile) {
  ScopedEnv display("DISPLAY", nullptr);
  ScopedEnv wayland("WAYLAND_DISPLAY", nullptr);
  ScratchDir dir;
  RenderOptions options;
  options.show = true;
  const RenderReport report = RenderLinePlot(SmallLinePlot(), dir.File("pm.png"), options);
  EXPECT_FALSE(report.window_opened);
  EXPECT_NE(report.notice.find("DISPLAY is not set"), std::string::npos) << report.notice;
  EXPECT_TRUE(ReadPng(dir.File("pm.png")).signature_ok);
  const RenderReport alone = ShowLinePlot(SmallLinePlot());
  EXPECT_FALSE(alone.window_opened);
  EXPECT_NE(alone.notice.find("DISPLAY is not set"), std::string::npos) << alone.notice;
  EXPECT_THROW(ShowLinePlot(LinePlot{}), InputError);  // no panel: refused before gnuplot
}

TEST(Show, DisplayButNoWindowTerminalSaysSo) {
  if (GnuplotHasWindowTerminal()) GTEST_SKIP() << "this gnuplot has a window terminal";
  ScopedEnv display("DISPLAY", ":99");
  const RenderReport report = Show(Loop2Locus(), {});
  EXPECT_FALSE(report.window_opened);
  EXPECT_NE(report.notice.find("no window terminal"), std::string::npos) << report.notice;
}

TEST(Show, LinePlotWithDisplayButNoWindowTerminalSaysSo) {
  if (GnuplotHasWindowTerminal()) GTEST_SKIP() << "this gnuplot has a window terminal";
  ScopedEnv display("DISPLAY", ":99");
  const RenderReport report = ShowLinePlot(SmallLinePlot());
  EXPECT_FALSE(report.window_opened);
  EXPECT_NE(report.notice.find("no window terminal"), std::string::npos) << report.notice;
}

}  // namespace
}  // namespace locus::plots::testing
