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

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "locus/frequency.hpp"
#include "locus/sparse_state_space.hpp"
#include "locus/transfer_function.hpp"

namespace locus {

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

struct SparseLoopOptions {
  SparseResponseOptions response;  ///< threads
  bool IsValid(std::string* why) const { return response.IsValid(why); }
};

/// L(s) = factor(s) * plant(s). The factor's delay and the plant's input delay add.
class SparseLoop : public ResponseFunction {
 public:
  /// Throws InputError for an improper factor, NumericalError when KLU cannot analyse the plant.
  explicit SparseLoop(SparseStateSpace plant, TransferFunction factor = TransferFunction::Gain(1.0),
                      SparseLoopOptions options = {});

  const SparseStateSpace& Plant() const { return plant_; }
  const TransferFunction& Factor() const { return factor_; }
  const SparseFrequencyEvaluator& Evaluator() const { return *evaluator_; }

  std::vector<Complex> Evaluate(const std::vector<double>& omega_rad_s) const override;
  /// From 10^-kRangeDecades times the smallest to 10^kRangeDecades times the largest nonzero
  /// natural frequency: of the factor's poles and zeros and of the plant's eigenvalues (dense
  /// eigenvalues up to tol::kSparseDenseEigenMaxStates states; above, the shift-and-invert
  /// eigenvalues nearest 0 and the largest-modulus estimate (||(E^-1 A)^30 x||/||x||)^(1/30));
  /// with a delay T the top is at least (2 kDelayTurnsShown + 1) pi / T. Then the top is raised
  /// (x10, at most 12 times) until MagnitudeBoundAbove < 1 there, else `certified` is false.
  /// Computed once (the constructor does not; the first call does, thread-safe).
  FrequencyRange DefaultRange() const override;
  /// For E = I: |D| + ||C||_2 ||B||_2 / (w - rho), rho = sqrt(||A||_1 ||A||_inf) >= spectral
  /// norm (Neumann series; w > rho), times the factor's bound
  /// |k| w^(m-n) prod(1 + |z|/w) / prod(1 - |p|/w) for w > 2 max|root| (both non-increasing in w).
  /// A model with a descriptor uses its PoleFacts::magnitude_bound when set (the mass chain's
  /// modal bound), else +inf.
  double MagnitudeBoundAbove(double omega_rad_s) const override;
  double HighFrequencyGain() const override;
  double Delay() const override { return factor_.Delay() + plant_.Delay(); }
  /// The factor's poles (exact count) combined with the plant's PoleFacts; when the plant's are
  /// unknown and it has at most tol::kSparseDenseEigenMaxStates states, its dense (generalised)
  /// eigenvalues decide.
  PoleFacts OpenLoopPoles() const override;
  std::string Description() const override;
  /// The factor's poles and zeros (exact), with the plant's: PoleFacts::poles_in_band when set
  /// (the mass chain's closed form), else up to tol::kSparseDenseEigenMaxStates states the dense
  /// (generalised) eigenvalues and the zeros (finite generalised eigenvalues of the pencil
  /// ([A B; C D], [E 0; 0 0])); above, not certified (shift-and-invert over the band is not
  /// done). Computed once per loop (thread-safe).
  ResonanceSet Resonances(double lo_rad_s, double hi_rad_s) const override;

  /// The unity negative-feedback closed loop as a sparse model: the plant in series with the
  /// factor, a delay replaced by its [N/N] Pade approximant (N = pade_order >= 1).
  SparseStateSpace ClosedLoop(int pade_order) const;

 private:
  SparseStateSpace plant_;
  TransferFunction factor_;
  SparseLoopOptions options_;
  std::shared_ptr<const SparseFrequencyEvaluator> evaluator_;
  struct Cache;
  std::shared_ptr<Cache> cache_;
};

/// Closed-loop poles of the unity negative-feedback loop around `loop` nearest `sigma`, by
/// shift-and-invert on the closed-loop pencil (SparseLoop::ClosedLoop). A delay is replaced by
/// its [N/N] Pade approximant with the smallest N >= 2 whose accurate band covers 2 |sigma|
/// (at most tol::kPadeMaxOrder); *pade_order receives N (0 without delay).
EigenvaluesNear ClosedLoopPolesNear(const SparseLoop& loop, Complex sigma,
                                    const NearestOptions& options = {}, int* pade_order = nullptr);

}  // namespace locus
