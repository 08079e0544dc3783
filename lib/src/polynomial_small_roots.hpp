// Closed-form roots of polynomials of degree 1 and 2 (detail of Polynomial::Roots and
// Polynomial::RootsFromFactors; polynomial_factor_roots.cpp).
#pragma once

#include <complex>
#include <vector>

#include "locus/polynomial.hpp"

namespace locus::detail {

/// The two roots of a0 + a1 s + a2 s^2 (a0 != 0): the larger from the cancellation-free formula,
/// the smaller from the product of the roots. False when the scaled coefficients overflow.
bool QuadraticRoots(double a0, double a1, double a2, std::complex<double> z[2]);
/// Roots of a (ascending coefficients, degree 1 or 2, no zero root) when they are simple, well
/// separated and plainly within range, with Polynomial::Roots' acceptance figures, into *out
/// (whose roots vector is reused: cleared, not reallocated). False leaves the case to the
/// general path.
bool SmallRoots(const std::vector<double>& a, const RootsOptions& o, RootsResult* out);

}  // namespace locus::detail
