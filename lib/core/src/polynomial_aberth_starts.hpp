// Starting points for the Aberth iteration (detail of Polynomial::Roots, polynomial_aberth.cpp):
// the circles of the Newton polygon, the conditioning constants both files use, and the
// real/complex pattern of a closed-loop polynomial's roots guessed from its open-loop poles.
#pragma once

#include <complex>
#include <span>
#include <vector>

namespace locus::detail {

/// Conditioning of given starting points (polynomial_aberth.cpp's ConditionedStarts and
/// SymmetricStarts): a move of kStartOffset relative to max(|z|, kStartFloor) (the scaled roots'
/// moduli have geometric mean 1), for a start within kStartSame of an earlier one.
inline constexpr double kStartOffset = 1e-3;
inline constexpr double kStartFloor = 1e-3;
inline constexpr double kStartSame = 1e-8;

/// Given approximations (conjugate-symmetric, e.g. a closed-loop polynomial's open-loop poles)
/// changed to the real/complex pattern of q's roots where the given one cannot be right. The
/// half-work iteration keeps reals real and pairs paired, so two real starts whose roots have
/// become a conjugate pair (the breakaway of a root locus between two real open-loop poles) make
/// it fail and cost the full iteration besides. With the given reals x_1 < ... < x_k and the signs
/// of q at them and at -+inf (q monic: (-1)^n and +1): an interval between two of them where the
/// sign changes holds an odd number of real roots (taken as one); where it does not, the lowest
/// of s q (s the sign at its ends) over kSamples interior points, refined by Newton on q' between
/// that point's neighbours, decides: below 0 means two real roots; a valley (below both ends,
/// q q'' > 0 there) above 0 is a pair that has broken away, and the two reals bounding it are
/// replaced by one pair start from the quadratic model at that point x*,
/// x* +- j sqrt(2 q(x*) / q''(x*)); otherwise (a hill, a slope) no root. The new starts are taken
/// (true, into *out) only when the count of real roots this implies (outer intervals without a
/// sign change taken as empty) equals the count of real starts left; false (keep the given starts)
/// otherwise, and with coincident or root-valued reals. Only starting points: a wrong guess costs
/// sweeps, not accuracy (the full iteration from the given starts follows when the half-work one
/// does not settle).
/// q holds q_0 .. q_{n-1} of the monic q (ascending), `given` one approximation per root; more
/// than 64 real ones (or 32 new pairs) are left as given.
bool RealPatternStarts(std::span<const double> q, std::span<const std::complex<double>> given,
                       std::vector<std::complex<double>>* out);

/// Starting points for the monic q (q_0 .. q_{n-1}, ascending) without given ones: for each edge
/// (k1, k2) of the upper convex hull of (k, log|q_k|), k2 - k1 points on the circle of radius
/// (|q_k1| / |q_k2|)^(1/(k2 - k1)), angles offset so that no point starts on the real axis or on
/// a conjugate of another.
std::vector<std::complex<double>> StartingPoints(std::span<const double> q);

}  // namespace locus::detail
