// Loops known by their frequency response only (a large sparse model, possibly in series with a
// transfer function): the interface the response-based Bode and Margins overloads use
// (frequency.hpp, margins.hpp), and SparseLoop, L(s) = F(s) G(s), F a TransferFunction with an
// exact delay and G a SparseStateSpace.
//
// What the response-based analyses can and cannot know. They never see poles and zeros, so the
// certified interval proofs of crossing_search.hpp do not apply; instead
//   * the grid is refined (bisection in ln w) until every step of arg L and of arg(1 + L) is
//     below tol::kResponseMaxPhaseStepDeg and of |L| below tol::kBodeMaxMagnitudeStepDb, except
//     on intervals where |L| <= tol::kResponseTrackMagnitude at both ends (far from -1 and from
//     |L| = 1); a feature narrower than the final grid spacing (a resonance peak that rises from
//     below that magnitude to above 1 between two grid points) can be missed, and the notes say
//     that this is the assumption;
//   * the open-loop right-half-plane pole count P comes from OpenLoopPoles(): stated by the
//     model (the mass chain: passivity) or computed from dense eigenvalues for small models;
//     unknown P leaves the Nyquist verdict undecided (the encirclement count is still given);
//   * the high-frequency tail is closed by MagnitudeBoundAbove (|L| < 1 beyond a frequency
//     makes the rest of the Nyquist curve unable to encircle -1); without a bound the verdict is
//     undecided;
//   * the low-frequency end: L(jw) ~ K0 (jw)^-q below the range (q, the net number of poles at
//     s = 0, from the slope of ln|L| there, which must be within tol::kResponseOriginSlope of an
//     integer); the indentation around s = 0 contributes -q 180 deg to the winding.
#pragma once

#include <complex>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "locus/core/transfer_function.hpp"
#include "locus/frequency/frequency.hpp"
#include "locus/frequency/tolerances.hpp"

namespace locus {

/// What is known about a model's open-loop poles without computing all of them.
struct PoleFacts {
  std::optional<int> rhp_poles;            ///< poles with Re p > 0; empty: unknown
  std::optional<bool> nonzero_axis_poles;  ///< poles on the j omega axis at w != 0
  std::string source;                      ///< where the facts come from, in words
  /// Optional: an upper bound of |G(j w')| (delay factor excluded) valid for all w' >= w, +inf
  /// where none holds. The mass chain sets its modal bound (see MassChain).
  std::function<double(double)> magnitude_bound;
  /// Optional: every pole p of G with lo <= Im p <= hi (Im p >= 0 of a pair), exactly, and in
  /// `resonance_method` how they are known and what is known of the zeros (the mass chain: its
  /// closed form; its zeros are real). Used to certify the response-based margin grid.
  std::function<std::vector<std::complex<double>>(double lo, double hi)> poles_in_band;
  std::string resonance_method;
};

/// The lightly damped poles and zeros of a loop in a band, for the margin grid (see
/// ResponseSearchGrid).
struct ResonanceSet {
  bool certified = false;  ///< every pole and zero with Im in the band is listed
  /// How they were found ("closed-form poles of the mass chain ..."), or why they could not be.
  std::string method;
  std::vector<Complex> poles;  ///< Im >= 0 of a pair, lo <= Im <= hi
  std::vector<Complex> zeros;  ///< likewise
};

class ResponseFunction {
 public:
  virtual ~ResponseFunction() = default;
  /// L(j w) at every frequency (implementations may use threads).
  virtual std::vector<Complex> Evaluate(const std::vector<double>& omega_rad_s) const = 0;
  /// L(j w) as Evaluate gives it, and in *relative_error (resized to one per frequency) each
  /// value's estimated relative error |L~ - L|/|L~|, as the response estimates it; NaN where it
  /// states none. The default calls Evaluate and states none: such a response is taken at full
  /// double accuracy, as the analyses always have. The response-based Margins use the estimates
  /// to prove that the Nyquist count cannot depend on the values' errors, or to say that it does.
  virtual std::vector<Complex> EvaluateWithError(const std::vector<double>& omega_rad_s,
                                                 std::vector<double>* relative_error) const;
  /// The default analysis range with its rule (see SparseLoop::DefaultRange).
  virtual FrequencyRange DefaultRange() const = 0;
  /// An upper bound of |L(j w')| valid for every w' >= omega_rad_s; +inf when none is known.
  virtual double MagnitudeBoundAbove(double omega_rad_s) const = 0;
  /// lim |L(j w)| as w -> inf without the delay factor (D of the loop; 0 when strictly proper).
  virtual double HighFrequencyGain() const = 0;
  virtual double Delay() const = 0;
  /// Open-loop poles: right-half-plane count and j omega axis poles at w != 0.
  virtual PoleFacts OpenLoopPoles() const = 0;
  virtual std::string Description() const = 0;
  /// The poles and zeros of L with Im in [lo, hi]; by default none are known (not certified).
  virtual ResonanceSet Resonances(double lo_rad_s, double hi_rad_s) const;
  /// Empty when every value Evaluate has returned so far met the response's own accuracy; else
  /// a sentence saying how many did not and the worst (the response-based Bode and margins add
  /// it to their notes). By default the response states no accuracy and this is empty.
  virtual std::string AccuracyNote() const { return {}; }
};

/// The base frequencies of the response-based margin search over [lo, hi] (ascending, distinct):
/// tol::kResponsePointsPerDecade log-spaced points per decade (at least 16 in all), plus, for
/// every p in `resonant` (a pole or zero, Im p in [lo, hi]) that is lightly damped,
/// |Re p| < (10^(1/kResponsePointsPerDecade) - 1) |Im p| (narrower than the log spacing), the
/// points w_d = |Im p| and w_d +- h 2^i, h = tol::kResonanceSpacing |Re p|, i = 0, 1, ... until
/// h 2^i exceeds the log spacing at w_d (inside [lo, hi]). The factor 1/|j w - p| has its
/// maximum at w_d, is sampled there, and changes by at most sqrt(1 + kResonanceSpacing^2)
/// between the two points nearest w_d: the resonance peak cannot fall between grid points.
std::vector<double> ResponseSearchGrid(double lo_rad_s, double hi_rad_s,
                                       const std::vector<Complex>& resonant = {});

}  // namespace locus
