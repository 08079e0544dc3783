// Time responses of a SISO loop L(s) = N(s)/D(s) e^(-sT), open or closed by unity negative
// feedback (y = L e, e = r - y), with the delay exact: the step, the impulse, the response to a
// sampled input, and MATLAB's stepinfo.
//
// Method (lib/sim/src/loop_chain.hpp states it in full).
//   * Open loop, or closed loop without delay (T(s) = N/(D + N), rational): a realisation of the
//     rational system (cascade of first- and second-order sections from its poles and zeros)
//     sampled by the exact zero-order hold (step: the input is constant) or first-order hold
//     (sampled input: linear between samples); the open loop's delay shifts the response
//     (y(t) = 0 for t < T): no discretisation error at the sample instants.
//   * Closed loop with a delay: a delay differential equation. The step h is chosen with T = m h
//     (m whole steps) and the method of steps is written as one linear system of "levels"
//     x(t - kT), k = 0..J, whose one-step propagator exp(h M) is exact: again no discretisation
//     error at the sample instants, whatever h, so the answer does not depend on the step.
//   Error bound: the samples are exact up to rounding: the matrix exponential's (Eigen's Pade
//   scaling and squaring, backward error of order eps |h M|), the dropped history levels'
//   (below tol::kSimChainNegligible relative per step), and their accumulation over the steps;
//   the tests find at most 1e-12 times the peak against closed forms and mpmath.
//   Between samples (stepinfo's refinement) the exact state is exp(tau M) x(t_i), evaluated by a
//   Taylor series to rounding.
//
// Conventions. Zero initial state, r = 0 for t < 0. Where the response jumps (a biproper loop,
// at t = 0 or at multiples of T), a sample is the right limit. The impulse response is the
// regular part of the derivative of the step response: the Dirac impulses of a biproper loop
// (weight D at t = T, open loop; D (-D)^(k-1) at t = kT, closed loop) are not in the samples and
// a note gives them.
//
// Throws InputError (invalid options, an improper or algebraic loop, naming the input),
// NumericalError (roots that do not converge, a non-finite exponential, a chain too long).
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "locus/core/transfer_function.hpp"

namespace locus::sim {

struct TimeResponseOptions {
  double duration_s = 10.0;  ///< the response covers [0, duration_s], > 0
  /// Sample step; <= 0: automatic (tol::kSimAutoSamples, tol::kSimAutoModeFraction). With a
  /// delay in a closed loop the step used is T / ceil(T / step_s) (a whole number per delay).
  double step_s = 0.0;
  bool closed_loop = false;  ///< unity negative feedback around the loop
  /// The steady state (final value) of the response, for stepinfo: the caller's, who knows
  /// whether the loop is stable (for a delay loop that is a Nyquist verdict). Empty: the
  /// response does not settle (unstable, or a pole at 0 in an open loop); the quantities that
  /// need it are then NaN.
  std::optional<double> steady_state{};
  bool IsValid(std::string* why) const;
};

/// MATLAB's stepinfo with y_initial = 0 and y_final = steady_state (NaN: undefined).
///   rise_time_s      first instant y reaches 90 % of y_final minus the first it reaches 10 %
///   settling_time_s  the last instant |y - y_final| = 2 % |y_final| (y stays within that band
///                    afterwards up to the end of the run; NaN when y is outside at the end)
///   overshoot_pct    100 (max(y/sign) - |y_final|) / |y_final|, at least 0
///   undershoot_pct   100 max(-y/sign) / |y_final|, at least 0 (sign = sign of y_final)
///   peak             max |y|, at peak_time_s
/// Every instant is refined on the exact response between samples (a root of y - level, of
/// |y - y_final| - band, of y' for an interior peak), not the nearest sample. MATLAB's newer
/// SettlingTimeThreshold is relative to max |y - y_final|; the band here is 2 % of |y_final|
/// (the classic definition; the two agree when |y - y_final| <= |y_final|, i.e. no undershoot).
struct StepInfo {
  double steady_state = std::numeric_limits<double>::quiet_NaN();
  double rise_time_s = std::numeric_limits<double>::quiet_NaN();
  double settling_time_s = std::numeric_limits<double>::quiet_NaN();
  double overshoot_pct = std::numeric_limits<double>::quiet_NaN();
  double undershoot_pct = std::numeric_limits<double>::quiet_NaN();
  double peak = std::numeric_limits<double>::quiet_NaN();
  double peak_time_s = std::numeric_limits<double>::quiet_NaN();
};

struct TimeResponse {
  std::vector<double> time_s;    ///< 0 = t_0 < ... < t_last = duration_s (grid i h, then the end)
  std::vector<double> input;     ///< r at time_s (the step's 1, the sampled input; impulse: 0)
  std::vector<double> response;  ///< y at time_s
  double step_s = 0.0;           ///< h
  int delay_steps = 0;           ///< T / h for a delay on the grid (0: no delay or off-grid)
  int history_levels = 0;        ///< delay levels kept by the closed-loop chain (0: none)
  std::string method;            ///< one line: how the samples were computed
  StepInfo info;                 ///< step and impulse (peak, steady state) responses
  std::vector<std::string> notes;
};

/// Step response of `loop` (open, or closed as options.closed_loop says), with stepinfo.
TimeResponse StepResponse(const TransferFunction& loop, const TimeResponseOptions& options);

/// Impulse response (regular part, see above); info has peak, peak_time_s and steady_state
/// (0 for a settling response: pass steady_state = 0 then).
TimeResponse ImpulseResponse(const TransferFunction& loop, const TimeResponseOptions& options);

/// A sampled input r(t): uniform time steps from time_s[0] = 0, linear between samples (a
/// first-order hold), r = 0 before 0.
struct SampledInput {
  std::vector<double> time_s;
  std::vector<double> value;
};

/// A CSV file with the header `time_s,u` and at least two rows; the times start at 0 and are
/// uniformly spaced (tol::kSimUniformStep). Throws InputError naming the file, line and text.
SampledInput LoadSampledInputCsv(const std::string& path);
SampledInput ParseSampledInputCsv(const std::string& text, const std::string& name);

/// Response to `input` over its times (options.duration_s and step_s are ignored: the grid is
/// the input's). With a delay in a closed loop T must be a whole number of input steps
/// (InputError naming "--input" otherwise: resample the input); an open loop's delay may be any.
TimeResponse InputResponse(const TransferFunction& loop, const SampledInput& input,
                           const TimeResponseOptions& options);

}  // namespace locus::sim
