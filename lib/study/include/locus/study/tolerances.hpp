// The numerical tolerances of locus::study and their defaults, in one place (namespace locus::tol;
// each module has its own locus/<module>/tolerances.hpp, and a constant lives in the lowest
// module that uses it). Options structs take their defaults from here; a value <= 0 passed in an
// Options field means "use the default below" (SLICOT's convention). Each line says what the
// number compares.
#pragma once

namespace locus::tol {

// --- Design studies (study.hpp) -----------------------------------------------------------------
/// Most grid points one sweep may have (a larger grid is an InputError: split it into studies).
inline constexpr double kStudyMaxGridPoints = 1e8;

/// dominant_pole of a loop with delay: the rightmost pole of the Pade-substituted closed loop is
/// refined by Newton on the exact quasi-polynomial D(s) + N(s) exp(-s T) (or on 1 + L(s) for a
/// sparse loop) with the delay module's tolerances (tol::kQuasiPolynomialNewtonStepRel,
/// kQuasiPolynomialResidual, kQuasiPolynomialNewtonMaxIterations), and the refined root is kept
/// only when it is within this of the Pade estimate, relative to its modulus (else Newton found
/// another root of the quasi-polynomial, and the point says so).
inline constexpr double kStudyPadePoleMatch = 1e-2;

/// inner_real_root: a root of the inner characteristic polynomial is real when |Im r| <= this
/// times |r|.
inline constexpr double kStudyRealRoot = 1e-9;

/// `solve`: Brent stops when its bracket is below 2 eps |x| + this times max(|LO|, |HI|) ...
inline constexpr double kStudySolveRelTol = 1e-12;

/// ... within this many evaluations of the measure (else NumericalError) ...
inline constexpr int kStudySolveMaxEvaluations = 100;

/// ... and the point found is a root only when |measure - target| <= this times
/// max(1, |target|); a larger residual means the bracket held a jump of the measure, not a root.
inline constexpr double kStudySolveResidual = 1e-6;

/// `solve` without --bracket: the bracket is searched on the geometric grid v 2^(+-k),
/// k = 1 .. this, around the parameter's nominal value v.
inline constexpr int kStudySolveBracketDoublings = 8;

/// Sparse study targets above tol::kSparseDenseEigenMaxStates closed-loop states: dominant_pole
/// is the rightmost of this many closed-loop poles nearest j w_c (shift-and-invert).
inline constexpr int kStudySparseDominantCount = 6;

}  // namespace locus::tol
