// Axis limits given by the user (`--xlim LO:HI`, `--ylim LO:HI`, a scenario's [[plot]] keys) set
// on any figure: what "x" and "y" mean depends on the figure kind.
//
//   figure       x                          y
//   Bode         frequency (rad/s, log)     magnitude (dB), the top panel
//   Nyquist      real part of L(jw)         imaginary part of L(jw)
//   Nichols      open-loop phase (deg)      open-loop magnitude (dB)
//   root locus   real axis sigma (1/s)      imaginary axis j omega (rad/s)
//   time         time (s)                   the left axis's signal
//   line plot    the shared x axis          the top panel's y axis
//
// Limits only change the view: the data (the frequency grid, the traced branches, the simulated
// time) are what the command computed. An axis without limits keeps the figure's default; on
// the equally scaled figures (Nyquist, root locus) it is fitted to the given one.
#pragma once

#include <optional>
#include <string>

#include "locus/plots/figure.hpp"
#include "locus/plots/line_plot.hpp"

namespace locus::plots {

/// What the x and y limits of `figure` set, for help texts and messages
/// ("frequency (rad/s)", "magnitude (dB)").
std::string XLimitMeaning(const Figure& figure);
std::string YLimitMeaning(const Figure& figure);
/// Whether the x axis of `figure` is logarithmic (limits must then be > 0).
bool XAxisIsLogarithmic(const Figure& figure);

/// Sets the view of `figure` to `x` and `y` (either may be empty: not given). The ranges must
/// have finite min < max (min > 0 on a logarithmic x axis): checked by the caller; an invalid
/// range makes the figure invalid (Render refuses it).
/// Root locus with one axis given: the other is fitted to the data in view (the open-loop poles
/// and zeros, the branch points, the imaginary axis), symmetric about the real axis for y.
void SetAxisLimits(Figure* figure, const std::optional<AxisRange>& x,
                   const std::optional<AxisRange>& y);
void SetAxisLimits(LinePlot* plot, const std::optional<AxisRange>& x,
                   const std::optional<AxisRange>& y);

}  // namespace locus::plots
