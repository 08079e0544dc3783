// Root locus of 1 + K G(s) = 0, G = N(s)/D(s) exp(-T s): continuous branches and exact special
// points.
//
// Characteristic equation. For a delay-free G the closed-loop poles at gain K are the n roots of
// the characteristic polynomial C_K(s) = D(s) + K N(s) (n = deg D >= m = deg N). The 180-degree
// locus is K >= 0; the 0-degree ("negative") locus, RootLocusOptions::negative, is K <= 0. Gains
// reported in results are always the signed K of 1 + K G = 0.
//
// Branches. Each branch is traced by predictor-corrector continuation in t = ln|K|:
//   ds/dK = -N(s) / (D'(s) + K N'(s)),   d2s/dK2 = -((D'' + K N'') s_K^2 + 2 N' s_K) / (D' + K N'),
// a second-order Taylor predictor in t and a Halley/Newton corrector on D + K N at fixed K. D and
// N are evaluated in factored form, lead * prod (s - r_i)^m_i with their computed roots, with
// a running binary exponent (no overflow at K = 1e12 and degree 30) and full relative accuracy
// next to multiple poles, where the expanded coefficients lose all digits. Steps are accepted on
// the geometric chord error (curvature * chord^2 / 8 and the Hermite mid-point deviation, relative
// to max(R, |s|), R the radius of the pole/zero constellation), the turning angle between
// tangents, and the predictor-corrector distance; the step grows or shrinks by the usual power
// laws, the chord's with the growth of curvature * |ds/dt|^2 over the last step carried on to
// the next. A branch starts exactly at an open-loop pole (K = 0); the m branches of an m-fold
// pole p leave along s = p + (-K c)^(1/m), c = N(p) / D_1(p), D = (s - p)^m D_1. Multiple roots
// of D + K N at K > 0 (breakaway points) are crossed with the local expansion
//   s = s_b + (-(K - K_b) c_b)^(1/mu),   c_b = mu! N(s_b) / C_Kb^(mu)(s_b),
// never by Newton through the singular Jacobian: every branch stops exactly at K_b - dK, the mu
// incoming branches (those nearest s_b) get the exact point (K_b, s_b), and leave from the mu
// Newton-polished roots at K_b + dK, assigned by least turning (Hungarian assignment). The first
// point of a branch and the window K_b +- dK sit where the straight segment from the special
// point misses the branch by half the chord tolerance, computed from the branch's curvature
// there (second term of the local expansion; tol::kLocusStartRadius): far out along a straight
// real branch, close in where the branch bends at once. When
// deg N = deg D and lead(D) + K lead(N) vanishes inside the range (finite escape, K* = -d_n/n_n),
// the branch that leaves to infinity ends at |s| = R_esc and a new branch comes back from infinity.
//
// Mirror tracing. D + K N is real, so its roots, and the branches, are symmetric about the real
// axis. Of two branches that leave conjugate poles (or one real pole or real breakaway point) on
// conjugate roots only the upper one is traced; the lower one is its mirror image, every node
// conjugated (a root at the same gain to the same residual, the same step tests passed). At a
// complex breakaway point below the real axis the branches leave on the conjugates of the ways
// out at its upper twin. The checkpoints still locate and certify every branch. A repair that
// moves a branch to a root of a full re-solve, or a non-real branch without a partner, ends
// mirror tracing for the rest of the trace.
//
// Proof of continuity. At every decade of |K| and at every breakaway gain, each branch is located
// at that gain (Hermite interpolation, Newton). The n located points z_i are then certified by
// inclusion discs: with the Weierstrass corrections W_i = C(z_i) / (lead(C) prod_{j != i} (z_i -
// z_j)) of C = D + K N, the roots of C are the eigenvalues of diag(z) - W 1^T (Lagrange
// interpolation), so by Gerschgorin's theorem the discs |s - z_i| <= n |W_i| (rounding of the
// factored evaluation included) hold all roots, and when they are pairwise disjoint each holds
// exactly one (Braess-Hadeler). Disjoint discs prove, as strongly as a full re-solve matched to
// the branches would, that the n branches sit on n distinct roots: no branch jumped onto
// another's. The largest disc radius bounds every located point's distance to its root
// (max_match_distance). Where the discs meet (next to a multiple root) the checkpoint falls back
// to the distinctness test and a full re-solve of D + K N (Polynomial::Roots) matched to the
// branches (Hungarian, on distance); diagnostics.certified and .resolves count both kinds. A
// branch found on another branch's root is traced again over the last interval with 4x tighter
// tolerances (up to three times) and, failing that, moved to the unclaimed root with the
// discontinuity reported. RootLocusDiagnostics counts all of it.
//
// Roots. D and N (degree >= 12), and N D' - N' D (computed from the factors of D and N as
// N D (D'/D - N'/N), degree >= 12, delay-free, deg N < deg D) are solved by Aberth-Ehrlich
// iteration and accepted only with pairwise disjoint inclusion discs (real roots exactly real,
// conjugate pairs exact, both decided by the discs); otherwise, and below degree 12, by
// Polynomial::Roots. The corrector is Halley's iteration (f'' is at hand), Newton's where Halley's
// fails.
//
// Special points (exact, each with its gain):
//  * breakaway and break-in points: roots of N D' - N' D with K = -D/N real (|Im K| <=
//    real_gain_tolerance |K|) of the locus sign, in the gain range; multiplicity mu = 1 + the
//    multiplicity of the root of N D' - N' D. With a delay: roots of N (D' + T D) - N' D, K = -D
//    e^(sT) / N.
//  * asymptotes (q = n - m >= 1): centroid (sum p - sum z) / q = (n_{m-1}/n_m - d_{n-1}/d_n) / q
//    from the coefficients, angles arg(-sign(K) sign(lead N / lead D)) / q + k 360/q, that is
//    (2k+1) 180/q for the 180-degree locus with leads of one sign and k 360/q for the 0-degree one.
//  * departure angles at complex poles and repeated real poles: (s - p)^mu ~ -K N(p) e^(-pT) /
//    D_1(p), angle_l = (arg(-sign(K) N(p) e^(-pT) / D_1(p)) + 360 l) / mu, l = 0..mu-1.
//    Arrival angles at complex and repeated real zeros: (s - z)^mu ~ -D(z) e^(zT) / (K N_1(z)).
//    Both are the direction of s - p (s - z) at the point, degrees in (-180, 180] (Ogata's
//    convention: departure 180 - sum angles from other poles + sum angles from zeros).
//  * j omega crossings, delay-free: Im(D(j w) conj N(j w)) = w Q(w^2) with Q(u) = Do(u) Ne(u) -
//    De(u) No(u) (D(jw) = De(w^2) + j w Do(w^2), similarly N), a real polynomial; its positive
//    real roots u give w = sqrt(u) and K = -D(jw)/N(jw) (real by construction, kept when of the
//    locus sign and in range), evaluated as -(De Ne + u Do No)/(Ne^2 + u No^2) at the root u
//    itself (long double) when that agrees with the factored evaluation to 1e-10. w = 0 is a
//    crossing when K = -D(0)/N(0) is finite, non-zero and of the locus sign.
//  * j omega crossings with an exact delay: the phase condition arg G(jw) = -180 deg (mod 360;
//    0 deg for the 0-degree locus) on the quasi-polynomial, with K = sign / |G(jw)|. The phase
//    arg k + sum arg(jw - z) - sum arg(jw - p) - w T is formed from continuous factor angles, the
//    frequency axis is split until the phase varies by less than 0.25 rad per interval, and each
//    sign change of phase - level is refined by bisection to the last bit. No Pade order enters.
//    Crossings where the phase only touches a level (tangential contact) are not found.
//
// Numerical limits: the factored evaluation is as accurate as the roots of D and N (simple roots
// to cond * eps, multiple roots to about eps after Polynomial::Roots' refinement); a cancelled
// pole/zero pair (TransferFunction::Minimal, pole_zero_cancel) is a closed-loop pole for every K
// and appears as a stationary branch.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "locus/core/polynomial.hpp"
#include "locus/core/tolerances.hpp"
#include "locus/core/transfer_function.hpp"
#include "locus/rootlocus/tolerances.hpp"

namespace locus {

struct RootLocusOptions {
  /// |K| range. gain_min >= 0 (0: branches start at the open-loop poles; > 0: they are traced from
  /// the poles but points below gain_min are dropped, the first kept point is at gain_min).
  double gain_min = 0.0;
  /// <= 0: automatic, the smallest decade-extended gain at which every branch is within
  /// end_tolerance of its zero or of its asymptote, and past every breakaway and crossing gain.
  double gain_max = 0.0;
  bool negative = false;  ///< trace the 0-degree locus, K <= 0
  /// A signed K at which the closed-loop poles are reported (RootLocusResult::at_gain). The
  /// automatic range includes it and every branch gets an exact point there.
  std::optional<double> at_gain;
  /// Largest chord error between consecutive points, relative to max(R, |s|).
  double chord_tolerance = tol::kLocusChord;
  /// Largest turning of the tangent between consecutive points, degrees, in (0, 90].
  double max_turn_deg = tol::kLocusTurnDeg;
  /// Accepted point: |D + K N| <= residual_tolerance (|D| + |K N|) in factored evaluation, or
  /// |(D + K N) / (D' + K N')| <= 8 eps max(|s|, smallest pole/zero modulus), i.e. s is a root to
  /// within its own rounding (next to a zero at large K, where |s - z| is tiny).
  double residual_tolerance = tol::kLocusResidual;
  /// The predicted point may miss the corrected one by at most this fraction of the step
  /// (keeps Newton in the basin of the branch being traced), in (0, 100].
  double predictor_tolerance = tol::kLocusPredictorCorrector;
  /// End of a branch: |s - z| <= end_tolerance R at a zero, or |s - asymptote| <= end_tolerance
  /// |s - centroid| on an asymptote.
  double end_tolerance = tol::kLocusEnd;
  /// A breakaway candidate has a real gain when |Im K| <= real_gain_tolerance |K|.
  double real_gain_tolerance = tol::kLocusRealGain;
  /// Pole/zero pairs closer than this cancel (TransferFunction::Minimal).
  double pole_zero_cancel = tol::kPoleZeroCancel;
  int max_points_per_branch = tol::kLocusMaxPointsPerBranch;
  /// Work bound of the trace (tol::kLocusMaxWork): corrector steps + checkpoints + deg(D) per
  /// full re-solve (a mirrored branch's steps are not traced, so not counted: see mirror
  /// tracing above). Reaching it stops the trace with diagnostics.complete = false.
  long max_work = tol::kLocusMaxWork;
  /// Delay loops: at most this many j omega crossings, lowest frequency first.
  int max_delay_crossings = tol::kLocusMaxDelayCrossings;
  bool trace = true;  ///< false: special points only
  /// false (default): a straight stretch of a branch along the real axis is given by its ends
  /// and special points only (its interior traced points are collinear: dropping them changes
  /// no chord); true: every point the tracer accepted. Gains along the branch at K = 10^n are
  /// in RootLocusResult::gain_marks either way.
  bool keep_all_points = false;
  /// <= 0 fields take their defaults; returns false with *why for anything out of range.
  bool IsValid(std::string* why) const;
};

struct LocusPoint {
  double gain = 0.0;  ///< signed K
  Complex s;
};

struct LocusAsymptotes {
  std::optional<double> centroid;  ///< empty when n == m (no asymptote)
  std::vector<double> angles_deg;  ///< in (-180, 180], ascending
};

struct BreakawayPoint {
  Complex s;
  double gain = 0.0;
  int multiplicity = 2;  ///< number of branches that meet
};

struct DepartureAngle {
  Complex pole;
  double angle_deg = 0.0;
  int multiplicity = 1;
};

struct ArrivalAngle {
  Complex zero;
  double angle_deg = 0.0;
  int multiplicity = 1;
};

struct JwCrossing {
  double omega_rad_s = 0.0;  ///< >= 0; the conjugate crossing at -omega is implied
  double gain = 0.0;
};

struct ClosedLoopPolesAtGain {
  double gain = 0.0;
  std::vector<Complex> poles;  ///< repeated by multiplicity
  bool converged = true;       ///< Polynomial::Roots met its backward-error test
  std::string message;
};

/// How a traced branch ends at the last gain.
struct BranchEnd {
  /// kBoundary: the branch left the window of an exact-delay locus (delay_root_locus.hpp).
  enum class Kind { kZero, kAsymptote, kInfinity, kStationary, kOpen, kStopped, kBoundary };
  Kind kind = Kind::kOpen;
  /// The zero (kZero), the cancelled root (kStationary) or the exit point (kBoundary).
  Complex target;
  double angle_deg = 0.0;  ///< the asymptote (kAsymptote)
  std::string Describe() const;
};

struct RootLocusDiagnostics {
  bool traced = false;
  std::string why_not_traced;  ///< set when traced is false
  double gain_min = 0.0;       ///< |K| range actually used
  double gain_max = 0.0;
  bool gain_max_automatic = false;
  double scale = 1.0;  ///< R: radius of the pole/zero constellation (>= tiny)
  int points = 0;
  /// Interior points of straight real-axis stretches left out (keep_all_points = false).
  int collinear_dropped = 0;
  int steps_accepted = 0;
  int steps_rejected = 0;
  int checkpoints = 0;  ///< gains at which every branch was located and checked distinct
  /// Checkpoints proved by inclusion discs: the n located points lie in n pairwise disjoint
  /// discs that each hold exactly one root of D + K N (no full re-solve needed).
  int certified = 0;
  int resolves = 0;  ///< checkpoints with a full re-solve of D + K N matched to the branches
  int jumps_detected = 0;
  int jumps_repaired = 0;   ///< by re-tracing with tighter tolerances
  int discontinuities = 0;  ///< jumps that could only be repaired by moving the branch
  /// Steps traced + checkpoints + deg(D) per re-solve (see max_work). steps_accepted and
  /// steps_rejected count a mirrored branch's steps too (its primary's).
  long work = 0;
  /// False when the trace stopped at the work bound (RootLocusOptions::max_work), or gave up on a
  /// branch it could not continue (repeated stalls): those branches end where they stopped
  /// (BranchEnd::Kind::kStopped) and why_incomplete says at which gain, or why.
  bool complete = true;
  std::string why_incomplete;
  /// Largest distance between a located branch point and its root, relative to max(|s|,
  /// smallest pole/zero modulus), over the checkpoints that passed: the inclusion disc's radius
  /// (an upper bound) at certified checkpoints, the distance to the matched root of the re-solve
  /// at the others.
  double max_match_distance = 0.0;
  /// Largest |D + K N| / (|D| + |K N|) over the traced points, except those counted in
  /// rounding_limited.
  double max_residual = 0.0;
  /// Traced points accepted as roots to within their own rounding (|(D + K N) / (D' + K N')| <=
  /// 8 eps max(|s|, smallest pole/zero modulus), see residual_tolerance) whose residual is above
  /// residual_tolerance: next to a pole at small |K| or a zero at large |K| the double nearest
  /// the root can be the pole or zero itself, and the residual is then 1 whatever the root.
  /// They are left out of max_residual.
  int rounding_limited = 0;
  std::vector<Complex> cancelled;  ///< pole/zero pairs removed (stationary closed-loop poles)
  std::vector<std::string> notes;  ///< everything a reader should know, one sentence each
};

struct RootLocusResult {
  std::vector<Complex> poles;  ///< open-loop poles, repeated by multiplicity (cancelled ones too)
  std::vector<Complex> zeros;
  double delay_s = 0.0;
  bool negative = false;
  LocusAsymptotes asymptotes;
  std::vector<BreakawayPoint> breakaway;
  std::vector<DepartureAngle> departure;
  std::vector<ArrivalAngle> arrival;
  std::vector<JwCrossing> jw_crossings;
  std::vector<std::vector<LocusPoint>> branches;  ///< ordered by |K|, each continuous
  std::vector<BranchEnd> branch_ends;             ///< one per branch
  /// Per branch, its point at each |K| = 10^n inside the traced range (ascending |K|): the
  /// checkpoints, located on the branch and polished by Newton on D + K N at that gain (not an
  /// interpolation between the points of `branches`); empty for a stationary branch (the
  /// cancelled root at every gain). Gain ticks on a plot come from here.
  std::vector<std::vector<LocusPoint>> gain_marks;
  std::optional<ClosedLoopPolesAtGain> at_gain;
  RootLocusDiagnostics diagnostics;
};

/// The root locus of 1 + K G = 0 (see the file comment). Throws InputError for invalid options,
/// G = 0, or an improper G (deg N > deg D: the locus would have branches from infinity at K = 0).
/// A G with a delay is not traced (a quasi-polynomial has infinitely many branches: substitute a
/// Pade approximant, SubstitutePade); its exact special points are still computed and
/// diagnostics.why_not_traced says so.
RootLocusResult RootLocus(const TransferFunction& g, const RootLocusOptions& options = {});

/// Closed-loop poles at gain K: the roots of D + K N (G as given, cancelled pairs included).
/// Throws InputError for a G with a delay (infinitely many poles) or an improper G.
ClosedLoopPolesAtGain ClosedLoopPoles(const TransferFunction& g, double gain);

/// The gain that puts a closed-loop pole at s: K = -1/G(s) = -D(s) e^(sT) / N(s). s is on the
/// locus when Im K is negligible; the imaginary residual says how far off it is.
struct GainAtPoint {
  Complex s;
  double gain = 0.0;           ///< Re K
  double gain_imag = 0.0;      ///< Im K (0 on the locus)
  double relative_imag = 0.0;  ///< |Im K| / |K|
  bool on_locus = false;       ///< relative_imag <= real_gain_tolerance and K of the sign
};
/// Throws InputError when s is a zero of G (no finite gain puts a pole there).
GainAtPoint GainForPoint(const TransferFunction& g, Complex s, bool negative = false,
                         double real_gain_tolerance = tol::kLocusRealGain);

/// The points where the locus crosses the ray of damping ratio zeta, s = r (-zeta + j sqrt(1 -
/// zeta^2)), r > 0, with their gains: positive real roots r of Im(D(s) conj N(s)) = sum_{k,l}
/// d_k n_l r^(k+l) sin((k - l) psi) = 0 (psi = acos(-zeta)), K = -D/N of the locus sign and in
/// the options' gain range. With a delay: the phase condition along the ray, as for the j omega
/// crossings. zeta = 0 gives the j omega crossings (omega > 0). Throws InputError unless
/// 0 <= zeta < 1.
struct DampingPoint {
  Complex s;
  double gain = 0.0;
  double omega_n_rad_s = 0.0;  ///< |s|
  double zeta = 0.0;
};
std::vector<DampingPoint> GainsOnDampingRay(const TransferFunction& g, double zeta,
                                            const RootLocusOptions& options = {});

/// The j omega crossings of 1 + K G = 0 alone (see the file comment), within the options' range
/// (an automatic gain_max puts no upper limit on a delay-free G, and keeps the first
/// max_delay_crossings crossings of a G with delay).
std::vector<JwCrossing> JwCrossings(const TransferFunction& g,
                                    const RootLocusOptions& options = {});

}  // namespace locus
