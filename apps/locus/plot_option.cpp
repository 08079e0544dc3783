#include "plot_option.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>

#include "locus/core/error.hpp"

namespace locus::cli {

std::string PlotPathProblem(const std::string& path) {
#if LOCUS_HAVE_PLOTS
  try {
    locus::plots::FormatFromPath(path);
  } catch (const locus::InputError& e) {
    return e.what();
  }
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(path).parent_path();
  std::error_code ec;
  if (!dir.empty() && !fs::is_directory(dir, ec)) {
    return path + ": the directory '" + dir.string() + "' does not exist";
  }
  return "";
#else
  return path + ": this locus was built without plots (LOCUS_BUILD_PLOTS=OFF)";
#endif
}

PlotAxes BodeAxes() {
  return {.x = "the frequency in rad/s (logarithmic: LO > 0)",
          .y = "the magnitude in dB (the top panel)",
          .log_x = true};
}
PlotAxes NyquistAxes() {
  return {.x = "the real part of L(jω)", .y = "the imaginary part of L(jω)", .log_x = false};
}
PlotAxes NicholsAxes() {
  return {.x = "the open-loop phase in deg", .y = "the open-loop magnitude in dB", .log_x = false};
}
PlotAxes LocusAxes() {
  return {.x = "the real axis σ in 1/s", .y = "the imaginary axis jω in rad/s", .log_x = false};
}
PlotAxes TimeAxes() {
  return {.x = "the time in s", .y = "the response (the left axis)", .log_x = false};
}

std::pair<double, double> ParseAxisLimits(const std::string& text, const std::string& where,
                                          bool positive) {
  const auto fail = [&](const std::string& why) {
    throw InputError({.input = where, .text = text}, why);
  };
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos || text.find(':', colon + 1) != std::string::npos) {
    fail("expected LO:HI, two numbers with LO < HI, e.g. -2:1.5");
  }
  double ends[2] = {0.0, 0.0};
  const std::string parts[2] = {text.substr(0, colon), text.substr(colon + 1)};
  for (int k = 0; k < 2; ++k) {
    const char* begin = parts[k].c_str();
    char* end = nullptr;
    errno = 0;
    ends[k] = std::strtod(begin, &end);
    if (parts[k].empty() || end != begin + parts[k].size()) {
      fail("'" + parts[k] + "' is not a number (expected LO:HI, e.g. -2:1.5)");
    }
    if (errno == ERANGE || !std::isfinite(ends[k])) {
      fail("'" + parts[k] + "' is not a finite number");
    }
  }
  if (!(ends[0] < ends[1])) fail("LO must be below HI");
  if (positive && !(ends[0] > 0.0)) {
    fail("the axis is logarithmic (frequency in rad/s): LO must be > 0");
  }
  return {ends[0], ends[1]};
}

void AddPlotOptions(CLI::App& sub, PlotRequest* request, const PlotAxes& axes) {
  sub.add_option("--plot", request->path,
                 "Draw the result into FILE; the format follows the extension (.png, .svg)")
      ->type_name("FILE")
      ->check(CLI::Validator([](std::string& path) { return PlotPathProblem(path); }, "FILE",
                             "plot file"));
  auto* show = sub.add_flag("--show", request->show,
                            "Also open the plot in a window (when a display is available)");
  const bool log_x = axes.log_x;
  sub.add_option("--xlim", request->xlim,
                 "The plot's view LO:HI on " + axes.x + " (the data are unchanged)")
      ->check(CLI::Validator(
          [log_x](std::string& text) {
            try {
              (void)ParseAxisLimits(text, "--xlim", log_x);
            } catch (const InputError& e) {
              return "'" + text + "': " + e.message();  // CLI11 puts the option's name first
            }
            return std::string();
          },
          "", "axis limits"));
  sub.add_option("--ylim", request->ylim, "The plot's view LO:HI on " + axes.y)
      ->check(CLI::Validator(
          [](std::string& text) {
            try {
              (void)ParseAxisLimits(text, "--ylim");
            } catch (const InputError& e) {
              return "'" + text + "': " + e.message();  // CLI11 puts the option's name first
            }
            return std::string();
          },
          "", "axis limits"));
#if !LOCUS_HAVE_PLOTS
  show->check(CLI::Validator(
      [](std::string&) {
        return std::string("--show: this locus was built without plots (LOCUS_BUILD_PLOTS=OFF)");
      },
      "", "plots"));
#else
  (void)show;
#endif
}

#if LOCUS_HAVE_PLOTS
namespace {

std::optional<locus::plots::AxisRange> Limits(const std::string& text, const std::string& where,
                                              bool positive) {
  if (text.empty()) return std::nullopt;
  const auto [lo, hi] = ParseAxisLimits(text, where, positive);
  return locus::plots::AxisRange{lo, hi};
}

}  // namespace

void ApplyAxisLimits(const std::string& xlim, const std::string& ylim, const std::string& where_x,
                     const std::string& where_y, locus::plots::Figure* figure) {
  const auto x = Limits(xlim, where_x, locus::plots::XAxisIsLogarithmic(*figure));
  const auto y = Limits(ylim, where_y, false);
  locus::plots::SetAxisLimits(figure, x, y);
}

void ApplyAxisLimits(const std::string& xlim, const std::string& ylim, const std::string& where_x,
                     const std::string& where_y, locus::plots::LinePlot* plot) {
  const auto x = Limits(xlim, where_x, plot->log_x);
  const auto y = Limits(ylim, where_y, false);
  locus::plots::SetAxisLimits(plot, x, y);
}

void EmitPlot(const PlotRequest& request, const locus::plots::Figure& given) {
  locus::plots::Figure figure = given;
  ApplyAxisLimits(request.xlim, request.ylim, "--xlim", "--ylim", &figure);
  locus::plots::RenderReport report;
  if (!request.path.empty()) {
    locus::plots::RenderOptions options;
    options.show = request.show;
    report = locus::plots::Render(figure, request.path, options);
  } else if (request.show) {
    report = locus::plots::Show(figure);
  } else {
    return;
  }
  if (!report.notice.empty()) std::cerr << "locus: note: " << report.notice << "\n";
  if (!report.gnuplot_warnings.empty()) {
    std::cerr << "locus: note: gnuplot said:\n" << report.gnuplot_warnings << "\n";
  }
}
#endif

}  // namespace locus::cli
