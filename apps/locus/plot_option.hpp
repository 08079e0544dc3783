// `--plot FILE`, `--show`, `--xlim LO:HI` and `--ylim LO:HI` for subcommands that draw a figure.
//
// A command calls AddPlotOptions in its setup; CLI11 then checks --plot while parsing, before
// the analysis runs: the file's extension must name a format the plots library draws (.png,
// .svg, any case) and its directory must exist, else the command stops with exit code 2 and a
// message naming the file. After the analysis, the command converts its result into a
// locus::plots figure and calls EmitPlot. A failure while drawing leaves no plot file.
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <utility>

#if LOCUS_HAVE_PLOTS
#include "locus/plots/line_plot.hpp"
#include "locus/plots/plots.hpp"
#endif

namespace locus::cli {

struct PlotRequest {
  std::string path;   ///< --plot FILE; empty when not given
  bool show = false;  ///< --show
  std::string xlim;   ///< --xlim LO:HI as given; empty when not given
  std::string ylim;   ///< --ylim LO:HI as given; empty when not given
  bool Requested() const { return !path.empty() || show; }
};

/// What --xlim and --ylim set on a command's figure, for their help texts and the parse-time
/// check (a logarithmic x axis needs LO > 0). The defaults describe every kind of figure.
struct PlotAxes {
  std::string x =
      "the horizontal axis: frequency in rad/s (Bode), real part (Nyquist, root "
      "locus), phase in deg (Nichols), time in s";
  std::string y =
      "the vertical axis: magnitude in dB (Bode, Nichols), imaginary part (Nyquist, "
      "root locus), the response (time plots)";
  bool log_x = false;
};

/// Adds --plot FILE, --show, --xlim LO:HI and --ylim LO:HI to `sub`; the parsed values go to
/// *request, which must outlive the parse. --xlim and --ylim are checked while parsing (two
/// finite numbers LO < HI, LO > 0 when axes.log_x) and applied by StagedOutputs::Plot and
/// EmitPlot. In a build without the plots library (LOCUS_BUILD_PLOTS=OFF) the options exist
/// but --plot and --show are rejected at parse time with a message saying so.
void AddPlotOptions(CLI::App& sub, PlotRequest* request, const PlotAxes& axes = {});

/// The axes of each kind of figure, for AddPlotOptions.
PlotAxes BodeAxes();     ///< frequency (log), magnitude in dB of the top panel
PlotAxes NyquistAxes();  ///< real and imaginary parts of L(jw)
PlotAxes NicholsAxes();  ///< phase in deg, magnitude in dB
PlotAxes LocusAxes();    ///< real and imaginary axes of the s plane
PlotAxes TimeAxes();     ///< time in s, the response

/// "LO:HI" as two finite numbers LO < HI (LO > 0 when `positive`). Throws InputError naming
/// `where` (e.g. "--xlim", "plot[2].xlim") and the text.
std::pair<double, double> ParseAxisLimits(const std::string& text, const std::string& where,
                                          bool positive = false);

/// Why `path` cannot be a --plot file (unsupported extension, missing directory, a build
/// without plots), or empty when it can. The check CLI11 runs for --plot.
std::string PlotPathProblem(const std::string& path);

#if LOCUS_HAVE_PLOTS
/// Sets the view of `figure` to the limits `xlim` and `ylim` ("LO:HI"; empty: not given), as
/// locus::plots::SetAxisLimits does (x = frequency for Bode, real axis for Nyquist and root
/// locus, phase for Nichols, time for time plots; y = magnitude in dB for Bode and Nichols,
/// imaginary axis, the output). `where_x` and `where_y` name the inputs in messages ("--xlim",
/// "plot[2].xlim"). Throws InputError (exit 2) for a text that is not LO:HI with finite
/// LO < HI, or LO <= 0 on Bode's logarithmic frequency axis.
void ApplyAxisLimits(const std::string& xlim, const std::string& ylim, const std::string& where_x,
                     const std::string& where_y, plots::Figure* figure);
/// The same for a line plot (x: the shared axis, LO > 0 when it is logarithmic; y: the top
/// panel's).
void ApplyAxisLimits(const std::string& xlim, const std::string& ylim, const std::string& where_x,
                     const std::string& where_y, plots::LinePlot* plot);

/// Draws `figure` as requested: into request.path when given, in a window when --show was
/// given and a display exists. Prints to stderr why no window opened (no display, no window
/// terminal) and gnuplot's warnings, prefixed "locus: note:". Throws like
/// locus::plots::Render (InputError: exit 2; NumericalError: exit 1).
void EmitPlot(const PlotRequest& request, const locus::plots::Figure& figure);
#endif

}  // namespace locus::cli
