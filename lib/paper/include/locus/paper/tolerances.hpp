// The numerical tolerances of locus::paper and their defaults, in one place (namespace locus::tol;
// each module has its own locus/<module>/tolerances.hpp, and a constant lives in the lowest
// module that uses it). Options structs take their defaults from here; a value <= 0 passed in an
// Options field means "use the default below" (SLICOT's convention). Each line says what the
// number compares.
#pragma once

#include "locus/delay/tolerances.hpp"

namespace locus::tol {

// --- The paper study (pilot/paper_study.hpp) ----------------------------------------------------
/// Range accepted for the Fig. 7 vehicle gain K_v (`locus paper --fig7-gain`): the paper gives no
/// K_v; every analysis of the study was checked to run from 1e-6 to 1e6, and far outside it the
/// crossover-model fits leave double precision (1e200 gives a NaN crossover, 1e-300 a root locus
/// spanning 600 decades of gain).
inline constexpr double kPaperFig7GainMin = 1e-6;

inline constexpr double kPaperFig7GainMax = 1e6;

/// Fig. 12: the traced outer locus uses the smallest Pade order whose first j omega crossing
/// matches the exact-delay crossing to this relative error, in frequency and in gain.
inline constexpr double kPaperPadeCrossingRel = 1e-6;

/// Brent searches of the study (the vehicle lag T_lag, the crossover-model delay tau_e) stop
/// when the bracket is below this, in seconds (2 eps |x| is added by Brent's method itself).
inline constexpr double kPaperStudyRootTol = 1e-12;

/// The gain search of the Pade estimate of the oscillation study stops when the bracket in the
/// loop gain is below this relative to the gain.
inline constexpr double kPaperGainSearchRel = 1e-12;

/// Newton on the exact characteristic quasi-polynomial D(s) + K N(s) exp(-s T) = 0 in (Re s, K)
/// (locus/delay/quasi_polynomial.hpp) stops when both steps are below this relative to |s| and
/// to K: the delay module's default tol::kQuasiPolynomialNewtonStepRel, named here because the
/// report states it. The root is accepted when |D + K N e^(-sT)| <= kPaperQuasiPolynomialResidual
/// (|D| + |K N e^(-sT)|), passed to Newton explicitly: stricter than the default
/// tol::kQuasiPolynomialResidual (for arbitrary loops), as the oscillation root is simple and well
/// conditioned and the paper's claims are checked against it.
inline constexpr double kPaperNewtonStepRel = kQuasiPolynomialNewtonStepRel;

inline constexpr double kPaperQuasiPolynomialResidual = 1e-12;

/// The Pade estimate of the oscillating pole must match the exact Newton root to this, relative
/// to |s| (else the Newton root is not the dominant pole the estimate found).
inline constexpr double kPaperPadeRootMatch = 1e-6;

/// Time-constant search of the pilot-form fits: Brent's minimiser (detail::BrentMinimize) stops
/// when the bracket in ln T is below about 4 (this |ln T| + kPaperFitAbs), and the coordinate
/// sweeps stop when the objective improves by less than this relative.
inline constexpr double kPaperFitRel = 1e-10;

/// ... the absolute part of that tolerance in ln T (for ln T near 0, i.e. T near 1 s).
inline constexpr double kPaperFitAbs = 1e-14;

/// A traced Fig. 11 point is on the real axis when |Im s| <= this * max(1, |s|).
inline constexpr double kPaperRealAxis = 1e-9;

/// Verdicts of the paper claims (CheckClaims): a number the paper gives to one digit ("-0.4",
/// "0.8 rad/s") agrees within half a unit of that digit.
inline constexpr double kPaperOneDigit = 0.05;

/// "On the order of X" agrees within this factor of X.
inline constexpr double kPaperOrderOfFactor = 1.5;

/// "Adequate" stability margins: the classical flight-control guideline (MIL-F-9490D).
inline constexpr double kPaperAdequateGainMarginDb = 6.0;

inline constexpr double kPaperAdequatePhaseMarginDeg = 45.0;

/// Table 2: a simplified form follows Y_p when its fit errors stay within the scatter of
/// measured describing functions (dB, deg) and its magnitude slope within this of the model's.
inline constexpr double kPaperFormMagnitudeDb = 2.0;

inline constexpr double kPaperFormPhaseDeg = 10.0;

inline constexpr double kPaperFormSlope = 0.25;

}  // namespace locus::tol
