// The closed-loop poles of the unity negative-feedback loop around L(s) = N(s)/D(s) e^(-sT):
// the roots of D(s) + N(s) e^(-sT) (`locus damp --closed-loop`, `locus pzmap --gain`).
//
//   * No delay: every root of the polynomial D + N (Aberth, locus/core/polynomial.hpp).
//   * A delay: infinitely many roots. Those listed are the exact roots found by Newton's method
//     on the quasi-polynomial (quasi_polynomial.hpp) from each closed-loop pole of the [N/N] Pade
//     loop (N = pade_order) whose modulus is inside the approximant's accurate band
//     (pade.hpp: PadeApproximant::band_rad_s); each converged root is kept when it is also inside
//     the band, duplicates (within 1e-8 relative) once. Roots outside the band (the delay's
//     chains of fast, far roots) are not listed, and `band_rad_s` says where the list stops.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "locus/core/transfer_function.hpp"

namespace locus {

struct ClosedLoopPoleList {
  std::vector<Complex> poles;  ///< ascending |p|, conjugate pairs upper first
  int pade_order = 0;          ///< 0: no delay, every pole
  double band_rad_s = std::numeric_limits<double>::infinity();  ///< |p| covered
  std::vector<std::string> notes;
};

/// The closed-loop poles of 1 + L = 0 (see above). Throws InputError for an algebraic loop
/// (D + N identically zero), NumericalError when the polynomial roots do not converge.
ClosedLoopPoleList ClosedLoopPoles(const TransferFunction& loop, int pade_order = 12);

}  // namespace locus
