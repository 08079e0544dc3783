// Simultaneous root approximations by the Aberth-Ehrlich iteration (detail of Polynomial::Roots).
//
// Method (Bini 1996, as in MPSolve, in double precision):
//  - starting points on circles whose radii come from the Newton polygon of log|q_k| (the upper
//    convex hull), so roots spread over many decades start near their own modulus;
//  - Gauss-Seidel Aberth corrections z_i -= N / (1 - N sum_{j != i} 1/(z_i - z_j)), N = q/q',
//    with q and q' by Horner in z for |z| <= 1 and in 1/z above (no overflow at high degree);
//  - an approximation stops moving once its backward error |q(z)| / sum|q_k||z|^k is at most
//    tol::kAberthStop (a few eps times the degree);
//  - the result is made conjugate-symmetric (q has real coefficients): values within
//    tol::kAberthRealSnap of the real axis become real, the rest are paired with their nearest
//    mirror image and replaced by an exact conjugate pair.
// Cost O(n^2) per sweep against O(n^3) for the companion matrix's QR iteration. The values are
// starting points for the polishing, clustering and acceptance of Polynomial::Roots, exactly as
// the companion eigenvalues are; false (no convergence within tol::kAberthMaxSweeps sweeps, or
// no conjugate pairing) sends the caller back to the companion matrix.
#pragma once

#include <cmath>
#include <complex>
#include <span>
#include <vector>
#include "locus/core/tolerances.hpp"

namespace locus::detail {

/// One Horner pass at z for p(x) = lead x^n + q[n-1] x^(n-1) + ... + q[0] (q ascending, n =
/// q.size() >= 1): the Newton ratio p(z)/p'(z) and the backward error |p(z)| / sum|p_k||z|^k,
/// in the variable z for |z| <= 1 and in 1/z above (no overflow at high degree), and the
/// condition number of z as a simple root, sum|p_k||z|^k / (|z| |p'(z)|) (infinite when
/// p'(z) = 0).
struct Newton {
  std::complex<double> ratio;
  double backward = 0.0;
  bool ok = false;          ///< ratio finite (false also when p'(z) = 0)
  double abs_sum = 0.0;     ///< sum|p_k||z|^k, divided by |z|^n when evaluated in 1/z
  double deriv_norm = 0.0;  ///< (|z| |p'(z)|)^2, divided by |z|^(2n) when evaluated in 1/z
  double Condition() const { return abs_sum / std::sqrt(deriv_norm); }
};
Newton NewtonRatio(std::span<const double> q, double lead, std::complex<double> z);
/// NewtonRatio at every z[i] into out[i], several points per pass of the coefficients (four with
/// AVX2): the same values as one at a time.
void NewtonRatios(std::span<const double> q, double lead, std::span<const std::complex<double>> z,
                  Newton* out);

/// Roots of the monic q(x) = x^n + q[n-1] x^(n-1) + ... + q[0] (q holds q_0 .. q_{n-1}, ascending;
/// q_0 != 0), n = q.size() >= 1. Returns false when the iteration does not settle.
bool AberthRoots(std::span<const double> q, std::vector<std::complex<double>>* roots);
/// The same iteration from given approximations (one per root, in the scaled variable x), for
/// instance the open-loop poles when q is a closed-loop polynomial. When they are
/// conjugate-symmetric, first a half-work variant: the reals and the upper members only, each
/// upper member's mirror image implied, reals kept real (at most tol::kAberthSymmetricSweeps
/// sweeps; it cannot turn two reals into a pair or a pair into two reals). Otherwise, or when
/// that does not settle, the full iteration, with real starts moved off the real axis and
/// coincident ones apart by 1e-3 relative first. False when starts.size() != n.
/// With at_roots, after the half-work variant: the Newton data of q at each returned root (ok
/// false for a value moved after its last evaluation, a near-real pair snapped to the axis), the
/// evaluations a polishing pass would start with; empty after the full iteration.
bool AberthRoots(std::span<const double> q, std::span<const std::complex<double>> starts,
                 std::vector<std::complex<double>>* roots, std::vector<Newton>* at_roots = nullptr);

}  // namespace locus::detail
