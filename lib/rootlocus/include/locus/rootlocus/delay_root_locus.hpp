// The exact-delay root locus: the branches of D(s) + K N(s) e^(-sT) = 0, G = N/D e^(-sT), inside a
// rectangular window of the s-plane, with no approximant of the delay.
//
// A quasi-polynomial has infinitely many roots, but only finitely many inside a bounded window at
// any gain, and the set inside changes only where a root crosses the window's boundary. So:
//  * Boundary events. Every point of the boundary where a root sits for a real K of the locus
//    sign is found at once, for all gains, by following the phase of -D e^(sT)/N along the edges
//    (WindowBoundaryCrossings in locus/delay/quasi_polynomial_window.hpp), with its gain and
//    whether the root enters or leaves there.
//  * Branches start at the poles of G inside the window (K = 0; an m-fold pole p by the expansion
//    s = p + (-K c)^(1/m), c = N(p) e^(-pT) / D_1(p)) or at an entering event, and end at an
//    exiting event (BranchEnd::Kind::kBoundary, the point and edge in DelayRootLocusResult), at a
//    zero of G inside the window (within end_tolerance R), or at the end of the gain range (open).
//  * Continuation in t = ln|K| as the rational tracer does: tangent ds/dt = -K F_K / F_s, Newton
//    in s on F at the new gain (QuasiPolynomialRoot), steps accepted on the chord error (Hermite
//    mid-point deviation |s'_0 - s'_1| dt / 8 relative to max(|s|, R_min)), the turning of the
//    tangent and the predictor-corrector distance, grown and shrunk by factors of 2.
//  * Breakaway points (the multiple roots: roots of N (D' + T D) - N' D with K = -D e^(sT)/N real
//    of the locus sign, RootLocus's special points) inside the window are crossed by the local
//    expansion s = s_b + (-(K - K_b) c_b)^(1/mu), c_b = mu! N(s_b) e^(-s_b T) / F^(mu)(s_b): the
//    mu branches nearest s_b stop at K_b - dK, get the exact point (K_b, s_b), and leave from the
//    mu Newton-polished expansion roots at K_b + dK, assigned by least turning.
//  * Checkpoints at every |K| = 10^n, every j omega crossing gain, breakaway and the at-gain:
//    every branch has an exact point there, and the number of roots inside the window, counted by
//    the argument principle on its boundary (CountRootsInWindow, a walk whose steps provably move
//    arg F by less than pi), must equal the number of branches present, which must be pairwise
//    distinct. When it does not (a root missed or a branch jumped), the roots in the window are
//    found (QuasiPolynomialRootsInWindow: grid sign changes of Re F and Im F, Newton, the count)
//    and matched to the branches; a root no branch reached starts a new branch there (noted, and
//    counted in diagnostics.discontinuities), a branch on another's root is moved to the unclaimed
//    root (jumps_detected). A count that cannot be completed makes the trace incomplete.
//  * The automatic gain range ends a decade above the last event in the window (boundary
//    crossings, breakaway points, j omega crossings, the at-gain), extended by decades while a
//    branch is still inside and not at a zero (up to 10^6 times more).
// Default window (DefaultDelayLocusWindow): the dominant region. omega_c is the highest of the
// j omega crossings whose gain is at most 3 times the lowest crossing gain (at most 3 of them);
// the window frames the crossings, the poles, zeros and breakaway points within 3 omega_c and the
// closed-loop poles at the reference gain within 1.5 omega_c (the box |Re s|, |Im s| <= 1.5
// omega_c), with a quarter of its height as margin
// on every side (and Re s up to at least 0.25 Im_max to the right), rounded outward to 2
// significant digits and moved off any pole or zero.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "locus/core/transfer_function.hpp"
#include "locus/delay/quasi_polynomial_window.hpp"
#include "locus/rootlocus/root_locus.hpp"

namespace locus {

struct DelayRootLocusOptions {
  /// The window; empty: DefaultDelayLocusWindow(g, at_gain or 1).
  std::optional<SPlaneWindow> window;
  /// |K| range; gain_max <= 0: automatic (see the file comment).
  double gain_min = 0.0;
  double gain_max = 0.0;
  bool negative = false;  ///< the 0-degree locus, K <= 0
  /// A signed K at which every closed-loop pole inside the window is listed (certified by the
  /// boundary count); every branch gets an exact point there.
  std::optional<double> at_gain;
  double chord_tolerance = tol::kLocusChord;
  double max_turn_deg = tol::kLocusTurnDeg;
  double predictor_tolerance = tol::kLocusPredictorCorrector;
  double end_tolerance = tol::kLocusEnd;
  int max_points_per_branch = tol::kLocusMaxPointsPerBranch;
  /// Corrector steps + checkpoints; reaching it stops the trace (diagnostics.complete = false).
  long max_work = tol::kLocusMaxWork;
  bool IsValid(std::string* why) const;
};

struct DelayRootLocusResult {
  /// Poles, zeros, special points (exact, RootLocus's), branches (each ordered by |K|),
  /// branch_ends, gain_marks (every branch at |K| = 10^n), at_gain (the roots inside the window)
  /// and diagnostics: checkpoints counts the boundary counts made, certified those that matched
  /// the branches at once, resolves the others.
  RootLocusResult locus;
  SPlaneWindow window;
  bool window_automatic = false;
  /// Every boundary crossing with |K| in the traced range, ordered by |K|.
  std::vector<WindowCrossing> crossings;
  /// Per branch: where it entered through the boundary (empty for a branch from a pole or one
  /// found at the start of the gain range), and where it left (kBoundary ends).
  std::vector<std::optional<WindowCrossing>> entries;
  std::vector<std::optional<WindowCrossing>> exits;
};

/// The exact-delay root locus (see the file comment). InputError for invalid options or window,
/// G = 0, an improper G, a G without delay (use RootLocus) or a pole or zero on the window's
/// boundary.
DelayRootLocusResult DelayRootLocus(const TransferFunction& g,
                                    const DelayRootLocusOptions& options = {});

/// The default window of the exact-delay locus of G at the reference gain (see the file comment).
SPlaneWindow DefaultDelayLocusWindow(const TransferFunction& g, double reference_gain,
                                     bool negative = false);

/// Every closed-loop pole of 1 + K G = 0 inside the window: the roots of D + K N e^(-sT) there,
/// certified by the boundary count (converged = false with the reason otherwise). Works for a G
/// with or without delay.
ClosedLoopPolesAtGain ClosedLoopPolesInWindow(const TransferFunction& g, double gain,
                                              const SPlaneWindow& window);

}  // namespace locus
