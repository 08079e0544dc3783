// Large sparse single-input single-output descriptor models with an exact input delay:
//
//   E x' = A x + B u(t - T),   y = C x + D u(t - T),   G(s) = (C (sE - A)^-1 B + D) exp(-T s)
//
// A and E are n x n Eigen::SparseMatrix<double> (E empty means the identity), B an n-vector,
// C an n-row-vector, D a number, T >= 0 s. E may be singular (a descriptor model with algebraic
// equations) as long as sE - A is regular; the frequency response then still is
// C (jwE - A)^-1 B + D.
//
// Frequency response (SparseFrequencyEvaluator): the pattern of jwE - A is the union of the
// patterns of A and E (the diagonal when E = I), fixed for every w. KLU (SuiteSparse) analyses it
// once (AMD ordering, klu_analyze, no block triangular form). The frequencies are cut into
// buckets, two per decade; at each bucket's anchor (its geometric middle) KLU factors jwE - A
// with plain partial pivoting (klu_z_factor, KLU's tol = 1 instead of its default 0.001, which
// prefers the diagonal and loses digits on a stiff chain at low frequency; row scaling), and
// every w of the bucket is refactored with the anchor's row pivots, column order and L/U
// patterns (a left-looking LU on the fixed pattern, no pivot search, no allocation) while every
// multiplier of the row-scaled factors stays within |l_ij| <= 1 / tol::kRefactorPivotThreshold;
// else w is factored afresh with partial pivoting and solved by KLU (Counts() says how often).
// The refactorization computes C (jwE - A)^-1 B in the same pass as the factor (the forward
// solve with L, and U^T z = C^T instead of the back substitution) and takes four frequencies of
// a bucket at once, one per vector lane, each lane in its own IEEE rounding. The value at w thus
// depends on w only: Response(w) equals Responses(...)[i] bit for bit for any thread count,
// order and grouping, and agrees with a fresh factorization at w to tol::kRefactorAgreement
// where the conditioning allows (tests/sparse/refactor_test.cpp). Responses sorts the
// frequencies and gives each std::thread worker a contiguous run; workers (their factors and KLU
// objects) are pooled in the evaluator and reused by later calls. Cost per frequency about the
// fill of the LU factors (O(n) for banded models such as the mass chain); memory per worker the
// anchor's KLU factor and 64 bytes per slot of L + U (four complex values). A singular jwE - A
// (w on a j omega axis pole) gives inf.
//
// Accuracy: both factorizations are backward stable, but jwE - A can be ill-conditioned (the
// README's stiff free chain at low frequency: entries k/m = 2.3e9 against jw, the rigid-body
// pivot a difference of large numbers), and then the LU alone is off by cond * u (2.5e-4 at
// 0.01 rad/s on that chain). So every frequency is refined (SparseResponseOptions::refine, on
// by default; mixed-precision iterative refinement): x = (LU)^-1 b, then the residual
// r = b - (jwE - A) x from the model's own entries in double-double (every product's exact
// error by Dekker's splitting, or by one FMA where the processor has it, the same value either
// way; two-sum accumulation), the correction with the same LU, x += d, until the estimated
// relative error of G = c^T x (the last correction of G times the contraction the steps show)
// is at most tol::kSparseRefineTolerance (1e-10), at most tol::kSparseRefineMaxSteps residuals.
// It converges while cond * u < 1 (each step multiplies the error by about cond * u); where it
// does not (no contraction by tol::kSparseRefineContraction, a correction larger than the
// value, the step cap, a residual that is not finite) the value is the last iterate and the
// frequency is reported: SparseResponseAccuracy (per frequency estimate, count, worst frequency,
// message), Response's error_estimate, Counts().unconverged. On the refactorized path the
// refinement reuses the factors, the row scaling and 1 / u_jj that the kernel leaves, solves
// x = U^-1 y from the fused forward solve's y, and runs on the kernel's four lanes (each in its
// own rounding: the value at w still depends on w only). The value returned is c^T x in
// double-double. The residual is fused with the forward solve L t = R r and with z^T t, the
// correction of G (z from the kernel), so that a frequency whose first correction is already
// within the tolerance needs no back substitution. Cost on the README chain: 1,177 residuals
// for 1,000 frequencies (one at most frequencies, two below about 0.1 rad/s), 0.107 s ->
// 0.217 s of one core (README.md, "Accuracy of sparse responses").
//
// Eigenvalues nearest a point (NearestEigenvalues): shift-and-invert Arnoldi (Spectra's
// GenEigsComplexShiftSolver) on Re[(A - sigma E)^-1 E] for a complex shift sigma, the operator
// applied through one KLU complex factorization of A - sigma E (the same symbolic/numeric
// split). Spectra recovers lambda from the real-part operator and picks the root with the
// smaller residual; since that operator has lambda and conj(lambda) as one eigenvalue, 2 count
// are computed and the count nearest sigma kept; every returned eigenvalue is checked by its
// residual
// ||A v - lambda E v|| / (||A||_1 + |lambda| ||E||_1) ||v|| <= tol::kShiftInvertResidual.
//
// Mass chain (MassChain): n masses in a line, neighbours joined by a spring k and a damper c
// in parallel; ends "fixed" (a spring and damper to a wall at each end: n + 1 springs) or
// "free" (no walls: n - 1 springs, a rigid-body mode, two poles at s = 0). With the chain's
// Laplacian L (tridiag(-1, 2, -1) for fixed ends; for free ends the same with 1 in the two
// corners):
//   M = m (I - mu L)   (mu = mass_coupling, 0 <= mu < 1/4; mu = 1/6 is the consistent mass
//                       matrix of a uniform bar, mu = 0 lumped masses),
//   K = k L,   C = c L,
//   M q'' + C q' + K q = e_1 f,   y = e_n^T q (position) or e_n^T q' (velocity), times `gain`.
// States x = [q; q'] (2n), E = [I 0; 0 M], A = [0 I; -K -C]: every matrix stays sparse (M^-1
// would be dense for mu > 0). M, K and L share the eigenvectors sin(i j pi/(n+1)) (fixed) or
// cos((i - 1/2) j pi / n) (free); with theta_j = j pi/(n+1), j = 1..n (fixed) or j pi / n,
// j = 0..n-1 (free), and l_j = 4 sin^2(theta_j/2):
//   undamped natural frequencies  w_j = sqrt(k l_j / (m (1 - mu l_j))),
//   poles                         m (1 - mu l_j) s^2 + c l_j s + k l_j = 0.
// Poles: none in the open right half-plane (M > 0, K >= 0, C >= 0: a passive system); on the
// j omega axis the rigid-body pair at 0 (free ends) and, for c = 0, every flexible mode.
// Magnitude bound (PoleFacts::magnitude_bound): in modal form G = sum_j g phi_j(1) phi_j(n) /
// (m_j s^2 + c_j s + k_j) with orthonormal phi_j and m_j = m (1 - mu l_j) >= m (1 - 4 mu);
// |k_j - m_j w^2 + j c_j w| >= m_j (w^2 - w_max^2) and sum |phi_j(1) phi_j(n)| <= 1 give
// |G(jw)| <= |g| w^r / (m (1 - 4 mu) (w^2 - w_max^2)) for w > w_max (r = 1 for velocity output,
// 0 for position), decreasing in w; w_max is the largest undamped natural frequency.
// Poles in a band (PoleFacts::poles_in_band): the roots of m_j s^2 + c_j s + k_j above. Zeros:
// M s^2 + C s + K is tridiagonal with off-diagonal m mu s^2 - c s - k, so the end-to-end
// transfer function has the numerator (m mu s^2 - c s - k)^(n-1) (times s for velocity output),
// whose roots are real (discriminant c^2 + 4 m mu k >= 0): no lightly damped zeros.
#pragma once

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <complex>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "locus/core/transfer_function.hpp"
#include "locus/frequency/response_function.hpp"
#include "locus/model/state_space.hpp"
#include "locus/sparse/tolerances.hpp"

namespace locus {

using SparseMatrixD = Eigen::SparseMatrix<double>;

class SparseStateSpace {
 public:
  SparseStateSpace();  ///< zero static gain
  /// e may be empty (0 x 0): the identity. Throws InputError for mismatched dimensions (naming
  /// them), non-finite entries, a negative or non-finite delay.
  SparseStateSpace(SparseMatrixD a, SparseMatrixD e, Eigen::VectorXd b, Eigen::RowVectorXd c,
                   double d, double delay_s = 0.0);
  static SparseStateSpace FromDense(const StateSpace& g);
  static SparseStateSpace FromTransferFunction(const TransferFunction& g);

  const SparseMatrixD& A() const { return a_; }
  /// Empty when E is the identity.
  const SparseMatrixD& E() const { return e_; }
  bool HasDescriptor() const { return e_.rows() > 0; }
  const Eigen::VectorXd& B() const { return b_; }
  const Eigen::RowVectorXd& C() const { return c_; }
  double D() const { return d_; }
  double Delay() const { return delay_s_; }
  int States() const { return static_cast<int>(a_.rows()); }
  SparseStateSpace WithDelay(double delay_s) const;
  SparseStateSpace WithPoleFacts(PoleFacts facts) const;
  const PoleFacts& Facts() const { return facts_; }

  /// The dense model, E^-1 applied to A and B (LU); InputError above
  /// tol::kSparseToDenseMaxStates or for a singular E.
  StateSpace ToDense() const;
  /// ToDense().ToTransferFunction() (small models only).
  TransferFunction ToTransferFunction() const;
  /// G(j w) by one sparse LU (SparseFrequencyEvaluator for many frequencies).
  Complex FrequencyResponse(double omega_rad_s) const;

 private:
  SparseMatrixD a_, e_;
  Eigen::VectorXd b_;
  Eigen::RowVectorXd c_;
  double d_ = 0.0;
  double delay_s_ = 0.0;
  PoleFacts facts_;
};

struct SparseResponseOptions {
  /// Worker threads; <= 0 means std::thread::hardware_concurrency() (at least 1). Never more
  /// than the number of frequencies.
  int threads = 0;
  /// false: a fresh KLU factorization (partial pivoting) and KLU's solve at every frequency,
  /// the method before refactorization (for comparisons: tests, sparse_bench).
  bool refactor = true;
  /// Iterative refinement with double-double residuals (the header comment) at every
  /// frequency, on either path; false gives the unrefined values of the LU (for comparisons:
  /// tests, sparse_bench), with no accuracy estimate.
  bool refine = true;
  bool IsValid(std::string* why) const;
};

/// How accurate the responses of one Responses call are (the header comment, "Accuracy").
struct SparseResponseAccuracy {
  /// Per frequency, in the order given: the estimated relative error of the value (the last
  /// correction of the refinement relative to the value, which it overestimates by about the
  /// contraction ratio); NaN where nothing was refined (refine = false, w not finite, jwE - A
  /// singular at w: the value is inf).
  std::vector<double> estimate;
  /// Frequencies whose refinement did not reach tol::kSparseRefineTolerance (a correction that
  /// did not shrink by tol::kSparseRefineContraction, tol::kSparseRefineMaxSteps reached, or a
  /// residual that was not finite): their value is the last iterate, `estimate` says how good.
  long unconverged = 0;
  double worst_estimate = 0.0;  ///< the largest estimate (0 when none)
  double worst_omega_rad_s = std::numeric_limits<double>::quiet_NaN();  ///< where
  /// Empty when every refined frequency converged; else how many did not and the worst one.
  std::string message;
  bool Accurate() const { return unconverged == 0; }
};

/// G(j w) of a sparse model at many frequencies (see the header comment). Thread-safe: every
/// call uses its own numeric objects.
class SparseFrequencyEvaluator {
 public:
  /// Throws NumericalError when KLU's analysis fails (out of memory, invalid pattern).
  explicit SparseFrequencyEvaluator(const SparseStateSpace& g);
  ~SparseFrequencyEvaluator();
  SparseFrequencyEvaluator(const SparseFrequencyEvaluator&) = delete;
  SparseFrequencyEvaluator& operator=(const SparseFrequencyEvaluator&) = delete;

  /// *error_estimate (when given): as SparseResponseAccuracy::estimate.
  Complex Response(double omega_rad_s, double* error_estimate = nullptr) const;
  /// G(s) with the plant's delay at a complex s (off the axis: the dominant-pole Newton of
  /// sparse sweeps), and in *derivative dG/ds: KLU's factorization of sE - A with the analysis
  /// of the frequency response, the solve x = (sE - A)^-1 B and the derivative's
  /// y = (sE - A)^-1 E x both refined by double-double residuals (as Response); *error_estimate
  /// (when given) is the refinement's estimate for G. Throws NumericalError when sE - A is
  /// singular (s is a pole).
  Complex ResponseAt(Complex s, Complex* derivative, double* error_estimate = nullptr) const;
  /// *accuracy (when given) receives the accuracy of these values.
  std::vector<Complex> Responses(const std::vector<double>& omega_rad_s,
                                 const SparseResponseOptions& options = {},
                                 SparseResponseAccuracy* accuracy = nullptr) const;
  /// Nonzeros of the factor L + U of the last factorization (a measure of the fill), 0 before.
  long FactorNonzeros() const;
  /// Factorizations made by this evaluator so far, over all calls: `fresh` KLU factorizations
  /// with partial pivoting (one per anchor a worker takes up, and one per fallback),
  /// `refactored` frequencies computed with their anchor's pivots, `fallbacks` frequencies
  /// where those pivots failed tol::kRefactorPivotThreshold and that were factored afresh;
  /// `refined` frequencies iteratively refined, `refinement_steps` their residuals in all,
  /// `unconverged` those whose refinement did not reach tol::kSparseRefineTolerance (see
  /// SparseResponseAccuracy).
  struct FactorCounts {
    long fresh = 0, refactored = 0, fallbacks = 0;
    long refined = 0, refinement_steps = 0, unconverged = 0;
  };
  FactorCounts Counts() const;
  /// Floating-point operations per frequency of the last refactorization with its fused solves
  /// (the kernel's count; sparse_refactor.cpp), 0 before the first; with FactorNonzeros() the
  /// cost per nonzero.
  long FactorFlops() const;
  const SparseStateSpace& Model() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/// Eigenvalues of the pencil (A, E) nearest `sigma` (complex), closest first.
struct EigenvaluesNear {
  std::vector<Complex> values;    ///< the `count` nearest sigma, closest first
  std::vector<double> residuals;  ///< per value, as in the header comment
  int iterations = 0;
  bool converged = false;
  std::string message;
};
struct NearestOptions {
  int count = 6;  ///< eigenvalues wanted (>= 1, 2 count + 3 <= n)
  /// Krylov dimension; <= 0 means max(2 count + 1, 20), capped at n.
  int krylov_dimension = 0;
  double tolerance = 0.0;  ///< <= 0: tol::kShiftInvertTol
  bool IsValid(std::string* why) const;
};
/// Throws InputError for invalid options or a model too small (n < 2 count + 3: use the dense
/// eigenvalues), NumericalError when A - sigma E cannot be factored (sigma is an eigenvalue:
/// move it).
EigenvaluesNear NearestEigenvalues(const SparseStateSpace& g, Complex sigma,
                                   const NearestOptions& options = {});

struct MassChainOptions {
  int masses = 10;               ///< n >= 1 (2n states)
  double mass_kg = 1.0;          ///< m > 0
  double stiffness_n_m = 1.0;    ///< k > 0
  double damping_n_s_m = 0.01;   ///< c >= 0
  double mass_coupling = 0.0;    ///< mu in [0, 1/4)
  bool free_ends = false;        ///< true: no walls, a rigid-body mode (poles at 0)
  bool velocity_output = false;  ///< sense the last mass's velocity instead of its position
  double gain = 1.0;             ///< output scale (nonzero)
  bool IsValid(std::string* why) const;
};
/// The chain of the header comment, with its PoleFacts. InputError for invalid options.
SparseStateSpace MassChain(const MassChainOptions& options);
/// Its undamped natural frequencies w_j in rad/s, ascending (closed form of the header).
std::vector<double> MassChainNaturalFrequencies(const MassChainOptions& options);

/// u -> first -> second -> y (block lower-triangular realisation); delays add; E blocks kept.
SparseStateSpace Series(const SparseStateSpace& first, const SparseStateSpace& second);
SparseStateSpace Series(const SparseStateSpace& first, const TransferFunction& second);
SparseStateSpace Series(const TransferFunction& first, const SparseStateSpace& second);
/// g / (1 - sign g h); both delay-free (InputError otherwise, as for StateSpace).
SparseStateSpace Feedback(const SparseStateSpace& g, const SparseStateSpace& h, int sign = -1);
SparseStateSpace Feedback(const SparseStateSpace& g,
                          const TransferFunction& h = TransferFunction::Gain(1.0), int sign = -1);

}  // namespace locus
