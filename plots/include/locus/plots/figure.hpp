// What the plots library draws: one plain input struct per kind of figure, with units in the
// member names. The structs know nothing of the analyses that fill them (margins, root locus,
// simulation): a command converts its result into one of these and calls locus::plots::Render.
//
// Missing values: a NaN in a curve is a gap (gnuplot does not join across it); +-Inf is treated
// as NaN. Every curve needs at least two finite points for gnuplot to draw it.
//
// Every struct has `bool IsValid(std::string* why) const`: equal lengths of parallel vectors,
// strictly positive frequencies on logarithmic axes, ranges with min < max, finite markers.
// Render throws locus::InputError with the reason when a figure is not valid.
#pragma once

#include <complex>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace locus::plots {

/// A closed axis interval [min, max], min < max, in the unit of the axis it is given for.
struct AxisRange {
  double min = 0.0;
  double max = 0.0;
};

// --- Bode -----------------------------------------------------------------------------------

/// A gain crossover: |L(jw)| = 1 (0 dB) at omega_rad_s. The phase margin is measured from the
/// reference line -180 + 360 k deg that the caller chose (the one next to the phase curve), so
/// the phase curve passes through reference_phase_deg + phase_margin_deg at omega_rad_s.
struct BodeGainCrossover {
  double omega_rad_s = 0.0;
  double phase_margin_deg = 0.0;
  double reference_phase_deg = -180.0;
};

/// A phase crossover: the phase of L(jw) equals phase_deg (-180 + 360 k) at omega_rad_s, where
/// the gain margin is gain_margin_db = -20 log10 |L(jw)|: the magnitude curve passes through
/// -gain_margin_db there.
struct BodePhaseCrossover {
  double omega_rad_s = 0.0;
  double gain_margin_db = 0.0;
  double phase_deg = -180.0;
};

/// A further curve on the axes of a Bode plot (a comparison: a fitted form beside the model,
/// several loops on one chart). Drawn after the main curve, in the palette colour `line_type`
/// (1..8, the style's line types; 0: the next colour after the curves before it), dashed when
/// asked; its label, when not empty, goes in the key of the magnitude panel.
struct BodeCurve {
  std::string label;
  std::vector<double> omega_rad_s;  ///< > 0, increasing
  std::vector<double> magnitude_db;
  std::vector<double> phase_deg;
  int line_type = 0;
  bool dashed = false;
};

/// Magnitude (dB) and phase (deg) of L(jw) against log frequency, two panels sharing the
/// frequency axis. Gain crossovers are marked on the phase panel by an arrow from the reference
/// line to the curve, labelled with the phase margin; phase crossovers on the magnitude panel by
/// an arrow from the curve to 0 dB, labelled with the gain margin. Dashed vertical lines at the
/// crossover frequencies run through both panels. Labels are placed closest-to-instability
/// first (smallest |PM|, smallest |GM in dB|): that one always, the others only where they
/// overlap no other label (their arrows are always drawn).
struct BodePlot {
  std::vector<double> omega_rad_s;   ///< > 0, increasing
  std::vector<double> magnitude_db;  ///< 20 log10 |L(jw)|
  std::vector<double> phase_deg;     ///< unwrapped phase of L(jw)
  std::vector<BodeGainCrossover> gain_crossovers;
  std::vector<BodePhaseCrossover> phase_crossovers;
  std::vector<BodeCurve> extra_curves;          ///< drawn on the same axes (see BodeCurve)
  std::string title;                            ///< empty: no title
  std::string curve_label;                      ///< key entry of the curve; empty: no key entry
  std::optional<AxisRange> omega_range_rad_s;   ///< default: the data's decades
  std::optional<AxisRange> magnitude_range_db;  ///< default: the data and 0 dB, out to ticks
  std::optional<AxisRange> phase_range_deg;     ///< default: the data +- 4 %, ticks at 45 deg
                                                ///< (90, 180, ... for wide ranges)

  bool IsValid(std::string* why) const;
};

// --- Nyquist and Nichols --------------------------------------------------------------------

/// L(jw) in the complex plane for w > 0 (solid, arrows in the direction of increasing w) and its
/// mirror image for w < 0 (dashed), with the critical point -1 (red +) and, optionally, the
/// unit circle (|L| = 1, dotted). Axes are equally scaled. The default view holds the whole
/// curve (its finite points, the mirror image included), -1, the unit circle and every crossing
/// of the real axis, 12 % around. When the curve is more than 4 times larger than that critical
/// region (-1, the unit circle, the crossings), an inset in the corner of the plot the curve
/// leaves most free shows the critical region (its place in the main view is a dashed box), so
/// that the neighbourhood of -1 stays readable. The closing arcs at infinity of loops with
/// integrators are not drawn; with given limits there is no inset.
struct NyquistPlot {
  std::vector<double> omega_rad_s;             ///< > 0, increasing
  std::vector<std::complex<double>> response;  ///< L(jw) at omega_rad_s
  bool mirror = true;                          ///< draw L(-jw) = conj L(jw)
  bool unit_circle = true;
  std::string title;
  /// Default: as described above. One alone: the other axis is fitted around the default view's
  /// centre on it, as wide as the plotting area's aspect ratio allows at equal scales.
  std::optional<AxisRange> real_range;
  std::optional<AxisRange> imag_range;

  bool IsValid(std::string* why) const;
};

/// The usual Nichols-chart set of closed-loop magnitudes M = |L / (1 + L)| in dB
/// (6, 3, 1, 0.5, 0, -1, -3, -6, -12); pass it as NicholsPlot::m_circles_db.
std::vector<double> DefaultMCirclesDb();

/// Magnitude (dB) against phase (deg) of L(jw), with the critical points (-180 + 360 k deg,
/// 0 dB) and the closed-loop M contours where the curve is: each period of 360 deg around a
/// critical point that the curve passes through gets the contours inside the curve's bounding
/// box there (15 deg or 3 % of the phase range around, 3 dB or 5 % of the magnitude range), and
/// its critical point when that lies inside the box. A curve near more than 16 critical points
/// (a long delay) gets neither, and a note says so. Each contour is labelled with its M in dB
/// where the label overlaps neither the curve nor another label. With L = r exp(j phi),
/// |L / (1 + L)| = M is
///   r^2 (1 - M^2) - 2 M^2 r cos(phi) - M^2 = 0,
/// solved for r > 0 at each phase: one curve across the whole chart for M < 1 (0 dB is
/// r = -1 / (2 cos phi)), a closed oval around each critical point for M > 1.
struct NicholsPlot {
  std::vector<double> omega_rad_s;   ///< > 0, increasing (used for the direction arrows)
  std::vector<double> phase_deg;     ///< unwrapped phase of L(jw)
  std::vector<double> magnitude_db;  ///< 20 log10 |L(jw)|
  std::vector<double> m_circles_db;  ///< closed-loop magnitudes M (dB) to draw, finite
  std::string title;
  std::optional<AxisRange> phase_range_deg;     ///< default: the data and -225..-135, to ticks
  std::optional<AxisRange> magnitude_range_db;  ///< default: the data and 0 dB, out to ticks

  bool IsValid(std::string* why) const;
};

// --- Root locus -----------------------------------------------------------------------------

/// One branch of the locus: closed-loop pole positions s (1/s) at increasing gains K.
struct RootLocusBranch {
  std::vector<std::complex<double>> s;
  std::vector<double> gain;  ///< same length as s, >= 0, non-decreasing
  /// The branch's points at K = 10^n (RootLocusResult::gain_marks), where the gain ticks go;
  /// a tick at a gain not listed here is interpolated between the points above (log K).
  std::vector<double> mark_gain;
  std::vector<std::complex<double>> mark_s;  ///< same length as mark_gain
};

/// The asymptotes of the branches that go to infinity: rays from the centroid sigma_a on the
/// real axis at the given angles (deg, counter-clockwise from the positive real axis).
struct RootLocusAsymptotes {
  double centroid_1_s = 0.0;
  std::vector<double> angles_deg;
};

/// A point where branches meet on and leave the real axis (or any multiple closed-loop pole).
struct RootLocusBreakaway {
  std::complex<double> s;
  double gain = 0.0;
};

/// A crossing of the imaginary axis at s = +-j omega_rad_s for the gain K; drawn at both
/// +j omega and -j omega, labelled "K = ..." at +j omega.
struct RootLocusAxisCrossing {
  double omega_rad_s = 0.0;  ///< >= 0
  double gain = 0.0;
};

/// The closed-loop poles at one chosen gain (filled squares; the gain is in the key).
struct ClosedLoopPoleSet {
  double gain = 0.0;
  std::vector<std::complex<double>> poles;
};

/// The root locus in the s plane ("Real axis sigma (1/s)", "Imaginary axis j omega (rad/s)"),
/// axes equally scaled unless that would widen the shorter range more than twice (tall, narrow
/// data): then each axis hugs its data (root_locus_views.hpp). Branches are coloured by branch
/// (colour-blind-safe palette, cycling after eight) and have no key entries (as MATLAB's and
/// python-control's loci). The default view frames the dominant region: with j omega crossings,
/// omega_c is the highest of the crossings whose gain is at most 3 times the lowest crossing gain
/// (at most 3 of them), and the view covers those crossings, the open-loop poles and zeros,
/// breakaway points, the asymptote centroid and the closed-loop poles within 3 omega_c, and the
/// branches up to the largest gain among those points inside that box; without
/// crossings, every such point. It is symmetric about the real axis, includes the imaginary axis,
/// has a margin of a quarter of its extent and is widened to the plotting area's aspect ratio (or,
/// past that factor of 2, a margin of a quarter of each range's own span). Every gain is written
/// "<gain_name> = <value>" in one format (4 significant digits for 1e-3 <= |K| < 1e4, else
/// m·10^n, 10^n for a power of ten). A single panel's key lists only the markers in its view.
/// Labels (crossing gains, gain ticks, ζ and ωn) are placed where they overlap no
/// marker and no other label; one that finds no such place is left out (gain ticks right on a
/// marker too), except the crossing gains inside the view, which are always labelled.
/// Without branches it is a pole-zero map (poles x, zeros o, closed-loop poles squares).
struct RootLocusPlot {
  std::vector<RootLocusBranch> branches;
  std::vector<std::complex<double>> open_loop_poles;  ///< drawn as x
  std::vector<std::complex<double>> open_loop_zeros;  ///< drawn as o
  std::optional<RootLocusAsymptotes> asymptotes;      ///< dashed rays
  std::vector<RootLocusBreakaway> breakaway_points;   ///< filled diamonds
  std::vector<RootLocusAxisCrossing> axis_crossings;  ///< filled circles, labelled with K
  std::vector<ClosedLoopPoleSet> closed_loop_poles;   ///< filled squares, K in the key
  std::vector<double> damping_ratios;  ///< constant-damping rays, each in (0, 1), labelled
  std::vector<double> natural_frequencies_rad_s;  ///< constant-omega_n arcs, each > 0, labelled
  bool gain_ticks = true;  ///< small labelled marks along the branches at K = 10^n
  /// The gain's name in labels and the key, as the model names it (enhanced text: "K_e" prints
  /// with a subscript e).
  std::string gain_name = "K";
  std::string title;
  /// Both or neither; default: as described above. Given ranges are widened about their centre
  /// to the plotting area's aspect ratio (equal scales) when that takes at most a factor of 2,
  /// else drawn exactly as given.
  std::optional<AxisRange> real_range_1_s;
  std::optional<AxisRange> imag_range_rad_s;
  /// A second locus drawn over the first for comparison (the Pade(N) branches over the
  /// exact-delay ones): every branch dashed in one colour, one key entry `comparison_label`, and
  /// then one key entry `branches_label` for the branches above (no entry per branch).
  std::vector<RootLocusBranch> comparison_branches;
  std::string comparison_label;  ///< e.g. "Padé(3)"; needed with comparison_branches
  std::string branches_label;    ///< e.g. "exact delay"; needed with comparison_branches
  /// With the default view (no ranges given): when an open-loop pole or zero, a breakaway point,
  /// a j omega crossing, a closed-loop pole, the asymptote centroid or a part of a branch up to
  /// the largest gain among those points lies outside it, the image gets a second, smaller
  /// panel right of the main one, the full view of all of them, with the main view outlined
  /// (PlanRootLocusViews in root_locus_views.hpp). False: never.
  bool overview = true;

  bool IsValid(std::string* why) const;
};

// --- Time histories -------------------------------------------------------------------------

/// One signal against time. `unit` is the unit of `value` ("deg", "rad/s", "" for none).
struct TimeSignal {
  std::string label;  ///< key entry, e.g. "Pitch attitude θ"
  std::string unit;
  std::vector<double> time_s;  ///< increasing
  std::vector<double> value;
};

/// One or more signals against time ("Time (s)"). Signals with the first unit share the left
/// axis; signals with a second unit use the right axis; a third unit is invalid.
struct TimePlot {
  std::vector<TimeSignal> signals;
  std::string title;
  std::string y_label;   ///< left axis quantity, default "Response"; the unit is appended
  std::string y2_label;  ///< right axis quantity when there is a second unit
  std::optional<AxisRange> time_range_s;
  std::optional<AxisRange> value_range;  ///< the left axis; default: the data +- 5 %

  bool IsValid(std::string* why) const;
};

/// Any figure the library draws.
using Figure = std::variant<BodePlot, NyquistPlot, NicholsPlot, RootLocusPlot, TimePlot>;

/// The IsValid of the figure held.
bool IsValid(const Figure& figure, std::string* why);

}  // namespace locus::plots
