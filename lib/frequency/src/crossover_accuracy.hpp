// A first-order bound on the relative error of a crossover frequency from the rounding of the
// loop's coefficients and of their evaluation at j omega (margins.hpp states the claim it checks,
// tol::kCrossoverRelTol).
#pragma once

#include "locus/core/transfer_function.hpp"

namespace locus::detail {

/// Bound on the error of ln L(j w) (real part: ln|L|, imaginary part: arg L, in rad) from the
/// coefficients of N and D (each with up to deg rounding steps of its expansion, coefficients of
/// s^k highest power first in the user's product) and Horner's evaluation (2 deg + 2 steps):
/// e(w) = sum over p in {N, D} of (3 deg p + 2) u sum_k |p_k| w^k / |p(j w)|, u = 2^-53.
/// +inf where N(j w) or D(j w) is 0.
double LogResponseErrorBound(const TransferFunction& loop, double w_rad_s);

/// Relative error bound of a crossover at w of ln|L| (gain = true) or of arg L: e(w) divided by
/// the slope |d/d ln w| of that function there (s L'/L at s = j w, with the delay's -s T), plus
/// the root finder's tol::kCrossoverRelTol. First order in e: +inf when the slope is 0 (a
/// tangent crossing) or e(w) is not small (>= 0.1), where the bound says nothing.
double CrossoverRelErrorBound(const TransferFunction& loop, double w_rad_s, bool gain);

}  // namespace locus::detail
