// SparseLoop, L(s) = F(s) G(s): F a TransferFunction with an exact delay and G a SparseStateSpace,
// a loop known by its frequency response (the ResponseFunction interface of
// locus/frequency/response_function.hpp, which says what the response-based analyses can know).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "locus/core/transfer_function.hpp"
#include "locus/delay/tolerances.hpp"
#include "locus/frequency/frequency.hpp"
#include "locus/frequency/response_function.hpp"
#include "locus/sparse/sparse_state_space.hpp"
#include "locus/sparse/tolerances.hpp"

namespace locus {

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
  /// With the refinement's estimate per value (SparseResponseAccuracy::estimate; NaN with
  /// refine = false or where jwE - A is singular); the factor's own rounding is not added.
  std::vector<Complex> EvaluateWithError(const std::vector<double>& omega_rad_s,
                                         std::vector<double>* relative_error) const override;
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
  /// Over every Evaluate call of this loop so far: how many values missed the refinement's
  /// tolerance (SparseResponseAccuracy, tol::kSparseRefineTolerance) and the worst estimate and
  /// frequency; empty when none did (thread-safe).
  std::string AccuracyNote() const override;

  /// L(s) and dL/ds at a complex s with the exact delays (the dominant-pole Newton of sparse
  /// sweeps): the plant by SparseFrequencyEvaluator::ResponseAt (refined like the frequency
  /// response, tol::kSparseRefineTolerance on G), the factor from its polynomials. Throws
  /// NumericalError when sE - A is singular (s is an open-loop pole).
  struct ValueAt {
    Complex value;                ///< L(s)
    Complex derivative;           ///< dL/ds
    double relative_error = 0.0;  ///< the refinement's estimate for G(s) (SparseResponseAccuracy)
    bool converged = false;       ///< relative_error <= tol::kSparseRefineTolerance
  };
  ValueAt EvaluateAt(Complex s) const;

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
