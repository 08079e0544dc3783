// A posteriori error bounds of computed polynomial roots: what the roots actually achieved,
// independent of how they were computed (issue 24: an accuracy statement must bound the error).
//
// For a computed root z of multiplicity m of p (degree n), the Taylor coefficients
// c_k = p^(k)(z) / k! are evaluated in long double (64-bit significand) with a running error
// bound e_k of that evaluation. Pellet's theorem: when, for some rho > 0,
//     (|c_m| - e_m) rho^m  >  sum over k != m of (|c_k| + e_k) rho^k,
// the disk |s - z| <= rho holds exactly m roots of p (the polynomial as given, its double
// coefficients exact). The smallest such rho found on a 5 % geometric scan is the bound. It is
// rigorous up to the rounding of the scan itself, and it is not an estimate: a root the
// iteration put in the wrong place (two roots merged into a false double root) gets a large
// bound or none.
#pragma once

#include <vector>

#include "locus/core/polynomial.hpp"

namespace locus {

/// Highest degree RootErrorBound works on (O(n^2) a root): above it the bound is not computed.
inline constexpr int kRootBoundMaxDegree = 200;

/// rho of the file comment for the root z of multiplicity m of p: the disk |s - z| <= rho holds
/// exactly m roots. +inf when no rho up to 1e3 (1 + |z|) satisfies Pellet's inequality (z is
/// not within a certifiable distance of m roots); NaN when p's degree exceeds
/// kRootBoundMaxDegree or m is not from 1 to the degree.
double RootErrorBound(const Polynomial& p, Complex z, int multiplicity);

/// The bounds of every computed root of p, relative to the root's modulus (absolute for a root
/// at 0, which is exact when it comes from trailing zero coefficients).
struct RootsVerification {
  std::vector<double> relative_bounds;  ///< one per RootsResult::roots entry
  double worst_relative_bound = 0.0;    ///< the largest; +inf when one is unbounded
  bool checked = true;                  ///< false above kRootBoundMaxDegree (no bounds)
};
RootsVerification VerifyRoots(const Polynomial& p, const RootsResult& roots);

}  // namespace locus
