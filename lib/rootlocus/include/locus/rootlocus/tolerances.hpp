// The numerical tolerances of locus::rootlocus and their defaults, in one place (namespace
// locus::tol; each module has its own locus/<module>/tolerances.hpp, and a constant lives in the
// lowest module that uses it). Options structs take their defaults from here; a value <= 0 passed
// in an Options field means "use the default below" (SLICOT's convention). Each line says what the
// number compares.
#pragma once

namespace locus::tol {

// --- Root locus (root_locus.hpp) ----------------------------------------------------------------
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

}  // namespace locus::tol
