// Disk margins of the unity negative-feedback loop around a SISO L(s) (exact delay), as
// python-control's disk_margins and MATLAB's diskmargin define them (P. Seiler, A. Packard,
// P. Gahinet, "An introduction to disk margins", IEEE Control Systems Magazine 40(5), 2020):
//
//   the loop stays stable for every gain f in the disk
//     D(alpha, sigma) = { (1 + (1 - sigma)/2 delta) / (1 - (1 + sigma)/2 delta) : |delta| < alpha }
//   multiplying L, up to alpha = alpha_min = 1 / max_w |S(jw) + (sigma - 1)/2|, S = 1/(1 + L).
//
// sigma is the skew: 0 balanced (|(S - T)/2|, the symmetric disk), 1 the S-based disk
// (alpha = 1/Ms), -1 the T-based disk (alpha = 1/Mt); any finite sigma is accepted.
// alpha(w) = 1/|S(jw) + (sigma - 1)/2| is the frequency-wise margin (the `diskmargin` curve, and
// python-control's returnall=True); its minimum is found as the peak of |S + (sigma - 1)/2| by the
// search of closed_loop.hpp (grid refined around 1 + L, the zero of d ln|F| / d ln w by Brent's
// method).
//
// From alpha, with a = (1 - sigma)/2, b = (1 + sigma)/2 (closed forms, derived in
// disk_margins.cpp):
//   gain margin [lo, hi]: lo = (1 - a alpha)/(1 + b alpha) when a alpha < 1, else 0;
//                         hi = (1 + a alpha)/(1 - b alpha) when b alpha < 1, else +inf;
//   phase margin: the largest theta with e^(j theta) in the disk,
//     cos theta = (2 - alpha^2 (a^2 + b^2)) / (2 + 2 alpha^2 a b)
//     (python-control's (1 + lo hi)/(lo + hi)), 180 deg when alpha |sigma| >= 2 (the whole unit
//     circle is in the disk).
// For sigma = 0 that is lo = (2 - alpha)/(2 + alpha), hi = 1/lo, theta = 2 atan(alpha/2).
// python-control reports one gain margin, min(1/lo, hi) in dB; MATLAB and locus the interval.
//
// An unstable closed loop (the nominal loop is outside the disk): as MATLAB's diskmargin, alpha 0,
// gain margin [1, 1], phase margin 0, no frequency; a note gives the minimum of alpha(w) on the
// axis, which then means nothing. Undecided stability: the values are computed and a note says
// they hold only if the closed loop is stable.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "locus/core/transfer_function.hpp"
#include "locus/frequency/frequency.hpp"
#include "locus/frequency/response_function.hpp"

namespace locus {

/// The margins a disk of size alpha and skew sigma guarantees (the closed forms above).
struct DiskMarginValues {
  double alpha = 0.0;
  double gain_lo = 1.0;  ///< >= 0
  double gain_hi = 1.0;  ///< may be +inf
  double gain_lo_db = 0.0;
  double gain_hi_db = 0.0;
  double phase_deg = 0.0;  ///< in [0, 180]
};
DiskMarginValues DiskMarginFromAlpha(double alpha, double skew);

struct DiskMarginOptions {
  double skew = 0.0;  ///< sigma, finite
  /// Range of the search; both <= 0: the default range of the loop.
  double omega_min_rad_s = 0.0;
  double omega_max_rad_s = 0.0;
  /// The closed-loop verdict (margins.hpp); empty when undecided.
  std::optional<bool> closed_loop_stable;
  bool IsValid(std::string* why) const;
};

struct DiskMarginReport {
  double skew = 0.0;
  DiskMarginValues margin;                                        ///< at alpha_min
  double omega_rad_s = std::numeric_limits<double>::quiet_NaN();  ///< 0 DC, +inf infinity
  std::string where;      ///< as FrequencyPeak::where (closed_loop.hpp), "" when unstable
  bool converged = true;  ///< the refinement met tol::kPeakLogFrequencyTol
  FrequencyRange range;   ///< searched
  std::optional<bool> closed_loop_stable;
  /// alpha(w) and its margins at every search frequency (ascending).
  std::vector<double> curve_omega_rad_s;
  std::vector<DiskMarginValues> curve;
  std::vector<std::string> notes;
};

/// Throws InputError for invalid options (naming the field), NumericalError when the roots of N or
/// D cannot be computed.
DiskMarginReport DiskMargins(const TransferFunction& loop, const DiskMarginOptions& options = {});
DiskMarginReport DiskMargins(const ResponseFunction& loop, const DiskMarginOptions& options = {});

}  // namespace locus
