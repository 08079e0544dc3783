// Result -> figure converters shared by every command that draws (bode, margins, nyquist,
// nichols, rlocus, run) and by `locus paper`: plain locus::plots structs filled from the
// analysis results, no drawing here.
#pragma once

#include <string>
#include <vector>

#include "locus/frequency/frequency.hpp"
#include "locus/frequency/frequency_curves.hpp"
#include "locus/frequency/margins.hpp"
#include "locus/rootlocus/root_locus.hpp"

#if LOCUS_HAVE_PLOTS
#include "locus/plots/figure.hpp"
#endif

namespace locus::cli {

#if LOCUS_HAVE_PLOTS

/// Which phase crossovers a Bode figure marks.
enum class PhaseCrossoverMarks {
  kAll,       ///< every one inside the data's frequency range (`locus margins`)
  kHeadline,  ///< only the one of the headline gain margin (a delay loop has one per 360 deg)
};

/// Magnitude and phase of `bode`. With `margins`, every gain crossover inside the data's range
/// is marked with its phase margin (measured from the -180 + 360 k line the curve passes through
/// there), and the phase crossovers chosen by `marks` with their gain margins.
plots::BodePlot BodeFigure(const BodeData& bode, const MarginReport* margins, std::string title,
                           std::string curve_label,
                           PhaseCrossoverMarks marks = PhaseCrossoverMarks::kAll);

plots::NyquistPlot NyquistFigure(const NyquistData& nyquist, std::string title);
plots::NicholsPlot NicholsFigure(const BodeData& nichols, std::string title);

/// What a root-locus figure adds to the result: constant-damping rays and constant-omega_n arcs.
struct LocusFigureExtras {
  std::vector<double> damping_ratios;             ///< each in (0, 1)
  std::vector<double> natural_frequencies_rad_s;  ///< each > 0
  bool gain_ticks = true;
  std::string gain_name = "K";  ///< as the model names it (ModelSource::gain_name)
};

/// Branches (by branch), open-loop poles and zeros, asymptotes, breakaway points, j omega
/// crossings with their gains and the closed-loop poles at RootLocusResult::at_gain. Gains are
/// drawn as |K| (the 0-degree locus has K <= 0). Branches with fewer than two points are left
/// out (the plots library needs two).
plots::RootLocusPlot RootLocusFigure(const RootLocusResult& locus, std::string title,
                                     const LocusFigureExtras& extras = {});

/// The smallest tangent turn between points that SmoothRootLocusFigure asks of the tracer, deg.
inline constexpr double kMinFigureTurnDeg = 0.5;

/// RootLocusFigure of `locus`, the locus of `g` traced with `options`; when that figure is drawn
/// with separate scales (tall or wide data, plots::RootLocusViews::scale_ratio), a unit of one
/// axis is drawn r times as long as one of the other and the polyline's corners look up to r
/// times sharper: the branches are then traced again for the figure with options.max_turn_deg
/// divided by r (at least kMinFigureTurnDeg). The special points and the view are the same.
plots::RootLocusPlot SmoothRootLocusFigure(const TransferFunction& g, RootLocusOptions options,
                                           const RootLocusResult& locus, std::string title,
                                           const LocusFigureExtras& extras = {});

#endif

}  // namespace locus::cli
