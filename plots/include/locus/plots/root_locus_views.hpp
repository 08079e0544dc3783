// The views of a root-locus figure, as numbers: the main view and, when something lies outside
// it, the full view drawn in a second panel beside it (RootLocusPlot::overview). Render draws
// exactly these; tests and callers read them here instead of parsing the gnuplot script.
//
// Main view: the plot's ranges when given (widened about their centre to the plotting area's
// aspect ratio when that takes at most a factor of 2, so that the axes are equally scaled; else
// exactly as given, the axes scaled separately), else the dominant region (see RootLocusPlot).
// Overview, only for the default view and RootLocusPlot::overview: the box of every open-loop
// pole and zero, breakaway point, j omega crossing (+- j omega), closed-loop pole, the asymptote
// centroid and the branch points up to the largest gain among the breakaway, crossing and
// closed-loop gains (and each branch's first point), joined with the main view, with a margin of
// a tenth of its extent, symmetric about the real axis, fitted to its panel's aspect ratio (or,
// when that would widen it more than twice, with a tenth of each range's own span). It
// is drawn when one of those points lies outside the main view. With it the image is 1.35 times
// as wide (the main panel keeps its size; the overview column is on the right), unless
// RenderOptions sets the width.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "locus/plots/figure.hpp"
#include "locus/plots/render.hpp"

namespace locus::plots {

struct RootLocusView {
  AxisRange real_1_s;
  AxisRange imag_rad_s;
};

struct RootLocusViews {
  RootLocusView main;
  bool main_automatic = true;  ///< false: the plot's own ranges
  /// Whether the main panel's axes are equally scaled: when that widens the shorter range by at
  /// most a factor of 2; else the axes are scaled separately and the ranges hug the data (or are
  /// the given ranges exactly).
  bool main_equal_scale = true;
  bool overview_equal_scale = true;  ///< the same for the overview panel
  /// The main panel's pixels per unit of Re over its pixels per unit of Im: 1 at equal scales.
  /// A curve's turn between two points looks up to max(scale_ratio, 1 / scale_ratio) times
  /// sharper than it is.
  double scale_ratio = 1.0;
  /// The full view of the second panel; empty when everything is inside the main view.
  std::optional<RootLocusView> overview;
  /// What lies outside the main view, in words: "open-loop poles", "open-loop zeros",
  /// "breakaway points", "jω-axis crossings", "closed-loop poles", "asymptote centroid",
  /// "branches" (empty without an overview).
  std::vector<std::string> outside;
  int width_px = 0;  ///< the image's size as drawn
  int height_px = 0;
};

/// The views Render draws for `plot` in `format` with `options` (the image size). Throws
/// InputError for an invalid plot, as Render does.
RootLocusViews PlanRootLocusViews(const RootLocusPlot& plot, ImageFormat format = ImageFormat::kPng,
                                  const RenderOptions& options = {});

}  // namespace locus::plots
