// Stability margins of a unity negative-feedback loop with open loop L(s) = N(s)/D(s) e^(-sT):
// every gain and phase crossover, gain/phase/delay margins, and closed-loop stability.
//
// Crossovers (see lib/frequency/src/crossing_search.hpp for the proofs).
//   gain crossover:  |L(j w)| = 1, found as a root of ln|L(j w)| in ln w;
//   phase crossover: arg L(j w) = -180 deg - k 360 deg for any integer k, found on the
//                    unwrapped phase (frequency.hpp), so every crossing of every such level is
//                    seen, including those the delay alone causes.
// Grid rule: log-spaced points (tol::kSearchPointsPerDecade per decade) plus, for every pole and
// zero r, the point Im r, plus for a delay T a step of tol::kSearchDelayStepFraction * pi/T.
// Each interval is then proven free of crossings, proven monotone (one crossing per level,
// bracketed), or bisected, using bounds that hold because every per-root term and its derivative
// is monotone between those points (a magnitude term's derivative apart from its closed-form
// extremes at Im r +- |Re r|, which the bounds include where they fall inside an interval).
// Brackets are refined by Newton's method in ln w, safeguarded by bisection inside the shrinking
// bracket, to tol::kCrossoverRelTol relative in w, on the coefficient-based response (exact delay).
//
// Per gain crossover w_c (phi = unwrapped phase there):
//   phase margin   PM = phi + 180 deg wrapped to (-180, 180]
//   delay margin   DM = (PM wrapped to [0, 360) deg, in rad) / w_c   -- MATLAB allmargin's
//                  DelayMargin: the smallest extra delay tau >= 0 for which
//                  L(j w_c) e^(-j w_c tau) = -1, i.e. at which this crossover puts a closed-loop
//                  pole on the j omega axis. For a negative PM that is (360 + PM) deg / w_c: the
//                  crossover must turn almost a full circle (MATLAB reports the same; such a loop
//                  is usually already unstable, which the stability verdict says).
// Per phase crossover w_p: gain margin GM = 1/|L(j w_p)|, in dB -20 log10|L(j w_p)|.
// Headline values (MATLAB margin): the gain margin with the smallest |GM in dB|, the phase
// margin with the smallest |PM|, and the smallest delay margin; each with its frequency.
// No crossover of a kind: that margin is +inf (JSON null), and a note says so.
// A phase crossover at w = 0 is listed when L(0) is finite, nonzero and negative (the Nyquist
// curve starts on the negative real axis) and the range is the default one. When arg L only
// tends to -180 deg as w -> 0 or w -> inf (a double integrator, a relative degree of 2), MATLAB's
// margin lists a crossover at w = 0 or inf with gain margin 0 or inf; locus lists only crossings
// at finite w and says so in a note.
//
// Closed-loop stability of 1 + L (Nyquist): Z = N + P, with P the open-loop poles with Re > 0
// (poles with |Re p| <= tol::kImaginaryAxisRoot |p| are on the j omega axis and the contour is
// indented to their right), N the clockwise encirclements of -1 by L(j w), w from -inf to inf,
// counted as signed crossings of the ray (-inf, -1): every phase crossover with |L| > 1 at
// 0 < w < inf (twice: w and -w), the large arcs of the indentations around axis poles (one
// crossing per level inside the arc's phase sweep of 180 deg per pole), the crossing at w = 0
// when L(0) < -1, and the crossing at w = inf when a biproper loop has L(inf) < -1. The count
// covers all of 0 < w < inf: outside the searched interval certified tail bounds show |L| < 1 or
// no phase crossover. A biproper loop with a delay and |L(j inf)| >= 1 is a neutral system
// with infinitely many closed-loop poles near or right of the axis: unstable (|k| > 1) or not
// asymptotically stable (|k| = 1).
// Second opinion: the closed-loop poles, roots of D + N (rational loop; exact), or of the
// Pade-substituted loop for a delay (order: the smallest, >= 2, whose accurate band covers every
// gain crossover, at most tol::kStabilityPadeMaxOrder). When the two disagree both are reported
// with the reason (the Nyquist verdict, on the exact response, is the headline).
//
// Robustness: each crossover, each margin, the Nyquist count and the pole check are computed and
// reported separately; a failure in one (non-convergence, an undecidable degenerate case) is
// said in `notes` and leaves the others intact.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "locus/core/transfer_function.hpp"
#include "locus/delay/tolerances.hpp"
#include "locus/frequency/frequency.hpp"
#include "locus/frequency/tolerances.hpp"

namespace locus {

struct MarginOptions {
  /// 0: the delay is exact (default). N >= 1: replace it by the [N/N] Pade approximant first
  /// (1 <= N <= tol::kPadeMaxOrder).
  int pade_order = 0;
  /// Range of the reported crossovers; both <= 0 means DefaultFrequencyRange. The Nyquist count
  /// always covers all frequencies, whatever the range.
  double omega_min_rad_s = 0.0;
  double omega_max_rad_s = 0.0;
  /// Compute the closed-loop-pole second opinion.
  bool closed_loop_poles = true;
  bool IsValid(std::string* why) const;
};

struct GainCrossover {
  double omega_rad_s = 0.0;
  double phase_deg = 0.0;         ///< unwrapped phase of L there
  double phase_margin_deg = 0.0;  ///< (-180, 180]
  double delay_margin_s = 0.0;    ///< >= 0, see the header comment
  int direction = 0;              ///< sign of d|L|/dw there (-1 usual, 0 tangent)
  bool converged = true;          ///< the root finder met tol::kCrossoverRelTol
  /// Bound on |w - w_exact| / w_exact: the root finder's tolerance plus the rounding of N and D's
  /// coefficients and of their evaluation (a first-order bound, crossover_accuracy.hpp); +inf
  /// when nothing can be said (a tangent crossing, a response without a correct digit).
  double rel_error_bound = 0.0;
};

struct PhaseCrossover {
  double omega_rad_s = 0.0;
  double magnitude = 0.0;       ///< |L(j w)|
  double gain_margin = 0.0;     ///< 1/|L|
  double gain_margin_db = 0.0;  ///< -20 log10 |L|
  double phase_deg = 0.0;       ///< the level crossed: -180 - 360 k
  int direction = 0;            ///< sign of d(arg L)/dw there (0 tangent)
  bool converged = true;
  double rel_error_bound = 0.0;  ///< as GainCrossover::rel_error_bound, for arg L
};

struct NyquistCount {
  bool applied = false;
  int open_loop_rhp_poles = 0;                 ///< P
  std::optional<int> clockwise_encirclements;  ///< N (of -1); empty when not counted
  std::optional<int> closed_loop_rhp_poles;    ///< Z = N + P; empty when not counted
  std::optional<bool> stable;                  ///< empty when undecidable (see reason)
  std::string detail;                          ///< the terms of the count
  std::string reason;                          ///< why not applied, undecided, or not stable
};

struct ClosedLoopPoleCheck {  ///< the closed-loop-pole second opinion
  bool computed = false;
  std::string model;           ///< "rational" or "pade:N"
  std::vector<Complex> poles;  ///< roots of the closed-loop characteristic polynomial
  int rhp = 0;                 ///< Re p > tol::kClosedLoopAxisPole max(|p|, 1)
  int on_axis = 0;             ///< |Re p| <= that
  std::optional<bool> stable;
  double pade_band_rad_s = std::numeric_limits<double>::infinity();
  std::string reason;
};

struct MarginReport {
  std::string delay_model = "exact";  ///< "exact" or "pade:N"
  double delay_s = 0.0;
  FrequencyRange range;                          ///< of the reported crossovers
  std::vector<GainCrossover> gain_crossovers;    ///< ascending omega
  std::vector<PhaseCrossover> phase_crossovers;  ///< ascending omega
  /// The largest rel_error_bound of the listed crossovers, and whether it is within
  /// tol::kCrossoverRelTol times 2 (the accuracy the crossovers are stated to; when not, a
  /// note names the crossovers that miss it and their bounds).
  double crossover_rel_error_bound = 0.0;
  bool crossover_accuracy_met = true;
  /// The phase crossovers are listed up to this frequency only, below the top of the range,
  /// when a delay turns the phase more than tol::kSearchMaxDelayHalfTurns half-turns in it
  /// (the list is truncated; the headline gain margin is over the listed ones); +inf when the
  /// list covers the range.
  double phase_crossovers_listed_to_rad_s = std::numeric_limits<double>::infinity();
  /// When the list is truncated: about how many phase crossovers the range holds (the fall of
  /// the unwrapped phase across the range over 360 deg, rounded); 0 otherwise.
  double phase_crossovers_in_range = 0.0;
  double gain_margin = std::numeric_limits<double>::infinity();
  double gain_margin_db = std::numeric_limits<double>::infinity();
  double gain_margin_omega_rad_s = std::numeric_limits<double>::quiet_NaN();
  double phase_margin_deg = std::numeric_limits<double>::infinity();
  double phase_margin_omega_rad_s = std::numeric_limits<double>::quiet_NaN();
  double delay_margin_s = std::numeric_limits<double>::infinity();
  double delay_margin_omega_rad_s = std::numeric_limits<double>::quiet_NaN();
  std::optional<bool> closed_loop_stable;  ///< Nyquist, else the poles; empty if neither decides
  NyquistCount nyquist;
  ClosedLoopPoleCheck closed_loop_poles;
  /// Searched interval (wider than `range` when the Nyquist count needs it) and its cost.
  double search_lo_rad_s = 0.0;
  double search_hi_rad_s = 0.0;
  int search_nodes = 0;
  int search_intervals = 0;
  std::vector<std::string> notes;  ///< what a user must know to read the numbers
  /// Response-based analyses only: the frequency intervals [lo, hi] (rad/s, ascending, adjacent
  /// grid intervals joined) where the phase is not tracked (|L| <= tol::kResponseTrackMagnitude
  /// at both ends) and phase crossovers are not listed.
  std::vector<std::pair<double, double>> untracked_rad_s;
  /// Response-based analyses only: "certified: ..." (every lightly damped pole and zero in the
  /// searched band has grid points at and around it, see ResponseSearchGrid) or
  /// "not certified: <reason>".
  std::string grid_certification;
};

/// Margins of the unity negative-feedback loop around `loop`. Throws InputError for invalid
/// options (naming the field), NumericalError when the roots of N or D cannot be computed at
/// all. Everything else is reported in the result.
MarginReport Margins(const TransferFunction& loop, const MarginOptions& options = {});

/// Margins of the unity negative-feedback loop around a loop known by its frequency response
/// only (a sparse model: locus/frequency/response_function.hpp, which states the method, what it
/// assumes and when the stability verdict is undecided). Crossovers: sign changes of ln|L| and of
/// the unwrapped phase minus -180 - 360 k on the refined grid, each refined by Brent's method in ln
/// w to tol::kCrossoverRelTol. Stability: Z = N + P with N from the winding of 1 + L(jw) and P from
/// loop.OpenLoopPoles(). pade_order is ignored (noted): the response has the exact delay.
/// closed_loop_poles stays uncomputed (ClosedLoopPolesNear gives poles nearest a point).
MarginReport Margins(const ResponseFunction& loop, const MarginOptions& options = {});

}  // namespace locus
