// The numerical tolerances of locus::delay and their defaults, in one place (namespace locus::tol;
// each module has its own locus/<module>/tolerances.hpp, and a constant lives in the lowest
// module that uses it). Options structs take their defaults from here; a value <= 0 passed in an
// Options field means "use the default below" (SLICOT's convention). Each line says what the
// number compares.
#pragma once

#include "locus/core/tolerances.hpp"

namespace locus::tol {

// --- Pade approximants --------------------------------------------------------------------------
/// The accurate band of a Pade approximant: the phase error stays below this many degrees.
inline constexpr double kPadePhaseErrorDeg = 1.0;

/// Relative accuracy the Pade poles and zeros are computed to (checked, else NumericalError).
inline constexpr double kPadeRootAccuracy = 1e-10;

/// Highest Pade order whose poles and zeros meet kPadeRootAccuracy.
inline constexpr int kPadeMaxOrder = 40;

/// The edge of the accurate band is located by bisection to this relative width in omega.
inline constexpr double kPadeBandRelative = 1e-13;

// --- Newton on quasi-polynomials (quasi_polynomial.hpp) ------------------------------------------
/// Newton on F(s) = D(s) + K N(s) exp(-s T) stops when the step is below this relative to the
/// iterate (in s: relative to max(|s|, 1); in (Re s, K) at fixed Im s: each step relative to
/// |s| and to |K|) ...
inline constexpr double kQuasiPolynomialNewtonStepRel = 1e-14;

/// ... within this many steps (else it did not converge) ...
inline constexpr int kQuasiPolynomialNewtonMaxIterations = 50;

/// ... and the root is accepted when |F| <= this times (|D| + |K N e^(-sT)|). The roots of the
/// characteristic quasi-polynomial of an arbitrary loop may be multiple or ill-conditioned, and
/// their relative residual is then well above eps: this leaves room for that while a root of
/// the wrong function is still refused.
inline constexpr double kQuasiPolynomialResidual = 1e-10;

// --- Roots of quasi-polynomials in a window (quasi_polynomial_window.hpp) ------------------------
/// The boundary walk of the argument principle stops (no count) after this many evaluations of F.
inline constexpr long kWindowMaxEvaluations = 4000000;

/// The walk stops at a point where |F| <= this times eps times the scale of its terms
/// (|D| + |K N e^(-sT)|): a root on the boundary, within rounding.
inline constexpr double kWindowBoundaryRoot = 1e3;

/// The root search grid starts with this many cells along the longer side ...
inline constexpr int kWindowGridCells = 64;

/// ... and is halved at most this many times until the roots found add up to the count.
inline constexpr int kWindowGridRefinements = 4;

/// Two roots closer than this (relative to max(|s|, window size)) are one root.
inline constexpr double kWindowDistinct = 1e-8;

/// Boundary crossings: the phase of -D e^(sT)/N moves by at most this many radians per step.
inline constexpr double kWindowPhaseStep = 0.25;

// --- Expressions --------------------------------------------------------------------------------
/// Two delays of a sum in an expression are one delay when they differ by at most this relative
/// to the larger (the rounding of delay arithmetic: exp(-0.1*s)*exp(-0.2*s) + exp(-0.3*s));
/// the left term's delay is kept. Farther apart, the sum is refused.
inline constexpr double kDelayMatch = 8 * kEps;  // 1.8e-15

}  // namespace locus::tol
