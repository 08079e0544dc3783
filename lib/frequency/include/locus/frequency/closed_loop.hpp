// Closed-loop frequency quantities of the unity negative-feedback loop around L(s) (exact delay):
//
//   S = 1/(1 + L)  (sensitivity),  T = L/(1 + L)  (complementary sensitivity),
//   Ms = max_w |S(jw)|, Mt = max_w |T(jw)|, stability margin min_w |1 + L(jw)| = 1/Ms
//   (python-control's stability_margins `sm`), the closed-loop bandwidth and the DC gains.
//
// Method. S and T are evaluated from L(jw) itself (a response function: never N/(D + N) with the
// delay factored out, which is wrong for a delay inside the loop). The grid is the Bode grid of L
// (frequency.hpp: resonance and crossover points, phase and magnitude steps bounded), bisected in
// ln w while the phase step of 1 + L exceeds tol::kClosedLoopMaxPhaseStepDeg or its magnitude step
// tol::kClosedLoopMaxMagnitudeStepDb: a near-encirclement of -1 (a sharp peak of |S|) is resolved.
// Every local maximum of |F| on that grid within tol::kPeakCandidateRatio of the largest is a
// bracket of d ln|F| / d ln w = Im(L'(jw) / ((1 + L)^2 F)) w (L' = dL/ds: exact for a transfer
// function, a central difference of step tol::kResponseDerivativeStep for a response function),
// whose zero is found by Brent's method to tol::kPeakLogFrequencyTol in ln w; the largest refined
// value is the peak. A bracket that does not converge is reported (converged = false).
// The peak at the ends: when |F| still rises at the bottom of the range and L(0) is known, the
// value at w = 0 (L(0) infinite: S(0) = 0, T(0) = 1) is taken if it is at least the grid maximum
// (omega 0, where "dc"); likewise at the top with lim L(jw) (strictly proper: 0; biproper without
// delay: the leading-coefficient ratio) as w -> inf (omega +inf, JSON null, where "infinity").
// Otherwise the end point of the range is reported with where "range_low" / "range_high".
//
// Bandwidth: MATLAB's `bandwidth` convention, the first frequency at which |T(jw)| drops below
// its DC value |T(0)| times 10^(-3/20) (-3 dB, 0.70795), found on the grid from w = 0 up and
// refined by Brent's zero to tol::kPeakLogFrequencyTol in ln w; searched up to
// tol::kBandwidthExtraDecades above the range. Undefined (NaN, a note) when T(0) is 0 or infinite;
// +inf when |T| stays above the level (a biproper loop).
//
// An unstable closed loop. S and T then have no H-infinity norm (it is infinite); the numbers are
// still the peaks of |S(jw)| and |T(jw)| on the j omega axis, as python-control's `sm` and
// MATLAB's `bandwidth` compute them from the frequency response, and a note says that they are
// not robustness measures (1/Ms is then not a distance to instability). `closed_loop_stable` in
// the options (the Nyquist verdict of margins.hpp) decides which is said.
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "locus/core/transfer_function.hpp"
#include "locus/frequency/frequency.hpp"
#include "locus/frequency/response_function.hpp"

namespace locus {

struct ClosedLoopOptions {
  /// Range of the search; both <= 0: the default range of the loop (DefaultFrequencyRange, or
  /// ResponseFunction::DefaultRange).
  double omega_min_rad_s = 0.0;
  double omega_max_rad_s = 0.0;
  /// The closed-loop verdict (margins.hpp), empty when undecided: says how the peaks are read.
  std::optional<bool> closed_loop_stable;
  bool IsValid(std::string* why) const;
};

/// The largest |F(jw)| over frequency and where it is.
struct FrequencyPeak {
  double value = std::numeric_limits<double>::quiet_NaN();
  double omega_rad_s = std::numeric_limits<double>::quiet_NaN();  ///< 0 at DC, +inf at infinity
  /// "interior" (a refined local maximum), "dc", "infinity", "range_low", "range_high".
  std::string where;
  bool converged = true;  ///< the refinement met tol::kPeakLogFrequencyTol
};

struct ClosedLoopFrequencyReport {
  FrequencyRange range;  ///< searched
  int grid_points = 0;
  FrequencyPeak sensitivity;                                           ///< Ms = max |S(jw)|
  FrequencyPeak complementary;                                         ///< Mt = max |T(jw)|
  double stability_margin = std::numeric_limits<double>::quiet_NaN();  ///< min |1 + L| = 1/Ms
  double stability_margin_omega_rad_s = std::numeric_limits<double>::quiet_NaN();
  /// -3 dB of T relative to |T(0)| (see the header comment); NaN undefined, +inf never drops.
  double bandwidth_rad_s = std::numeric_limits<double>::quiet_NaN();
  bool bandwidth_converged = true;
  /// L(0) and T(0) = L(0)/(1 + L(0)), real; L(0) is +-inf with a pole at s = 0 (T(0) = 1 then).
  double dc_gain_open_loop = std::numeric_limits<double>::quiet_NaN();
  double dc_gain_closed_loop = std::numeric_limits<double>::quiet_NaN();
  std::optional<bool> closed_loop_stable;  ///< as given in the options
  std::vector<std::string> notes;
};

/// Throws InputError for invalid options (naming the field), NumericalError when the roots of N or
/// D cannot be computed. Non-convergence is reported in the result.
ClosedLoopFrequencyReport ClosedLoopFrequency(const TransferFunction& loop,
                                              const ClosedLoopOptions& options = {});
ClosedLoopFrequencyReport ClosedLoopFrequency(const ResponseFunction& loop,
                                              const ClosedLoopOptions& options = {});

enum class ClosedLoopKind {
  kComplementary,  ///< T = L/(1 + L)
  kSensitivity,    ///< S = 1/(1 + L)
};

/// T or S of the unity negative-feedback loop around `loop` as a response function (evaluated
/// from L(jw) with the exact delay), for the response-based Bode of frequency.hpp. Its default
/// range is the loop's; its delay is reported as 0 (the delay is inside the loop). Throws
/// NumericalError when the roots of N or D cannot be computed.
std::unique_ptr<ResponseFunction> ClosedLoopResponse(const TransferFunction& loop,
                                                     ClosedLoopKind kind);

}  // namespace locus
