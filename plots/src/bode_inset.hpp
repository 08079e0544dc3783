// The detail inset of a Bode phase panel: a magnified view around the headline gain crossover
// when the phase margin's arrow would be too short to read (private).
#pragma once

#include <optional>

#include "script.hpp"

namespace locus::plots::detail {

/// An arrow shorter than this (pixels, drawn on the phase panel) gets the detail inset: about
/// twice the length of the margin arrows' heads (style arrow 1, 0.012 of the canvas width:
/// 9.6 px at 800 px), below which the arrow is mostly head or hidden by the crossover's dot.
inline constexpr double kPmInsetMinArrowPx = 20.0;

/// Where the inset goes and what it shows.
struct PhaseInset {
  double w_lo = 0, w_hi = 0;  ///< its frequency range (a linear axis), rad/s
  double y_lo = 0, y_hi = 0;  ///< its phase range, deg
  /// Its axes box, pixels from the lower left corner of the phase panel's plotting area, and
  /// the white ground around it that holds its tick labels.
  double x0_px = 0, y0_px = 0, w_px = 0, h_px = 0;
  double ground_x0_px = 0, ground_x1_px = 0, ground_y0_px = 0, ground_y1_px = 0;
};

/// The inset for the headline gain crossover `gc` of `p` on a phase panel showing
/// [w0, w1] (log) x [f0, f1] in `area` of `canvas`; none when `gc` is outside [w0, w1], its
/// arrow is not drawn (PM = 0) or is at least kPmInsetMinArrowPx long, or the phase range was
/// given (p.phase_range_deg). The view is the arrow, 60 % of |PM| above and below it, over the
/// frequencies where the curve (its slope at the crossover) crosses that band, 1.5 times as
/// wide; the corner is the one of the panel's four that hides the fewest curve samples and
/// neither the arrow nor the crossover's place.
std::optional<PhaseInset> ChoosePhaseInset(const BodePlot& p, const BodeGainCrossover& gc,
                                           const Layout& area, const Canvas& canvas, double w0,
                                           double w1, double f0, double f1);

/// Draws the inset (after the phase panel's plot command, inside the multiplot): its white
/// ground, the phase curve with the crossover's exact point, the reference line, the arrow and
/// the crossover dot. `curve` is the datablock of the curve's detail (DetailRows), `point` the
/// one of the crossover (omega, phase).
void EmitPhaseInset(Script& s, const PhaseInset& inset, const BodeGainCrossover& gc,
                    const Layout& area, const Canvas& canvas, const std::string& curve,
                    const std::string& point);

/// The curve's samples inside the inset's frequency range and one on each side, with the
/// crossover (gc.omega_rad_s, its phase) inserted in order: rows of (omega, phase).
std::vector<std::vector<double>> DetailRows(const BodePlot& p, const PhaseInset& inset,
                                            const BodeGainCrossover& gc);

}  // namespace locus::plots::detail
