// Private to the Pade unit: what needs extended precision (coefficients, certified roots, the
// frequency response for the accurate band).
//
//   P_{n,m}(x) = sum_{k=0..n} c_k x^k,   c_k = (n+m-k)! n! / ((n+m)! k! (n-k)!),   c_0 = 1,
//
// so that the [M/N] approximant of exp(-x) is P_{M,N}(-x) / P_{N,M}(x). The coefficients come
// from the recurrence c_{k+1} = c_k (n-k) / ((n+m-k)(k+1)) in extended precision (__float128
// where the compiler has it, else long double): two roundings a step, so c_k carries a relative
// error of at most 2k u (u the unit roundoff of the extended type).
#pragma once

#include <complex>
#include <vector>
#include "locus/delay/tolerances.hpp"

namespace locus::detail {

/// c_k t^k for k = 0..n, each formed in extended precision and rounded to double once. Entries
/// may overflow to Inf or underflow to zero/subnormal for extreme t: the caller checks.
std::vector<double> PadeCoefficientsScaled(int n, int m, double t);

struct PadeRoots {
  /// Roots of P_{n,m} in x: real ones first (imaginary part exactly 0), then conjugate pairs by
  /// increasing |Im|, the upper one first, the lower one its exact mirror image.
  std::vector<std::complex<long double>> roots;
  /// Certified bound on max_i |root_i - exact_i| / |exact_i| (before rounding to double).
  double relative_error_bound = 0.0;
  int sweeps = 0;  ///< Ehrlich-Aberth sweeps, long double and extended phases together
};

/// Roots of P_{n,m} (n >= 1, m >= 0): double companion eigenvalues (Eigen, of P(rho y) with
/// rho the geometric mean root modulus) as starting values, Ehrlich-Aberth iteration (Newton's
/// method with implicit deflation, so two approximations cannot settle on one root) first in
/// long double on all roots, then in extended precision on the extended-precision coefficients
/// for the real roots and the upper half plane only, the lower half mirrored (conjugate pairs
/// exact), and an inclusion test that certifies one exact root near each computed one:
///   W_i = P(z_i) / (c_n prod_{j != i} (z_i - z_j))   (Weierstrass correction),
/// with |P(z_i)| bounded above by the computed value plus the rounding bound of the evaluation
/// and of the coefficients; by Rouche's theorem on 1 + sum_j W_j / (z - z_j) one exact root lies
/// within |W_i| + r_i of z_i, r_i = |W_i| s_i / (1 - s_i), s_i = sum_{j!=i} |W_j| / (d_ij -
/// 2|W_i|), and disjoint disks make these roots distinct. Throws NumericalError when the disks are
/// not disjoint (the roots could not be certified at all). Measured: every P_{n,m} with n, m <= 40
/// certifies, the worst bound 2.1e-11 (P_{40,40}); 3e-17 at n = m = 30.
PadeRoots CertifiedPadeRoots(int n, int m);

/// Largest y = omega T up to which the [m/n] approximant R(x) = P_{m,n}(-x) / P_{n,m}(x) keeps
///   |arg(R(j y) e^{j y})| <= bound_rad   and, when m != n,   ||R(j y)| - 1| <= bound_rad.
/// R(j y) is evaluated in extended precision (real Horner in -y^2 on the even and odd
/// coefficients), e^{jy} and the argument in long double: the phase error is accurate to about
/// 1e-18 rad up to order 40, although double-precision coefficients of order 30 would evaluate
/// it only to about 1e-7 rad near the band edge. The first y where the criterion fails is found
/// by a geometric scan (factor 1.05 from y = 0.01, downwards first if it already fails there),
/// then bisected to tol::kPadeBandRelative. Throws NumericalError when no edge is found in
/// [1e-250, 1e7].
double AccurateBandX(int m, int n, double bound_rad);

/// Unit roundoff of the extended type (2^-113 for __float128, 2^-64 for x87 long double).
double ExtendedUnitRoundoff();

}  // namespace locus::detail
