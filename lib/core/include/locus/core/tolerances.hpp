// The numerical tolerances of locus::core and their defaults, in one place (namespace locus::tol;
// each module has its own locus/<module>/tolerances.hpp, and a constant lives in the lowest
// module that uses it). Options structs take their defaults from here; a value <= 0 passed in an
// Options field means "use the default below" (SLICOT's convention). Each line says what the
// number compares.
#pragma once

#include <limits>

namespace locus::tol {

// --- Basics -------------------------------------------------------------------------------------
inline constexpr double kEps = std::numeric_limits<double>::epsilon();

// --- Polynomial arithmetic and roots ------------------------------------------------------------
/// A coefficient of a sum or difference whose magnitude is at most this times the sum of the
/// operands' magnitudes at that power is cancellation noise and is set to exactly zero.
inline constexpr double kCancellation = 64 * kEps;  // 1.4e-14

/// A leading coefficient is trimmed when its term, evaluated at the root radius of the
/// remaining polynomial, is at most this times the largest remaining term: the root it would
/// add is more than 1/kLeadingTrim times larger than every other root.
inline constexpr double kLeadingTrim = 1e-13;

/// A root is accepted when its backward error |p(r)| / sum|a_k||r|^k is at most this.
inline constexpr double kRootBackwardError = 1e3 * kEps;  // 2.2e-13

/// A simple root's relative forward error is about eps times its condition number
/// kappa = sum|a_k||r|^k / (|r| |p'(r)|) (the coefficients of p known to eps). When that
/// estimate exceeds this, RootsResult::accurate is false and the message names the worst root.
inline constexpr double kRootForwardErrorWarn = 1e-6;

/// Eigenvalues closer than this, relative to the larger of their moduli, are examined as a
/// possible multiple root. An m-fold root splits into eigenvalues about eps^(1/m) apart
/// (2.5e-3 for m = 6, 1.1e-2 for m = 8), so 0.05 covers multiplicities up to about 10.
inline constexpr double kRootCluster = 0.05;

/// A cluster of m eigenvalues is a root of multiplicity m when p, p', ..., p^(m-1) vanish at
/// its refined centre within this many times their rounding-error bounds.
inline constexpr double kMultipleRootFactor = 16.0;

/// Newton polishing iterations per root.
inline constexpr int kRootPolishIterations = 8;

/// Newton polishing stops once a root's backward error |p(s)| / sum |a_k| |s|^k is at most this:
/// s is then an exact root of p with every coefficient changed by at most an ulp, and the
/// computed backward error carries a rounding error of several eps itself, so a further step
/// only moves s within the root's own uncertainty (its condition number times eps) while the
/// computed value happens to decrease.
inline constexpr double kPolishBackwardFloor = kEps;

/// A root whose imaginary part is below this relative to its modulus is real.
inline constexpr double kRealRoot = 1e-10;

/// Polynomials of at least this degree get their starting root approximations from the
/// Aberth-Ehrlich iteration (O(n^2) per sweep) instead of the companion matrix's QR (O(n^3));
/// the companion matrix remains the fallback when the iteration does not settle.
inline constexpr int kAberthMinDegree = 6;

/// The closed-form starting values of a cubic (Cardano's or the trigonometric form) are used
/// when each has a relative backward error |q(x)| / sum |q_k| |x|^k of at most this; otherwise
/// the companion matrix gives them (the shift loses the small roots of widely spread cubics).
inline constexpr double kCubicStartBackward = 1024.0 * kEps;

/// An Aberth approximation stops moving when its backward error is at most this times n eps.
inline constexpr double kAberthStopFactor = 4.0;

/// Sweeps before the Aberth iteration gives up (the companion matrix takes over).
inline constexpr int kAberthMaxSweeps = 60;

/// Most sweeps of the half-work iteration on conjugate-symmetric starting points (reals kept
/// real, pairs kept pairs) before the full iteration takes over from the same starts.
inline constexpr int kAberthSymmetricSweeps = 15;

/// An upper and a lower Aberth approximation are one conjugate pair when they are mirror images
/// within this, relative to the modulus; otherwise the companion matrix takes over.
inline constexpr double kAberthPairing = 1e-6;

/// Roots of different factors of a product (Polynomial::Roots on a product) closer than this,
/// relative to the larger modulus, are one root whose multiplicity is the sum: the same factor
/// written twice, or (s+1)^2 written as s^2+2s+1 next to (s+1), gives roots equal to rounding.
inline constexpr double kFactorRootMerge = 64.0 * kEps;  // 1.4e-14

// --- Transfer functions -------------------------------------------------------------------------
/// A pole and a zero closer than this (relative to the larger modulus, absolute below 1) cancel
/// in TransferFunction::Minimal.
inline constexpr double kPoleZeroCancel = 1e-8;

// --- Frequency response and margins (frequency.hpp, margins.hpp) --------------------------------
/// Slack (ln|L| or radians) added to the value envelope of an interval before it is declared
/// free of crossings: covers the difference between the root-based and coefficient-based
/// responses.
inline constexpr double kEnvelopeSlack = 1e-11;

}  // namespace locus::tol
