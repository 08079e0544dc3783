// The Nyquist count of margins.hpp, from the certified phase crossovers (crossing_search.hpp)
// and the tail certificates (loop_factors.hpp). Ray (-inf, -1) crossing rules, counterclockwise
// positive, with sigma0 / sigma_inf the certified sign of arg L - arg L(j0+) near 0 and of
// arg L - arg L(j inf) near inf:
//   interior crossing at 0 < w < inf with |L| > 1:  2 * direction (w and its mirror -w);
//   axis pole of order m at w_k > 0: the indentation maps to a large clockwise arc whose phase
//     sweeps from phi(w_k-) down to phi(w_k-) - m pi: -2 per level strictly inside;
//   poles at the origin (order m0): a clockwise arc from arg L(j0+) + m0 pi down to arg L(j0+):
//     -1 per level strictly inside, and -1 per level at an end when sigma0 < 0;
//   L(0) finite with L(0) < -1: +1 when sigma0 > 0, -1 when sigma0 < 0;
//   biproper rational loop with L(inf) < -1: -1 when sigma_inf > 0, +1 when sigma_inf < 0.
// N (clockwise) = -sum; Z = N + P.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "crossing_search.hpp"
#include "locus/frequency/margins.hpp"
#include "loop_factors.hpp"

namespace locus::detail {

struct NyquistInput {
  const LoopFactors* factors = nullptr;
  double reduced_dc_log_gain = 0.0;  ///< ln|L0|
  std::vector<Crossing> phase;       ///< every phase crossing found in [lo, hi]
  std::vector<std::pair<double, double>> phase_on_level;
  double lo_rad_s = 0.0;  ///< searched interval
  double hi_rad_s = 0.0;
  /// Why the phase-crossing search did not cover [lo, hi] completely (the verdict is then
  /// undecided, for this reason); empty when it did.
  std::string search_incomplete;
  LowTail low;
  HighTail high;
};

/// Below this the tails are certified free of ray crossings (0 when not certified).
double RayFreeBelow(const LowTail& low);
/// Above this (inf when not certified).
double RayFreeAbove(const LoopFactors& f, const HighTail& high);

NyquistCount CountEncirclements(const NyquistInput& in);

}  // namespace locus::detail
