// Helpers shared by the paper-study sources (lib/paper/src/paper_*.cpp); not installed.
#pragma once

#include <vector>

#include "locus/delay/delay_sum.hpp"

namespace locus::pilot::detail {

/// arg y(j omega) at each omega (ascending), continuous from start_rad_s (< omega[0]) where it
/// starts on the principal branch. Radians.
std::vector<double> UnwrappedPhase(const DelaySum& y, const std::vector<double>& omega,
                                   double start_rad_s);
/// d ln|y(j omega)| / d ln omega by a central difference (step 1e-4 in ln omega).
double LogMagnitudeSlope(const DelaySum& y, double omega_rad_s);
/// n >= 2 log-spaced frequencies from lo to hi (both included).
std::vector<double> LogSpaced(double lo, double hi, int n);

}  // namespace locus::pilot::detail
