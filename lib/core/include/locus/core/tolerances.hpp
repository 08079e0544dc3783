// Every numerical tolerance of locus and its default, in one place.
//
// Options structs take their defaults from here; a value <= 0 passed in an Options field means
// "use the default below" (SLICOT's convention). Each line says what the number compares.
#pragma once

#include <limits>

namespace locus::tol {

inline constexpr double kEps = std::numeric_limits<double>::epsilon();

// --- Polynomial arithmetic and roots -------------------------------------------------------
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

// --- Transfer functions ---------------------------------------------------------------------
/// A pole and a zero closer than this (relative to the larger modulus, absolute below 1) cancel
/// in TransferFunction::Minimal.
inline constexpr double kPoleZeroCancel = 1e-8;

// --- Pade approximants ----------------------------------------------------------------------
/// The accurate band of a Pade approximant: the phase error stays below this many degrees.
inline constexpr double kPadePhaseErrorDeg = 1.0;
/// Relative accuracy the Pade poles and zeros are computed to (checked, else NumericalError).
inline constexpr double kPadeRootAccuracy = 1e-10;
/// Highest Pade order whose poles and zeros meet kPadeRootAccuracy.
inline constexpr int kPadeMaxOrder = 40;
/// The edge of the accurate band is located by bisection to this relative width in omega.
inline constexpr double kPadeBandRelative = 1e-13;

// --- Expressions ----------------------------------------------------------------------------
/// Two delays of a sum in an expression are one delay when they differ by at most this relative
/// to the larger (the rounding of delay arithmetic: exp(-0.1*s)*exp(-0.2*s) + exp(-0.3*s));
/// the left term's delay is kept. Farther apart, the sum is refused.
inline constexpr double kDelayMatch = 8 * kEps;  // 1.8e-15

// --- Pilot-model scenarios ------------------------------------------------------------------
/// Order N of the [N/N] Pade approximant that LoadModel substitutes for the relative delay
/// exp(-tau1 s) of a built-in scenario whose loop holds two delays in parallel (0 < P1 < 1,
/// tau1 > 0: Table 1 rows 1-3); the common delay exp(-tau0 s) stays exact. For tau1 = 0.2 s the
/// [6/6] approximant keeps its phase error below 1 deg up to omega tau1 = 7.74, 38.7 rad/s,
/// beyond the neuromuscular mode (omega_n = 10 rad/s). Not a tolerance but a fixed numerical
/// choice, kept here with the other ones.
inline constexpr int kScenarioRelativeDelayPadeOrder = 6;

// --- Frequency response and margins (frequency.hpp, margins.hpp) ---------------------------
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
/// An interval the search cannot resolve is a tangent crossing when the function comes within
/// this (ln|L| or radians) of the level there.
inline constexpr double kTangentCrossing = 1e-9;
/// Slack (ln|L| or radians) added to the value envelope of an interval before it is declared
/// free of crossings: covers the difference between the root-based and coefficient-based
/// responses.
inline constexpr double kEnvelopeSlack = 1e-11;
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

// --- Root locus (root_locus.hpp) -------------------------------------------------------------
/// Largest chord error between consecutive traced points (the distance of the true branch from
/// the straight segment), relative to the local scale max(|s|, smallest non-zero pole/zero
/// modulus).
inline constexpr double kLocusChord = 1e-3;
/// Largest turning of the branch tangent between consecutive traced points, degrees.
inline constexpr double kLocusTurnDeg = 10.0;
/// A traced point is accepted when |D + K N| <= this times (|D| + |K N|) (factored evaluation).
inline constexpr double kLocusResidual = 1e-10;
/// The predicted point may miss the corrected one by at most this fraction of the step length
/// (keeps Newton inside the basin of the branch being traced).
inline constexpr double kLocusPredictorCorrector = 0.25;
/// A branch has reached its end when it is within this of its zero (relative to the radius R of
/// the pole/zero constellation) or of its asymptote (relative to |s - centroid|).
inline constexpr double kLocusEnd = 1e-2;
/// A candidate breakaway point (root of N D' - N' D) is on the locus when |Im K| <= this |K|, and
/// GainForPoint calls a point on the locus under the same test.
inline constexpr double kLocusRealGain = 1e-8;
/// A root of N D' - N' D is a multiple root of D + K N (a breakaway point) only when
/// |D'/D - N'/N + T| <= this times (|D'/D| + |N'/N| + T) there (rejects the inaccurate roots that
/// clusters of that polynomial leave next to multiple poles and zeros).
inline constexpr double kLocusMultipleRoot = 1e-6;
/// Branches start at a pole, and cross a breakaway point s_b, at the radius where the straight
/// segment from the special point misses the branch by half the chord tolerance (from the
/// branch's curvature there: sqrt(2 chord LocalScale / kappa), see SegmentRadius in
/// root_locus_trace_run.cpp), at most 0.1 d (d: distance to the nearest other pole, zero or
/// root, where the local expansion stops holding) and at least kLocusStartRadius *
/// sqrt(chord tolerance) * d.
inline constexpr double kLocusStartRadius = 0.1;
/// Two traced points at one gain closer than this (relative to the local scale) are on the same
/// root: a branch jumped.
inline constexpr double kLocusDistinct = 1e-8;
/// With deg N = deg D, the branch that escapes to infinity at K* = -lead(D)/lead(N) is followed
/// out to |s| = kLocusEscapeRadius * R and comes back from there.
inline constexpr double kLocusEscapeRadius = 1e3;
/// Safety limit on the points of one branch (the trace notes it when reached).
inline constexpr int kLocusMaxPointsPerBranch = 20000;
/// Work bound of one trace: corrector steps (accepted and rejected, all branches), located
/// checkpoints, segments checked for separation, and deg(D) per full re-solve. A normal locus
/// of order 30 takes a few thousand; when the bound is reached the trace stops, the branches
/// end "stopped" (BranchEnd::Kind::kStopped) and
/// RootLocusDiagnostics::complete is false with the reason (no input makes the tracer hang).
inline constexpr long kLocusMaxWork = 2000000;
/// Loops with delay: j omega crossings listed, lowest frequency first (a quasi-polynomial has
/// infinitely many).
inline constexpr int kLocusMaxDelayCrossings = 20;
/// Delay crossings: the frequency axis is split until the phase varies by less than this many
/// radians over an interval, then sign changes of phase - level are refined by bisection.
inline constexpr double kLocusPhaseStep = 0.25;

// --- The paper study (pilot/paper_study.hpp) --------------------------------------------------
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
/// Newton on the exact characteristic quasi-polynomial D(s) + K N(s) exp(-s T) = 0 stops when
/// both steps (in Re s and in K) are below this relative to |s| and to K; the root is accepted
/// when |D + K N e^(-sT)| <= kPaperQuasiPolynomialResidual (|D| + |K N e^(-sT)|).
inline constexpr double kPaperNewtonStepRel = 1e-14;
inline constexpr double kPaperQuasiPolynomialResidual = 1e-12;
inline constexpr int kPaperNewtonMaxIterations = 50;
/// The Pade estimate of the oscillating pole must match the exact Newton root to this, relative
/// to |s| (else the Newton root is not the dominant pole the estimate found).
inline constexpr double kPaperPadeRootMatch = 1e-6;
/// Time-constant search of the pilot-form fits: the golden-section/parabolic minimiser stops when
/// the bracket in ln T is below this, and the coordinate sweeps stop when the objective improves
/// by less than this relative.
inline constexpr double kPaperFitRel = 1e-10;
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

// --- Design studies (study.hpp) ---------------------------------------------------------------
/// Most grid points one sweep may have (a larger grid is an InputError: split it into studies).
inline constexpr double kStudyMaxGridPoints = 1e8;
/// dominant_pole of a loop with delay: the rightmost pole of the Pade-substituted closed loop
/// is refined by Newton on the exact quasi-polynomial D(s) + N(s) exp(-s T) until the step is
/// below this relative to max(|s|, 1) ...
inline constexpr double kStudyNewtonStepRel = 1e-14;
/// ... and accepted when |D + N e^(-sT)| <= this times (|D| + |N e^(-sT)|) ...
inline constexpr double kStudyQuasiPolynomialResidual = 1e-10;
/// ... after at most this many iterations ...
inline constexpr int kStudyNewtonMaxIterations = 50;
/// ... and only when the refined root is within this of the Pade estimate, relative to its
/// modulus (else Newton found another root of the quasi-polynomial, and the point says so).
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

// --- Simulation (sim.hpp) ---------------------------------------------------------------------
/// Largest accepted dt * max|lambda| (step times the fastest mode of any block). The
/// zero-order-hold discretization is exact for held inputs at any step; the limit bounds the
/// error of holding signals that are not piecewise constant (the hold's half-step lag and its
/// aliasing, both of the order of dt |lambda| / 2 at the block's own frequencies).
inline constexpr double kSimMaxStepMode = 0.5;
/// A run has diverged when |y|, |u_delta| or |e_d| exceeds this times the forcing's scale.
inline constexpr double kSimDivergenceFactor = 1e6;
// --- State-space models (state_space.hpp, sparse_state_space.hpp) ---------------------------
/// StateSpace::ToTransferFunction is refused above this many states: the characteristic-
/// polynomial route loses about one digit per few states in the low coefficients.
inline constexpr int kStateSpaceToTransferMaxStates = 40;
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
/// Shift-and-invert eigenvalues (Spectra): convergence tolerance and iteration cap.
inline constexpr double kShiftInvertTol = 1e-12;
inline constexpr int kShiftInvertMaxIterations = 1000;
/// A shift-and-invert eigenvalue is accepted when its relative residual
/// ||A v - lambda E v|| / ((||A||_1 + |lambda| ||E||_1) ||v||) is at most this.
inline constexpr double kShiftInvertResidual = 1e-8;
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

}  // namespace locus::tol
