// Certified search for every gain crossover (ln|L(jw)| = 0) and every phase crossover
// (unwrapped arg L(jw) = -pi + 2 pi k, any integer k) of a loop in a frequency interval.
//
// Grid. Log-spaced points (tol::kSearchPointsPerDecade per decade), every breakpoint of the
// per-root terms (loop_factors.hpp: Im r), and for a delay T a linear step of
// tol::kSearchDelayStepFraction * pi / T. The interval is cut at every j omega axis root.
//
// Each grid interval [a, b] is then examined with bounds that follow from monotonicity: every
// term ln|jw - r|, theta(w; r) and the derivative of theta is monotone between breakpoints, and
// the derivative of ln|jw - r| too except for its extremes +-1/(2|Re r|) at Im r +- |Re r|, which
// join the endpoint values where they lie inside [a, b], so
//   f(w) in [f(a) - down, f(a) + up],   f'(w) in [sum of per-term minima, sum of maxima],
// with up/down the sums of the per-term increases/decreases over [a, b] (delay included). A
// node's values f(a) are the coefficient-based response, its phase branch from the per-root sum;
// when the roots are accurate enough that the per-root sums are within tol::kRootSumTrust
// (LoopFactors::root_sum_error), the per-root sums themselves.
//   * no level inside the value bound  -> no crossing (proof);
//   * derivative bound excludes 0      -> f monotone: one crossing per level strictly between
//                                         f(a) and f(b), each bracketed by [a, b] (proof);
//   * otherwise the interval is bisected at sqrt(a b).
// An interval narrower than tol::kSearchMinRelWidth that is still undecided gives one crossing
// per sign change (refined) or a tangent crossing when f comes within tol::kTangentCrossing of
// the level. Brackets are refined in t = ln w by Halley's method safeguarded by bisection (the
// bracket shrinks at every step; the first and second derivatives come from the per-root terms,
// the values from the coefficient-based response, FrequencyEvaluator::LogMagnitude / PhaseRad;
// Newton's step where Halley's correction of it exceeds half of it), started at the root of the
// cubic Hermite interpolant of the bracket's end values and slopes, until the Newton step is
// below tol::kCrossoverRelTol; a Newton step below it ends the iteration even when it would land
// on a bracket end (the end is then the crossing to rounding). The iteration also ends one
// evaluation early, at the new point itself, once fast convergence is seen (the step shrank at
// least tenfold) and predicts a next step below a thousandth of the tolerance (step r^3 after two
// Halley steps, step r^2 otherwise, r the ratio of the last two steps), provided the third-order
// term of the values there (the step cubed over 6 times the change of the second derivatives
// per unit t over the last two points) is below 1e-17. The crossing's ln|L| and phase are the
// last point's carried to the crossing by their first and second derivatives (the crossing is
// within a step below the tolerance of that point, or the early stop's step away).
// Each point needs only what the refinement uses there (ln|L| for a gain crossing, the phase for
// a phase crossing or for a gain crossing's phase margin; log_response.hpp). The per-term
// logarithms and arctangents at a node are computed four or two at a time (vector_math.hpp,
// within 4 ulp); the bounds carry tol::kEnvelopeSlack against such rounding.
//
// Near a j omega axis pole (zero) |L| -> inf (0): the gain search stops at b (1 -+ eta) once the
// bound f(b(1 - eta)) - down(others) > 0 (< 0 for a zero) proves there is no crossing closer to
// b; eta starts at 1e-6 and shrinks by 100 (at most 5 times). The phase search runs up to the
// one-sided limits at b.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "locus/core/tolerances.hpp"
#include "locus/frequency/frequency.hpp"
#include "locus/frequency/tolerances.hpp"
#include "loop_factors.hpp"

namespace locus::detail {

struct Crossing {
  double omega_rad_s = 0.0;
  double level = 0.0;          ///< 0 (ln|L|) or -pi + 2 pi k (phase, radians)
  int direction = 0;           ///< +1: f increases through the level, -1 decreases, 0 tangent
  bool converged = true;       ///< the refinement met tol::kCrossoverRelTol
  double log_magnitude = 0.0;  ///< ln|L| there
  double phase_rad = 0.0;      ///< unwrapped phase there
};

struct SearchRequest {
  double lo_rad_s = 0.0;
  double hi_rad_s = 0.0;
  bool gain = true;
  bool phase = true;
  /// Gain crossings are searched inside [gain_lo, gain_hi] only.
  double gain_lo_rad_s = 0.0;
  double gain_hi_rad_s = 0.0;
  /// Phase crossings are searched everywhere inside [phase_lo, phase_hi]; outside it only where
  /// |L| >= 1 is possible (what the Nyquist count needs).
  double phase_lo_rad_s = 0.0;
  double phase_hi_rad_s = 0.0;
};

struct SearchResult {
  std::vector<Crossing> gain;   ///< ascending omega
  std::vector<Crossing> phase;  ///< ascending omega
  /// Intervals on which the function equals a level identically (|L| = 1, or phase = -180 deg
  /// mod 360): no crossing can be named there.
  std::vector<std::pair<double, double>> gain_on_level;
  std::vector<std::pair<double, double>> phase_on_level;
  int nodes = 0;
  int intervals = 0;
  bool capped = false;  ///< tol::kSearchMaxIntervals reached: the lists may be incomplete
  double max_phase_correction_rad = 0.0;  ///< largest |coefficient - root| phase difference seen
  std::vector<std::string> notes;
};

/// The search on g with its factors f = Factorize(g) (kept alive by the caller).
SearchResult FindCrossings(const TransferFunction& g, const LoopFactors& f,
                           const SearchRequest& request);
inline SearchResult FindCrossings(const FrequencyEvaluator& loop, const SearchRequest& request) {
  return FindCrossings(loop.Loop(), FactorsAccess::Of(loop), request);
}

}  // namespace locus::detail
