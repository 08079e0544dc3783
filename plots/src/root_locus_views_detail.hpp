// The root-locus figure's views and panels (private; the public side is
// locus/plots/root_locus_views.hpp).
#pragma once

#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "locus/plots/render.hpp"
#include "script.hpp"

namespace locus::plots::detail {

/// A view of the s plane: [x0, x1] x [y0, y1].
struct View {
  double x0 = 0.0, x1 = 0.0, y0 = 0.0, y1 = 0.0;
  bool Contains(std::complex<double> z) const {
    return z.real() >= x0 && z.real() <= x1 && z.imag() >= y0 && z.imag() <= y1;
  }
  double Width() const { return x1 - x0; }
};

/// The axes of a root-locus panel are equally scaled when that widens the shorter range (the
/// dominant or given view) by at most this factor; beyond it (tall, narrow data such as the
/// paper's Fig. 11, 10 wide and 66 tall, which equal scales would draw 160 wide) the axes are
/// scaled separately and the ranges hug the data.
inline constexpr double kMaxEqualScaleStretch = 2.0;

/// Widens `v` about its centre to `aspect` (width / height of the plotting area) when that needs
/// a factor of at most `max_stretch` on one axis, and says whether it did (equal scales); else
/// leaves `v` as it is.
bool FitEqualScale(double aspect, double max_stretch, View* v);

/// "NAME = value", the one format of every gain on the figure: 4 significant digits for
/// 1e-3 <= |value| < 1e4 (0.1, 1.813, 1000), else m·10^{n} with m to 4 significant digits
/// (2.5·10^{6}) and 10^{n} for a power of ten.
std::string GainText(const std::string& name, double k);

/// The key's entries in plot order; the closed-loop pole sets' entries start at first_closed_loop.
struct RootLocusKey {
  std::vector<std::string> titles;
  std::size_t first_closed_loop = 0;
};
RootLocusKey RootLocusKeyTitles(const RootLocusPlot& p);

/// Where the panels go and what they show.
struct RootLocusPanels {
  Layout main;  ///< the main panel's plotting area and the key (below both panels)
  View main_view;
  bool main_equal_scale = true;  ///< false: the axes are scaled separately (kMaxEqualScaleStretch)
  bool automatic = true;
  bool overview = false;
  Layout overview_area;  ///< no key
  View overview_view;
  bool overview_equal_scale = true;
  std::vector<std::string> outside;
  /// Without an overview: the plot with only the markers the main view shows (what the figure
  /// draws and its key lists); with one, empty (the plot as given).
  std::optional<RootLocusPlot> shown;
};

/// The panels of `p` on `canvas` (canvas.root_locus_overview says whether there is an
/// overview).
RootLocusPanels PlanRootLocusPanels(const RootLocusPlot& p, const Canvas& canvas);

/// Whether `p` gets an overview when drawn on `canvas` as a single panel: the default view, and
/// something outside it.
bool RootLocusWantsOverview(const RootLocusPlot& p, const Canvas& canvas);

/// The canvas is this much wider with an overview (unless the caller set the width).
inline constexpr double kOverviewWidening = 1.35;

/// The image size for `figure` in `format` ("png", "svg") with `options`: the caller's, else
/// the style's default for the figure kind (a root locus with an overview widened). render.cpp.
Canvas CanvasFor(const Figure& figure, const std::string& format, const RenderOptions& options);

}  // namespace locus::plots::detail
