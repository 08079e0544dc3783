// The numerical tolerances of locus::scenario and their defaults, in one place (namespace
// locus::tol; each module has its own locus/<module>/tolerances.hpp, and a constant lives in the
// lowest module that uses it). Each line says what the number compares.
#pragma once

namespace locus::tol {

// --- Inline dense state space (scenario.hpp, [model] state_space = { a = [[...]], ... }) --------
/// The model is converted to a transfer function only when, at every check frequency (below),
/// that transfer function's response agrees with C (jwI - A)^-1 B + D to this relative error
/// (of |G(jw)| plus kDenseConversionFloor times the largest |G| on the check grid); otherwise
/// the model is answered through its response function (the conversion is ill-conditioned).
inline constexpr double kDenseConversionRelTol = 1e-8;
inline constexpr double kDenseConversionFloor = 1e-10;

/// Most states of an inline (dense) state space: every frequency of the response path costs a
/// dense Hessenberg solve, O(n^2), after one O(n^3) reduction.
inline constexpr int kInlineStateSpaceMaxStates = 2000;

/// The check frequencies: this many log-spaced points per decade from a tenth of the smallest
/// nonzero |eigenvalue| of A to ten times the largest (at least 1e-3 .. 1e3 rad/s for a model
/// whose eigenvalues are all 0).
inline constexpr int kDenseConversionPointsPerDecade = 10;

}  // namespace locus::tol
