// Frequency-response data (FRD): an open loop L(j w) known only at given frequencies (measured
// describing functions, a peer tool's output), and its Bode, Nyquist and Nichols curves, margins
// and closed-loop peaks. No model is fitted or invented: the curves are the given points, and
// everything between two points comes from one interpolant.
//
// Interpolation ("interpolated FRD"). Between two given points w_i < w_(i+1), with
// t = ln(w / w_i) / ln(w_(i+1) / w_i) in [0, 1], the magnitude in dB and the unwrapped phase in
// degrees are linear in t (in ln w):
//   dB(w) = (1 - t) dB_i + t dB_(i+1),   phase(w) = (1 - t) phase_i + t phase_(i+1).
// Nothing is extrapolated: no frequency outside [w_first, w_last] is ever evaluated.
// Error: for a smooth L, a crossover of the interpolant lies within
//   |d ln w| <= (h^2 / 8) max |f''| / |f'|   (to leading order, h = ln(w_(i+1) / w_i))
// of the true one, f = dB (gain crossover) or phase (phase crossover) as functions of ln w, and
// the margin read there is off by |f'_other| |d ln w| plus the interpolation error of the other
// curve, (h^2 / 8) max |f''_other|: second order in the grid step (tests/frequency/frd_test.cpp
// checks the O(h^2) rate and the bound against a closed form).
//
// Phase. FrdFromPolar and FrdFromComplex unwrap the phase along the rows: each step between
// neighbours is taken as its principal value in (-180, 180] deg (the first row keeps its phase as
// given, or its principal value for re, im). The data must therefore be dense enough that the
// true phase moves less than 180 deg between rows; a given phase that is already continuous is
// kept exactly.
//
// Margins (FrdMargins). Every gain crossover (dB = 0) and phase crossover (phase = -180 + 360 k
// deg, any integer k) of the interpolant, found in closed form on each interval (both are linear
// in t), with the phase margin, delay margin and gain margin of margins.hpp, the headline values
// chosen as MATLAB's margin does (margins.hpp). A point that lies exactly on a level is one
// crossover.
// Closed-loop stability (Nyquist, Z = N + P) needs what the data cannot show:
//   * P, the open-loop right-half-plane poles: open_loop_rhp_poles, given by the user;
//   * the low end settled: the slope of dB over the two lowest points within tol::kFrdLowSlope
//     (in units of 20 dB/decade) of -20 q dB/decade for an integer q >= 0 (q poles at s = 0),
//     the phase at the lowest point within tol::kFrdLowPhaseDeg of -q 90 deg (mod 180 deg), and
//     arg(1 + L) there within 30 deg of its limit as w -> 0;
//   * the high end: |L| < 1 at the highest point and not rising over the last interval; the
//     count then assumes |L| stays below 1 above it (strictly proper, rolling off), which the
//     report states.
// Otherwise the verdict is undecided and the reason says which requirement failed. N is the
// winding of 1 + L along the interpolant (each interval bisected in ln w until every step of
// arg(1 + L) is below tol::kFrdMaxWindingStepDeg), doubled for w < 0, plus the indentation
// -q 180 deg around s = 0 and the closure from the top point to L = 0.
//
// Closed-loop peaks (FrdClosedLoop). Ms = max |S|, Mt = max |T| and the disk margin
// alpha = 1 / max |S + (sigma - 1)/2| of disk_margins.hpp, on the interpolant: every interval
// sampled at tol::kFrdPeakSamplesPerInterval points, the largest sample refined by golden-section
// search in ln w over its two neighbouring samples (assumes one maximum there). A peak at the
// first or last point is reported with where "range_low" / "range_high" (the true peak may lie
// beyond the data). The bandwidth and the DC gains need T(0) and L(0), which data at w > 0 do not
// give: they are not computed (NaN, a note says why).
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "locus/core/transfer_function.hpp"
#include "locus/frequency/closed_loop.hpp"
#include "locus/frequency/disk_margins.hpp"
#include "locus/frequency/frequency.hpp"
#include "locus/frequency/frequency_curves.hpp"
#include "locus/frequency/margins.hpp"

namespace locus {

struct FrequencyResponseData {
  std::vector<double> omega_rad_s;         ///< > 0, strictly increasing, at least 2 points
  std::vector<double> magnitude_db;        ///< 20 log10 |L(j w)|, finite
  std::vector<double> phase_deg;           ///< unwrapped along the rows (see the header comment)
  std::vector<Complex> response;           ///< L(j w) itself (as given for re, im; else from polar)
  std::string name;                        ///< how reports name the data ("loop.csv, column x")
  std::optional<int> open_loop_rhp_poles;  ///< P, when the user states it

  std::size_t Size() const { return omega_rad_s.size(); }
  /// The interpolant (header comment) at w in [omega_rad_s.front(), omega_rad_s.back()]; w
  /// outside is a broken invariant (never extrapolated).
  Complex At(double omega_rad_s_value) const;
  /// Its magnitude in dB and phase in degrees.
  std::pair<double, double> PolarAt(double omega_rad_s_value) const;
};

/// Empty when `d` is well formed (sizes agree, at least 2 points, w > 0 strictly increasing,
/// every number finite); otherwise what is wrong, naming the 0-based row.
std::string FrdProblem(const FrequencyResponseData& d);

/// Data from magnitudes in dB and phases in degrees (the phase unwrapped as the header comment
/// says). Throws InputError{input = name} when FrdProblem finds a problem.
FrequencyResponseData FrdFromPolar(std::vector<double> omega_rad_s,
                                   std::vector<double> magnitude_db,
                                   const std::vector<double>& phase_deg, std::string name);
/// Data from L(j w) = re + j im (no value may be 0).
FrequencyResponseData FrdFromComplex(std::vector<double> omega_rad_s,
                                     const std::vector<Complex>& response, std::string name);

/// The given points with lo <= w <= hi (both <= 0: all of them); InputError when the range holds
/// no point or is outside the data. range.rule says "the data" or "given".
BodeData FrdBode(const FrequencyResponseData& d, double lo_rad_s = 0.0, double hi_rad_s = 0.0);
NyquistData FrdNyquist(const FrequencyResponseData& d, double lo_rad_s = 0.0,
                       double hi_rad_s = 0.0);

/// T = L/(1 + L) or S = 1/(1 + L) at the given points, as data (named "T of ..." / "S of ...").
/// InputError when 1 + L is 0 at a point.
FrequencyResponseData FrdClosedLoopData(const FrequencyResponseData& d, ClosedLoopKind kind);

struct FrdMarginOptions {
  /// Range of the listed crossovers, inside the data; both <= 0: all of the data. The Nyquist
  /// count always uses all of the data.
  double omega_min_rad_s = 0.0;
  double omega_max_rad_s = 0.0;
};

/// The margins of the header comment, in the MarginReport of margins.hpp: delay_model "data",
/// delay_s 0 (a delay is in the data), closed_loop_poles not computed, notes with the method and
/// the assumptions. Throws InputError for a range outside the data.
MarginReport FrdMargins(const FrequencyResponseData& d, const FrdMarginOptions& options = {});

/// Ms, Mt, the stability margin and the disk margin of skew `skew` on the interpolant over the
/// whole data, read with `closed_loop_stable` (FrdMargins' verdict) as closed_loop.hpp and
/// disk_margins.hpp read theirs; bandwidth and DC gains NaN with a note.
std::pair<ClosedLoopFrequencyReport, DiskMarginReport> FrdClosedLoop(
    const FrequencyResponseData& d, double skew, std::optional<bool> closed_loop_stable);

}  // namespace locus
