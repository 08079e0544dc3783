// Accepting computed roots by their distance to roots known by construction (shared by the core,
// frequency and root-locus tests).
#pragma once

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

namespace locus::testing {

/// The largest, over the wanted roots, of the relative distance |got - want| / |want| to the
/// nearest computed root (every wanted root nonzero).
inline double WorstRelativeDistance(const std::vector<std::complex<double>>& want,
                                    const std::vector<std::complex<double>>& got) {
  double worst = 0.0;
  for (const std::complex<double>& w : want) {
    double best = INFINITY;
    for (const std::complex<double>& g : got) best = std::min(best, std::abs(g - w) / std::abs(w));
    worst = std::max(worst, best);
  }
  return worst;
}

/// The distance from z to the nearest of `roots` (infinity when there are none).
inline double Nearest(std::complex<double> z, const std::vector<std::complex<double>>& roots) {
  double d = INFINITY;
  for (const std::complex<double>& r : roots) d = std::min(d, std::abs(z - r));
  return d;
}

}  // namespace locus::testing
