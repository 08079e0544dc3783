// Frequency response of a loop with an exact delay: magnitude, unwrapped phase, the default
// analysis range, and Bode data on an adaptive grid.
//
//   L(jw) = N(jw) / D(jw) * exp(-j w T)
//
// Values. L(jw) and ln|L(jw)| come from the coefficients (TransferFunction::FrequencyResponse
// and LogEvaluate: scaled Horner, so high orders and extreme frequencies neither overflow nor
// lose the small terms). The delay's phase -w T is exact (no Pade).
//
// Unwrapped phase. The principal argument of the coefficient-based value is put on the branch of
// a continuous root-based phase,
//   phi_roots(w) = arg k + q pi/2 + sum_zeros theta(w; z) - sum_poles theta(w; p) - w T,
// where q is the number of zeros minus poles at s = 0 and theta(w; r) is a continuous branch of
// arg(jw - r): atan2(w - Im r, -Re r) for Re r < 0, b - atan2(w - Im r, Re r) for Re r > 0
// (b = +180 deg for Im r > 0 and for a real pole, -180 deg for Im r < 0 and for a real zero).
// So the phase is continuous in w except where a root lies on the j omega axis (an undamped
// resonance: a step of +-180 deg per root), and as w -> 0+ it tends to
//   arg k + q 90 deg - 180 deg (number of real right-half-plane poles and zeros),
// with arg k = 180 deg for a negative zpk gain k: K(1 - s)/s starts at -90 deg, 1/(s - 1) at
// -180 deg, -1/(s + 1) at +180 deg, the all-pass (1 - s)/(1 + s) at 0 deg. Roots come from
// Polynomial::Roots without leading-coefficient trimming.
//
// Default range (DefaultFrequencyRange). From 10^-kRangeDecades times the smallest to
// 10^kRangeDecades times the largest nonzero natural frequency |r| of the poles and zeros
// (1 rad/s, or |k|^(1/q) for k s^q, when there is none), then widened until certified bounds
// show that no gain crossover lies outside, nor, for a rational loop, any phase crossover (tail
// bounds of ln|L| and arg L from the per-root terms: see margins.hpp). With a delay T the top is
// max(every gain crossover, (2 kDelayTurnsShown + 1) pi / T): a delay loop has infinitely many
// phase crossovers, so the range shows the first ones and says so.
//
// Bode grid. `points` log-spaced frequencies over the range, plus, for every pole or zero with
// damping |Re r|/|r| < kBodeResonanceDamping, the points |Im r| + c |Re r| for
// c in {0, +-0.25, +-0.5, +-1, +-2, +-4}, plus every gain and phase crossover (refined as in
// margins.hpp) with neighbours at +-0.5% and +-2%; then every interval whose phase step exceeds
// kBodeMaxPhaseStepDeg or magnitude step exceeds kBodeMaxMagnitudeStepDb is bisected (in
// log omega) until it does not, or kBodeMaxPoints is reached (said in notes). Points exactly on
// a j omega axis root (infinite or zero magnitude) are left out.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "locus/core/transfer_function.hpp"
#include "locus/frequency/tolerances.hpp"

namespace locus {

namespace detail {
struct LoopFactors;    // the factored loop: private to the frequency module (src/loop_factors.hpp)
struct FactorsAccess;  // its accessor, likewise
}  // namespace detail
class ResponseFunction;  // locus/frequency/response_function.hpp

/// A frequency range with the rule that chose it.
struct FrequencyRange {
  double lo_rad_s = 0.0;
  double hi_rad_s = 0.0;
  std::string rule;       ///< how lo and hi were chosen, in words with the numbers
  bool certified = true;  ///< every gain crossover (and, rational, phase crossover) inside
};

/// Evaluates one loop at many frequencies: factors it once (roots of N and D).
class FrequencyEvaluator {
 public:
  /// Throws NumericalError when the roots of N or D cannot be computed at all (non-convergence
  /// is reported by Diagnostics(), not thrown).
  explicit FrequencyEvaluator(const TransferFunction& loop);

  const TransferFunction& Loop() const { return loop_; }
  /// L(j omega), exact delay.
  Complex Response(double omega_rad_s) const;
  /// ln|L(j omega)| (finite where |L| over- or underflows a double; -inf for L = 0).
  double LogMagnitude(double omega_rad_s) const;
  double MagnitudeDb(double omega_rad_s) const;
  /// Unwrapped phase, radians / degrees (see the header comment).
  double PhaseRad(double omega_rad_s) const;
  double PhaseDeg(double omega_rad_s) const;
  /// The root-based continuous phase alone; at a j omega axis root, side -1 / +1 gives the
  /// limit from below / above.
  double RootPhaseRad(double omega_rad_s, int side = 0) const;
  /// arg L(j0+) = quarter turns * 90 deg, exactly.
  int DcPhaseQuarterTurns() const;

  /// Roots of N and D (each repeated by multiplicity), as used for the phase branch.
  std::vector<Complex> Zeros() const;
  std::vector<Complex> Poles() const;
  /// Non-convergence of the root computations, in words; empty when all is plain.
  const std::string& RootsMessage() const;

 private:
  friend struct detail::FactorsAccess;
  TransferFunction loop_;
  std::shared_ptr<const detail::LoopFactors> factors_;
};

/// The default analysis range of `loop` (see the header comment).
FrequencyRange DefaultFrequencyRange(const TransferFunction& loop);
FrequencyRange DefaultFrequencyRange(const FrequencyEvaluator& loop);

struct BodeOptions {
  /// Range; both <= 0 means the default range (DefaultFrequencyRange). Otherwise both must be
  /// finite, positive and omega_min < omega_max.
  double omega_min_rad_s = 0.0;
  double omega_max_rad_s = 0.0;
  /// Base log-spaced points; <= 0 means tol::kBodeDefaultPoints. At least 2 when given.
  int points = 0;
  /// Add resonance, crossover and step-refinement points (see the header comment).
  bool adaptive = true;
  bool IsValid(std::string* why) const;
};

struct BodeData {
  std::vector<double> omega_rad_s;   ///< ascending
  std::vector<double> magnitude_db;  ///< 20 log10 |L(j omega)|
  std::vector<double> phase_deg;     ///< unwrapped (see the header comment)
  FrequencyRange range;
  int base_points = 0;
  int added_points = 0;  ///< by the adaptive rules
  std::vector<std::string> notes;
};

/// Bode data of `loop`. Throws InputError when options are invalid (the message names the
/// option), NumericalError when the roots of N or D cannot be computed.
BodeData Bode(const TransferFunction& loop, const BodeOptions& options = {});
/// Bode data of a loop known by its response only (a sparse model: response_function.hpp). The
/// range rule is loop.DefaultRange(); the adaptive rule bisects while a phase step exceeds
/// kBodeMaxPhaseStepDeg or a magnitude step kBodeMaxMagnitudeStepDb (no resonance or crossover
/// points: there are no roots), except where |L| < tol::kResponseBodeFloor x its peak; the phase is
/// unwrapped along the grid from the branch nearest -q 90 deg at the lowest frequency (q: the net
/// poles at s = 0 from the slope of ln|L|).
BodeData Bode(const ResponseFunction& loop, const BodeOptions& options = {});

}  // namespace locus
