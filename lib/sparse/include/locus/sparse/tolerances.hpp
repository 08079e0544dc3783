// The numerical tolerances of locus::sparse and their defaults, in one place (namespace locus::tol;
// each module has its own locus/<module>/tolerances.hpp, and a constant lives in the lowest
// module that uses it). Options structs take their defaults from here; a value <= 0 passed in an
// Options field means "use the default below" (SLICOT's convention). Each line says what the
// number compares.
#pragma once

namespace locus::tol {

// --- State-space models (state_space.hpp, sparse_state_space.hpp) -------------------------------
/// Matrix Market files (ParseMatrixMarket): the largest number of rows or columns accepted, the
/// state count of the largest mass chain (2 x 5e7 masses). Eigen stores one index per column, so
/// the size line alone costs 4 bytes per column before any entry is read.
inline constexpr long kMatrixMarketMaxDimension = 100'000'000;

/// SparseStateSpace::ToDense is refused above this many states (n^2 doubles).
inline constexpr int kSparseToDenseMaxStates = 4000;

/// Response functions of sparse models: the open-loop right-half-plane pole count is computed
/// from the dense eigenvalues up to this many states (O(n^3)); above, it must be stated by the
/// model (the mass-chain generator does, from passivity) or the Nyquist verdict is undecided.
inline constexpr int kSparseDenseEigenMaxStates = 1200;

/// An eigenvalue with |Re| <= this * max(|lambda|, 1) is on the j omega axis (dense count).
inline constexpr double kSparseAxisEigenvalue = 1e-9;

/// Dense spectrum of a small plant (the right-half-plane count and the natural frequencies of
/// the default range): a computed eigenvalue is zero when |lambda| <= this * kappa * eps *
/// (||A||_1 + |lambda| ||E||_1), its first-order error bound times this safety factor (kappa =
/// ||x|| ||y|| / |y^H E x|, from its right and left eigenvectors x, y by inverse iteration with
/// KLU). A rigid-body pair (a 2 x 2 Jordan block at 0) is computed as +-d with d about
/// sqrt(eps) ||A||: the 60-mass free chain of tests/cli/sparse_sweep.sh as +-1.44e-6 rad/s
/// with E = M (kappa 2.1e7, bound 0.038) and as +-2.65e-6 with E = I (kappa 2.0e5, bound
/// 0.021); before this test the + one was counted as an unstable pole (Nyquist "NOT STABLE").
/// A rotated triple integrator: three at 1.8e-6, kappa up to 2.1e11, bound 0.65
/// (tests/sparse/spectrum_test.cpp). A well-conditioned eigenvalue (kappa near 1) is zero only
/// below about 1e3 eps ||A|| (-1e-9 beside -1e3: bound 3.0e-10, kept).
inline constexpr double kSparseZeroEigenvalue = 1e3;

/// Only eigenvalues with |lambda| <= this * max |lambda| get the test above (the others are
/// far from any rounding of 0: a Jordan block of size k at 0 spreads to about
/// (eps)^(1/k) ||A||, and this covers k <= 3).
inline constexpr double kSparseZeroCandidate = 1e-4;

/// Natural frequencies of a plant above kSparseDenseEigenMaxStates states (SparseSpectrum: the
/// six eigenvalues nearest 0 by shift-and-invert, and the largest modulus by power iteration,
/// which set the default frequency range): an eigenvalue with |lambda| <= this * max |lambda| is
/// taken as a zero one (a rigid-body mode) and gives no frequency. Without the eigenvectors that
/// kSparseZeroEigenvalue's test needs, the cut is fixed: about two decades above the spread
/// sqrt(eps) ||A|| of a 2 x 2 Jordan block at 0, below which no mode of a model scaled within
/// double precision is resolved anyway.
inline constexpr double kSparseNearZeroFrequency = 1e-6;

/// Frequency responses (SparseFrequencyEvaluator): the LU factors of jwE - A are recomputed at w
/// with the pivots (and the patterns of L and U) of KLU's partial pivoting at the anchor
/// frequency of w's bucket only while every multiplier of the row-scaled factorization obeys
/// |l_ij| <= 1 / this (threshold partial pivoting; KLU's own default threshold is 0.001). Else w
/// is factored afresh with partial pivoting.
inline constexpr double kRefactorPivotThreshold = 0.01;

/// The refactorized response against a fresh factorization at the same w (KLU, partial
/// pivoting, SparseResponseOptions::refactor = false), both unrefined (refine = false): at
/// most this relative difference on well-conditioned models (tests/sparse/refactor_test.cpp;
/// the 10,000-state benchmark chain: 1.7e-10). Both are backward stable and differ by rounding
/// amplified by the condition number, so an ill-conditioned pencil differs more: the README's
/// stiff free 10,000-state chain by up to 3.6e-6 at 0.356 rad/s. Refined (the default), both
/// are within kSparseRefineTolerance of the exact response wherever refinement converges.
inline constexpr double kRefactorAgreement = 1e-8;

/// Iterative refinement of every sparse frequency response (SparseFrequencyEvaluator, the
/// refactorized and the fresh path; sparse_state_space.hpp, "Accuracy"): the LU stays in double,
/// the residual b - (jwE - A) x is computed in double-double from the model's own entries, and
/// x is corrected with the same LU until the estimated relative error of G = c^T x is at most
/// this. The estimate is the last correction of G times the contraction rho = cond * u that the
/// steps show (at the first step the larger of the relative corrections of G and of x). Why
/// 1e-10: ten digits, what a control engineer reads off a Bode table, and what one step gives at
/// most frequencies (rho^2 <= 1e-10 for rho <= 1e-5). Measured on the README's stiff free
/// 10,000-state chain (sparse_bench, 1,000 frequencies 0.01 .. 1000 rad/s, error from the
/// chain's recurrence closed form in long double): before, the refactorized path was off by
/// 2.5e-4 at 0.01 rad/s, 7.4e-8 at 0.1 and 9.5e-7 at 0.356 (the fresh factorization 2.5e-4,
/// 7.4e-8, 2.1e-8), 1.8e-3 at worst; refined, 1.6e-11, 5.5e-15 and 9.0e-13 (fresh: 1.6e-11,
/// 5.5e-15, 4.7e-16), 9.7e-11 at worst (0.0188 rad/s, where the estimate said 9.7e-11), in
/// 1,177 residuals for the 1,000 frequencies.
inline constexpr double kSparseRefineTolerance = 1e-10;

/// At most this many residuals per frequency: the estimate after k of them is about
/// rho^(k+1), so rho up to about 0.05 converges within the cap (7 residuals); the README chain
/// at 0.01 rad/s (rho = 2.5e-4) takes 2.
inline constexpr int kSparseRefineMaxSteps = 8;

/// Refinement stops, not converged, when a correction is above this fraction of the one
/// before (the contraction of Demmel et al., "Error bounds from extra-precise iterative
/// refinement", 2006: rho = cond * u is then not small against 1 and further steps are noise),
/// or when a correction is larger than the value itself. The README chain at 1e-4 rad/s
/// (unrefined 100 times off) is reported so (tests/sparse/refine_test.cpp).
inline constexpr double kSparseRefineContraction = 0.5;

/// Shift-and-invert eigenvalues (Spectra): convergence tolerance and iteration cap.
inline constexpr double kShiftInvertTol = 1e-12;

inline constexpr int kShiftInvertMaxIterations = 1000;

/// A shift-and-invert eigenvalue is accepted when its relative residual
/// ||A v - lambda E v|| / ((||A||_1 + |lambda| ||E||_1) ||v||) is at most this.
inline constexpr double kShiftInvertResidual = 1e-8;

}  // namespace locus::tol
