// Accepting computed roots by their distance to roots known by construction (shared by the core,
// frequency and root-locus tests).
#pragma once

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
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

/// q_0 .. q_{n-1} of the monic polynomial with these roots (expanded in long double; the
/// roots closed under conjugation, so the coefficients are real).
inline std::vector<double> MonicFromRoots(const std::vector<std::complex<double>>& roots) {
  std::vector<std::complex<long double>> c{1.0L};
  for (const std::complex<double>& r : roots) {
    std::vector<std::complex<long double>> next(c.size() + 1, 0.0L);
    for (std::size_t k = 0; k < c.size(); ++k) {
      next[k + 1] += c[k];
      next[k] -= c[k] * std::complex<long double>(r.real(), r.imag());
    }
    c = next;
  }
  std::vector<double> q;
  for (std::size_t k = 0; k + 1 < c.size(); ++k) q.push_back(static_cast<double>(c[k].real()));
  return q;
}

/// The distance from z to the nearest of `roots` (infinity when there are none).
inline double Nearest(std::complex<double> z, const std::vector<std::complex<double>>& roots) {
  double d = INFINITY;
  for (const std::complex<double>& r : roots) d = std::min(d, std::abs(z - r));
  return d;
}

}  // namespace locus::testing
