// The factored view of a loop that the frequency-response and margin code reasons with:
//
//   L(s) = k s^q prod_i (s - z_i) / prod_j (s - p_j) exp(-T s),    q = zeros at 0 - poles at 0
//
//   ln|L(jw)| = ln|k| + q ln w + sum_i s_i ln|jw - r_i|
//   arg L(jw) = arg k + q pi/2 + sum_i s_i theta_i(w) - w T
//
// with s_i = +1 for a zero and -1 for a pole, and theta_i a continuous branch of arg(jw - r_i):
//   Re r < 0:  atan2(w - Im r, -Re r)                 in (-pi/2, pi/2)
//   Re r > 0:  b_i - atan2(w - Im r, Re r),  b_i = pi for Im r > 0, -pi for Im r < 0;
//              for a real root b_i = -pi (zero), +pi (pole)
//   Re r = 0:  -pi/2 below Im r, +pi/2 above (a step: the root is on the j omega axis)
// The branches make the sum continuous in w except at j omega axis roots, and make
// arg L(j0+) and (for a rational loop) arg L(j inf) exact multiples of pi/2.
//
// Monotonicity (the basis of the certified crossing search). With a = Re r, b = Im r:
//   d/dw ln|jw - r| = (w - b) / (a^2 + (w - b)^2),   d/dw theta = -a / (a^2 + (w - b)^2).
// ln|jw - r| is monotone on each side of w = b, and its derivative too except for its extremes
// +-1/(2|a|) at w = b +- |a|; theta is monotone everywhere (for a != 0) and its derivative on
// each side of w = b. So between consecutive "breakpoints" {b} (those > 0) every term and every
// phase derivative is monotone, and the range of a sum over an interval is bounded by the sums
// of the per-term endpoint extremes; the crossing search adds the closed-form extreme of a
// magnitude derivative whose w = b +- |a| lies inside the interval.
#pragma once

#include <string>
#include <vector>

#include "locus/core/transfer_function.hpp"
#include "locus/frequency/frequency.hpp"
#include "locus/frequency/tolerances.hpp"

namespace locus::detail {

struct RootTerm {
  double re = 0.0;  ///< 0 exactly when the root was classified onto the j omega axis
  double im = 0.0;
  double sign = 1.0;                ///< +1 zero of L, -1 pole of L
  double branch = 0.0;              ///< pi or -pi for right-half-plane roots (see above), else 0
  bool magnitude_mirrored = false;  ///< cancelled in |L| by a mirror-image term (all-pass pair)
  double modulus = 0.0;             ///< |r|
  double phase0 = 0.0;              ///< theta(0), the branch value at w = 0
};

/// A j omega axis location w > 0 of the loop, with the roots there (after cancelling pairs).
struct AxisMode {
  double omega_rad_s = 0.0;
  int poles = 0;  ///< net multiplicity as a pole (poles - zeros), > 0: |L| -> inf there
  int zeros = 0;  ///< net multiplicity as a zero, > 0: |L| -> 0 there
};

struct LoopFactors {
  double gain = 0.0;          ///< k = lead(N)/lead(D)
  double log_abs_gain = 0.0;  ///< ln|k| (-inf for L = 0)
  int origin_zeros = 0;
  int origin_poles = 0;
  std::vector<RootTerm> terms;                  ///< nonzero roots, each repeated by multiplicity
  std::vector<AxisMode> axis_modes;             ///< sorted by omega
  std::vector<double> hidden_axis_modes_rad_s;  ///< axis pole/zero pairs cancelled (omega >= 0)
  double delay_s = 0.0;
  bool zero_loop = false;  ///< L = 0
  /// First-order bound on the error of the root sums ln|L(jw)| and arg L(jw) (every w) from the
  /// roots' errors: sum over terms of |dr| / |Re r|, |dr| = e |r| with e = max(backward error,
  /// eps) / eps times the root's forward_error_estimate (e^(1/m) for an m-fold root, whose copies
  /// each move by that much), plus any imaginary part snapped to 0. Infinite with a j omega axis
  /// root or a root computation that did not converge.
  double root_sum_error = 0.0;
  int num_degree = 0;
  int den_degree = 0;
  int rhp_poles = 0;   ///< open-loop poles with Re p > 0 (after axis classification)
  int axis_poles = 0;  ///< open-loop poles on the j omega axis, origin included
  bool roots_converged = true;
  std::string roots_message;

  int OriginOrder() const { return origin_zeros - origin_poles; }
  int RelativeDegree() const { return den_degree - num_degree; }
  bool IsStatic() const { return terms.empty() && OriginOrder() == 0 && delay_s == 0.0; }
  /// arg L(j0+) = DcQuarterTurns() * pi/2 exactly (computed once, by Factorize).
  int DcQuarterTurns() const { return dc_quarter_turns; }
  /// The rational part's arg as w -> inf is HfQuarterTurns() * pi/2 exactly (likewise).
  int HfQuarterTurns() const { return hf_quarter_turns; }
  int dc_quarter_turns = 0;  ///< set by Factorize: see DcQuarterTurns
  int hf_quarter_turns = 0;  ///< set by Factorize: see HfQuarterTurns
  /// ln|k prod(-z)/prod(-p)| over the nonzero roots: ln|L(jw)| ~ this + q ln w as w -> 0
  /// (computed once, by Factorize).
  double LogReducedDcGain() const { return log_reduced_dc_gain; }
  double log_reduced_dc_gain = 0.0;  ///< set by Factorize: see LogReducedDcGain
  /// Nonzero natural frequencies |r|, sorted ascending (with repeats).
  std::vector<double> NaturalFrequencies() const;
  /// Breakpoints (see the header comment: the Im r) in (lo, hi), sorted, unique.
  std::vector<double> Breakpoints(double lo, double hi) const;
  /// The same into *out (its previous contents replaced).
  void Breakpoints(double lo, double hi, std::vector<double>* out) const;
};

/// InputError when the loop's order exceeds tol::kFrequencyMaxOrder (checked before the roots are
/// computed, as FrequencyEvaluator's constructor does); else the loop itself.
const TransferFunction& WithinOrderLimit(const TransferFunction& loop);

/// Roots of N and D (no leading-coefficient trimming), axis classification with
/// tol::kImaginaryAxisRoot, cancellation of coincident axis pole/zero pairs, mirror pairs.
/// Throws NumericalError when a root computation fails outright.
LoopFactors Factorize(const TransferFunction& g);

double TermLogMag(const RootTerm& t, double w);
double TermDLogMag(const RootTerm& t, double w);
/// side: at w == Im r of an axis root, -1 gives the limit from below, +1 from above.
double TermPhase(const RootTerm& t, double w, int side);
double TermDPhase(const RootTerm& t, double w);

/// The four per-term functions above for every term of f at w, into lm, ph, dlm, dph (each
/// f.terms.size() long), with the logarithms and arctangents two at a time (vector_math.hpp:
/// within a few ulp of the one-at-a-time functions).
void EvaluateTerms(const LoopFactors& f, double w, int side, double* lm, double* ph, double* dlm,
                   double* dph);

/// TermPhase(t, w, side) for every term of f into ph (f.terms.size() long), the arctangents four
/// or two at a time (vector_math.hpp: within a few ulp of std::atan).
void TermPhases(const LoopFactors& f, double w, int side, double* ph);

/// Root-sum ln|L(jw)| (may be +-inf at axis roots) and continuous arg L(jw).
double RootLogMagnitude(const LoopFactors& f, double w);
double RootPhase(const LoopFactors& f, double w, int side = 0);
/// FrequencyEvaluator::PhaseRad of the loop g with the factors f = Factorize(g): the coefficient-
/// based phase on the root sum's branch.
double LoopPhaseRad(const TransferFunction& g, const LoopFactors& f, double w);

/// What is certain about (0, eps]: no crossing of the kind certified, with the side. Each
/// certificate holds for every smaller eps as well.
struct LowTail {
  double gain_eps_rad_s = 0.0;
  bool gain_certified = false;
  int gain_side = 0;  ///< +1: |L| > 1 on (0, gain_eps], -1: |L| < 1
  double phase_eps_rad_s = 0.0;
  bool phase_certified = false;  ///< no phase crossover on (0, phase_eps]
  /// sign of arg L(jw) - arg L(j0+) on (0, phase_eps] when arg L(j0+) is on a level
  /// (-180 deg mod 360); 0 when the difference is identically zero (or off a level).
  int phase_side = 0;
};
/// Tries eps = eps_start, eps_start/10, ... (at most 40 steps) for each certificate separately;
/// the gain certificate is then pushed up towards the largest eps by bisection in ln eps.
LowTail AnalyseLowTail(const LoopFactors& f, double eps_start);

/// What is certain about [w, inf).
struct HighTail {
  double gain_w_rad_s = 0.0;  ///< gain side certified on [gain_w, inf)
  bool gain_certified = false;
  int gain_side = 0;
  double phase_w_rad_s = 0.0;  ///< rational loops only
  bool phase_certified = false;
  int phase_side = 0;  ///< sign of arg L - arg L(j inf) on [phase_w, inf)
};
/// Tries w = w_start, 10 w_start, ... (at most 40 steps) for each certificate separately.
HighTail AnalyseHighTail(const LoopFactors& f, double w_start);

/// The range a report covers and the tail certificates found while choosing it: the default
/// range (frequency.hpp) when lo_rad_s <= 0, else [lo_rad_s, hi_rad_s] with its tails.
struct RangeAnalysis {
  FrequencyRange range;
  LowTail low;
  HighTail high;
  double low_start_rad_s = 0.0;   ///< the eps_start `low` was found from
  double high_start_rad_s = 0.0;  ///< the w_start `high` was found from
};
RangeAnalysis AnalyseRange(const LoopFactors& f, double lo_rad_s, double hi_rad_s);

/// The factored model of a FrequencyEvaluator (the public header keeps it opaque).
struct FactorsAccess {
  static const LoopFactors& Of(const FrequencyEvaluator& ev) { return *ev.factors_; }
};

}  // namespace locus::detail
