// Line plots of measures against a parameter: one panel per quantity, stacked, sharing the x
// axis (a design-study sweep: phase margin, crossing frequency, a root against T1).
//
// A figure kind of its own beside figure.hpp's (it is not part of the Figure variant), drawn with
// the same style (plots/style/locus.gp) and the same guarantees as Render: gnuplot as a child
// process, the image written with locus::io::WriteFileAtomic, so a failure leaves no file.
// NaN and +-Inf values are gaps. Each panel needs at least one series with two finite points.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "locus/plots/render.hpp"

namespace locus::plots {

/// One curve y(x) of a panel; `label` goes in the panel's key (none when empty).
struct LineSeries {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
};

/// One panel: its y-axis label (quantity and unit, "Phase margin (deg)") and its curves.
struct LinePanel {
  std::string y_label;
  std::vector<LineSeries> series;
};

struct LinePlot {
  std::string title;                     ///< above the first panel; empty: none
  std::string x_label;                   ///< under the last panel, "T1 (s)"
  bool log_x = false;                    ///< logarithmic x axis (every x > 0)
  std::vector<LinePanel> panels;         ///< 1..8, top to bottom
  std::optional<AxisRange> x_range;      ///< default: gnuplot's autoscale of the data
  std::optional<AxisRange> top_y_range;  ///< the first panel's y axis; default: autoscale
  bool IsValid(std::string* why) const;
};

/// The gnuplot script drawing `plot` in `format` (for inspection: `gnuplot script.gp > x.png`).
/// Default size: 800 px wide, 90 + 230 px per panel high (PNG); SVG at 0.76 of that. Throws
/// InputError for an invalid plot or options.
std::string LinePlotScript(const LinePlot& plot, ImageFormat format,
                           const RenderOptions& options = {});

/// Draws `plot` into `path` (.png or .svg, as Render). Throws like Render; with options.show the
/// plot is also opened in a window (ShowLinePlot; a window that cannot be opened is a notice).
RenderReport RenderLinePlot(const LinePlot& plot, const std::string& path,
                            const RenderOptions& options = {});

/// Opens `plot` in a gnuplot window (qt, wxt or x11), as Show does for a figure: a notice, and
/// no window, when there is no display or no window terminal.
RenderReport ShowLinePlot(const LinePlot& plot, const RenderOptions& options = {});

}  // namespace locus::plots
