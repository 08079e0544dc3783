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

/// Frequency responses (SparseFrequencyEvaluator): the LU factors of jwE - A are recomputed at w
/// with the pivots (and the patterns of L and U) of KLU's partial pivoting at the anchor
/// frequency of w's bucket only while every multiplier of the row-scaled factorization obeys
/// |l_ij| <= 1 / this (threshold partial pivoting; KLU's own default threshold is 0.001). Else w
/// is factored afresh with partial pivoting.
inline constexpr double kRefactorPivotThreshold = 0.01;

/// The refactorized response against a fresh factorization at the same w (KLU, partial
/// pivoting, SparseResponseOptions::refactor = false): at most this relative difference on
/// well-conditioned models (tests/sparse/refactor_test.cpp; the 10,000-state benchmark chain:
/// 1.7e-10). Both are backward stable and differ by rounding amplified by the condition number,
/// so an ill-conditioned pencil differs more: the README's stiff free 10,000-state chain by up
/// to 3.6e-6 at 0.356 rad/s, where the fresh factorization's own error from the closed form is
/// 9e-9 to 4e-7 depending on the pivots (README.md, "Refactorization across frequencies").
inline constexpr double kRefactorAgreement = 1e-8;

/// Shift-and-invert eigenvalues (Spectra): convergence tolerance and iteration cap.
inline constexpr double kShiftInvertTol = 1e-12;

inline constexpr int kShiftInvertMaxIterations = 1000;

/// A shift-and-invert eigenvalue is accepted when its relative residual
/// ||A v - lambda E v|| / ((||A||_1 + |lambda| ||E||_1) ||v||) is at most this.
inline constexpr double kShiftInvertResidual = 1e-8;

}  // namespace locus::tol
