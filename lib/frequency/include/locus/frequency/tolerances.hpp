// The numerical tolerances of locus::frequency and their defaults, in one place (namespace
// locus::tol; each module has its own locus/<module>/tolerances.hpp, and a constant lives in the
// lowest module that uses it). Options structs take their defaults from here; a value <= 0 passed
// in an Options field means "use the default below" (SLICOT's convention). Each line says what the
// number compares.
#pragma once

namespace locus::tol {

// --- Frequency response and margins (frequency.hpp, margins.hpp) --------------------------------
/// A root r with |Re r| <= this * |r| lies on the j omega axis (an integrator, an undamped
/// resonance): its phase steps by 180 deg there and the Nyquist contour is indented around it.
inline constexpr double kImaginaryAxisRoot = 1e-10;

/// Crossover frequencies are refined (safeguarded Newton in ln(omega)) until the step or the
/// bracket is below this (relative accuracy in omega, before the evaluation error of L itself).
inline constexpr double kCrossoverRelTol = 1e-12;

/// Base log-spaced points per decade of the crossing search grid (breakpoints are added). The
/// bisection refines wherever the bounds do not decide, so a coarse base costs no certainty; on
/// the margins_bench loops 1 per decade needs 12, 14, 25 nodes (grid breakpoints Im r only; 14,
/// 21, 55 when Im r +- |Re r| were grid points too, where 3 per decade needed 26, 33, 64).
inline constexpr int kSearchPointsPerDecade = 1;

/// Linear step of the search grid for a delay T, as a fraction of pi/T (the delay alone turns
/// the phase by at most this fraction of 180 deg between grid points). The bisection refines
/// where the bounds do not decide; with 4 instead of 1 the margins_bench delay loops need 15,
/// 22, 56 nodes instead of 23, 30, 64 for the same certified crossovers (with Im r +- |Re r| as
/// grid points; 11, 13, 27 with Im r alone).
inline constexpr double kSearchDelayStepFraction = 4.0;

/// Most delay grid points added (beyond, the certified bisection alone resolves the delay).
inline constexpr int kSearchMaxDelayPoints = 4096;

/// Most half-turns of the delay phase (omega T / pi) the crossing search covers. A loop whose
/// gain stays >= 1 beyond that (K e^(-sT)/s with K T = 1e31) would need ~1e31 phase crossovers;
/// the search stops at this many half-turns, the Nyquist count is then undecided, and the gain
/// crossovers above are found by a magnitude-only search (|L| does not depend on the delay).
inline constexpr double kSearchMaxDelayHalfTurns = 20000.0;

/// The phase of e^(-j omega T) is known to about eps omega T rad in double precision. Beyond
/// this many radians of error a phase margin (and a delay margin) cannot be trusted; the
/// report says so.
inline constexpr double kDelayPhaseTrustRad = 1e-6;

/// Bisection of a search interval stops below this relative width (omega_hi/omega_lo - 1).
inline constexpr double kSearchMinRelWidth = 1e-13;

/// Most intervals one crossing search may examine before it stops and says so.
inline constexpr int kSearchMaxIntervals = 200000;

/// Highest order (degree of N or D) of a loop the frequency analyses take (FrequencyEvaluator:
/// bode, margins, nyquist, nichols, the closed-loop peaks, disk margins); above, InputError
/// naming the order. The certified crossing search keeps 4 terms per root at each of up to
/// kSearchMaxIntervals nodes (32 n bytes a node: 1 GB at order 150) and spends O(n) per
/// interval bound; 1/(s^150 + 1) takes 10 to 20 s, a loop of order 200 minutes and gigabytes.
/// At such orders the response of an expanded polynomial is also seldom accurate ((s+1)^n
/// loses 0.15 n digits; MarginReport::crossover_accuracy_met says so).
inline constexpr int kFrequencyMaxOrder = 150;

/// An interval the search cannot resolve is a tangent crossing when the function comes within
/// this (ln|L| or radians) of the level there.
inline constexpr double kTangentCrossing = 1e-9;

/// The crossing search's nodes take ln|L| and arg L from the per-root sums alone (no
/// coefficient-based evaluation) when the first-order bound on the sums' error from the roots'
/// errors, sum_i |dr_i| / |Re r_i| (LoopFactors::root_sum_error), is at most this; it is far
/// below kEnvelopeSlack, which covers the difference.
inline constexpr double kRootSumTrust = 1e-13;

/// The coefficient-based phase is unwrapped against the root-based phase; a difference larger
/// than this (radians) is reported as a diagnostic (inaccurate roots).
inline constexpr double kPhaseConsistency = 1e-3;

/// Default range: this many decades below the smallest and above the largest nonzero natural
/// frequency of the poles and zeros.
inline constexpr double kRangeDecades = 2.0;

/// Default range of a loop with delay T: the top is at least (2 n + 1) pi / T with n this
/// number, so the delay alone turns the phase through n more full turns.
inline constexpr int kDelayTurnsShown = 5;

/// A phase crossover with |ln|L|| at most this, or a gain crossover with |phase margin| at most
/// this (radians), lies on the stability boundary: the verdict is "marginal".
inline constexpr double kStabilityBoundary = 1e-9;

/// A closed-loop pole with |Re p| <= this * max(|p|, 1) is on the j omega axis (marginal).
inline constexpr double kClosedLoopAxisPole = 1e-9;

/// Highest order of the Pade substitute used for the closed-loop-pole second opinion on a loop
/// with delay (the order is the smallest whose accurate band covers every frequency where
/// |L(j omega)| >= 1, at least 2 and at most this).
inline constexpr int kStabilityPadeMaxOrder = 20;

/// Bode: default number of base (log-spaced) points.
inline constexpr int kBodeDefaultPoints = 200;

/// Bode: an interval is bisected while its phase step exceeds this many degrees ...
inline constexpr double kBodeMaxPhaseStepDeg = 5.0;

/// ... or its magnitude step exceeds this many dB.
inline constexpr double kBodeMaxMagnitudeStepDb = 1.0;

/// Bode: most points of one response (base plus refinement); beyond, refinement stops (noted).
inline constexpr int kBodeMaxPoints = 20000;

/// Bode: a root with damping |Re r|/|r| below this is a resonance and gets extra points at
/// |Im r| +- {0.25, 0.5, 1, 2, 4} |Re r|.
inline constexpr double kBodeResonanceDamping = 0.3;

// --- State-space models (state_space.hpp, sparse_state_space.hpp) -------------------------------
/// Response-based margins and Bode (ResponseFunction): an interval between two frequencies is
/// bisected (in ln w) while the principal phase step of L (or of 1 + L, for the Nyquist
/// winding) exceeds this many degrees or the magnitude step exceeds kBodeMaxMagnitudeStepDb ...
inline constexpr double kResponseMaxPhaseStepDeg = 20.0;

/// ... or while it is wider than this relative (w_b / w_a - 1) and undecided; narrower
/// intervals that still step more than kResponseMaxPhaseStepDeg make the winding undecided.
inline constexpr double kResponseMinRelWidth = 1e-9;

/// ... except where |L| is at most this at both ends of the interval (gain margin above 40 dB,
/// far from -1): there the phase is not tracked (see response_function.hpp).
inline constexpr double kResponseTrackMagnitude = 0.01;

/// Response-based Bode: no refinement where |L| is below this times its largest base-grid value
/// at both ends of an interval (a large chain has thousands of resonances far below the peak).
inline constexpr double kResponseBodeFloor = 1e-8;

/// Base log-spaced points per decade of the response-based search grid.
inline constexpr int kResponsePointsPerDecade = 40;

/// Most frequencies one response-based margin query evaluates (each one sparse LU).
inline constexpr int kResponseMaxPoints = 40000;

/// Response-based margins: around a lightly damped pole or zero p the grid spacing starts at
/// this times |Re p| (ResponseSearchGrid) ...
inline constexpr double kResonanceSpacing = 0.25;

/// ... for a pole only when |L(j |Im p|)| is at least this (its peak value): a peak that low is
/// taken as not reaching |L| = 1 (that needs L (s - p) to grow x10 across the resonance).
inline constexpr double kResonanceScreenMagnitude = 0.1;

/// Estimated origin order q (slope of ln|L| in ln w at the bottom of the range) must be within
/// this of an integer, else the Nyquist count is undecided.
inline constexpr double kResponseOriginSlope = 0.05;

/// Response-based margins: the values at the bottom of the search whose stated relative error
/// (ResponseFunction::EvaluateWithError) exceeds this are left out, from the lowest frequency up
/// to the first value from which a whole decade of values is within it, and the search starts
/// there (the low-frequency rules above then decide whether that is low enough); intervals with
/// such a value are not refined. Values above it elsewhere stay, and the Nyquist count checks
/// that their errors cannot change it.
inline constexpr double kResponseTrustedError = 1e-3;

// --- Closed-loop frequency quantities and disk margins (closed_loop.hpp, disk_margins.hpp) -------
/// The search grid of |S|, |T| and the disk margin is the Bode grid of L, then bisected (in ln w)
/// while the principal phase step of 1 + L exceeds this many degrees ...
inline constexpr double kClosedLoopMaxPhaseStepDeg = 10.0;

/// ... or the step of |1 + L| exceeds this many dB ...
inline constexpr double kClosedLoopMaxMagnitudeStepDb = 1.0;

/// ... until an interval is narrower than this relative (w_b / w_a - 1), or the grid has
/// kClosedLoopMaxPoints points (said in notes).
inline constexpr double kClosedLoopMinRelWidth = 1e-12;
inline constexpr int kClosedLoopMaxPoints = 40000;

/// A peak (of |S|, |T|, |S + (skew - 1)/2|) is a zero of d ln|F| / d ln w, refined by Brent's zero
/// to this absolute step in ln w (relative step in w).
inline constexpr double kPeakLogFrequencyTol = 1e-13;

/// Every local maximum on the grid within this factor of the largest grid value is refined.
inline constexpr double kPeakCandidateRatio = 0.5;

/// Response functions have no derivative: dL/dw by a central difference with this relative step.
inline constexpr double kResponseDerivativeStep = 1e-5;

/// The closed-loop bandwidth is searched up to this many decades above the range when |T| is
/// still above its -3 dB level at the top of the range.
inline constexpr double kBandwidthExtraDecades = 12.0;

// --- Frequency-response data (frd.hpp) -----------------------------------------------------------
/// The Nyquist verdict of measured data needs the low end settled: the slope of the magnitude
/// over the two lowest points within this of -20 q dB/decade for an integer q >= 0 (in units of
/// 20 dB/decade) ...
inline constexpr double kFrdLowSlope = 0.1;

/// ... and the phase at the lowest point within this many degrees of -q 90 deg (mod 180 deg).
inline constexpr double kFrdLowPhaseDeg = 30.0;

/// The winding of 1 + L along the interpolated data: each interval between two given points is
/// bisected (in ln w) until every step of arg(1 + L) is below this many degrees ...
inline constexpr double kFrdMaxWindingStepDeg = 10.0;

/// ... at most this many times (an interval that still steps more leaves the verdict undecided:
/// the curve passes too close to -1).
inline constexpr int kFrdMaxBisections = 40;

/// The peaks of |S|, |T| and of the disk-margin function on the interpolated data: every
/// interval is sampled at this many points, and the largest is refined by golden-section search
/// to tol::kPeakLogFrequencyTol in ln w.
inline constexpr int kFrdPeakSamplesPerInterval = 16;

/// Most rows a frequency-response data file may have.
inline constexpr int kFrdMaxRows = 1000000;

}  // namespace locus::tol
