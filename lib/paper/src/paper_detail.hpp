// Helpers shared by the paper-study sources (lib/paper/src/paper_*.cpp); not installed.
#pragma once

#include <functional>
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
/// What BrentZero found.
struct RootResult {
  double x = 0.0;
  double fx = 0.0;
  int evaluations = 0;
  bool converged = false;
};
/// Root of f in [a, b] given fa = f(a), fb = f(b) of opposite signs (or one of them zero), by
/// Brent's method (Algorithms for Minimization without Derivatives, 1973, ch. 4: bisection
/// safeguarding inverse quadratic and secant steps). Stops when the bracket is below
/// 4 eps |x| + xtol, or after max_evaluations (converged = false).
RootResult BrentZero(const std::function<double(double)>& f, double a, double b, double fa,
                     double fb, double xtol, int max_evaluations = 200);
/// Minimiser of f on [a, b] (Brent's localmin), stopping at relative width tol;
/// *evaluations is incremented per call of f.
double GoldenMinimize(const std::function<double(double)>& f, double a, double b, double tol,
                      int* evaluations);

}  // namespace locus::pilot::detail
