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

// --- Expressions --------------------------------------------------------------------------------
/// Two delays of a sum in an expression are one delay when they differ by at most this relative
/// to the larger (the rounding of delay arithmetic: exp(-0.1*s)*exp(-0.2*s) + exp(-0.3*s));
/// the left term's delay is kept. Farther apart, the sum is refused.
inline constexpr double kDelayMatch = 8 * kEps;  // 1.8e-15

}  // namespace locus::tol
