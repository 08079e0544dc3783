// Fixed-step time-domain simulation of a pilot/vehicle loop (Hess's structural model, Fig. 1,
// closed around a vehicle Y_c), and the describing functions measured from it the way the
// experiments measured them (sum-of-sines command input, Fourier analysis of recorded signals).
//
// The loop, one step k at t_k = k dt (dt the step):
//
//   r_k                     command on the display (sum of sines or a CSV signal)
//   e_k   = r_k - y_k       tracking error
//   e_d   = Y_de(e)         displayed error (Y_de rational, with its delay as a delay line)
//   v_k   = K_e e_d,k                      switch in position 2
//         = K_edot de_d/dt (t_k - tau1)    switch in position 1 (probability P1)
//   u_c,k = v_(k - n0)      central delay tau0 (delay line)
//   u_p   = Y_pn / (1 + Y_pn Y_f Y_m) u_c  inner (proprioceptive) closed loop, strictly proper
//   u_delta = u_p + n_u     pilot output with remnant n_u
//   u_v   = rate_limit(saturate(u_delta))  manipulator limits (optional)
//   y     = Y_c(u_v(t - T_v))              vehicle with its own delay T_v as a delay line
//
// Method.
//   * Every rational block (Y_de, the inner closed loop, the remnant filter, Y_c without its
//     delay) is realised as a dense state space built from its poles and zeros as a cascade of
//     first- and second-order sections (better conditioned than one companion form), and is
//     discretized exactly for an input held over each step (zero-order hold):
//       Phi = exp(A dt),  Gamma = int_0^dt exp(A s) ds B,
//     both from one exponential of [[A, B], [0, 0]] dt (Eigen's MatrixFunctions: scaling and
//     squaring with Pade approximants, Higham 2005). The realisation is private to this unit.
//     The samples of each block's output are then exact for its held input.
//   * The step is checked against the fastest mode: dt * max|lambda| over the poles of every
//     block must be at most SimulationOptions::max_step_mode_product (tol::kSimMaxStepMode), else
//     InputError naming both numbers. Forcing frequencies must be below half the sampling rate.
//   * Delays (tau0, tau1, the vehicle's and the display's) are exact delay lines of an integer
//     number of steps n = round(T / dt); the rounding |T - n dt| <= dt/2 is reported in
//     SimulationResult::delays and in a note when it is not zero.
//   * The error rate de_d/dt (t - tau1) is the central difference (e_d[k-n1+1] - e_d[k-n1-1]) /
//     (2 dt), n1 = round(tau1/dt) >= 1: second order, no added lag (frequency response
//     j sin(omega dt)/dt, relative error <= (omega dt)^2 / 6). With n1 = 0 it is the backward
//     difference (e_d[k] - e_d[k-1]) / dt (half-step lag), and a note says so.
//   * The switch is a two-state Markov process sampled exactly at the steps: with mean dwell
//     time D1 in position 1 and D2 = D1 (1 - P1) / P1 in position 2, the rates are 1/D1 and
//     1/D2, the correlation time tc = 1 / (1/D1 + 1/D2), and per step
//       P(1 -> 2) = (1 - P1)(1 - exp(-dt/tc)),  P(2 -> 1) = P1 (1 - exp(-dt/tc)).
//     Its stationary probability of position 1 is exactly P1; the first position is drawn from
//     it. P1 = 0 and P1 = 1 never switch (and draw nothing).
//   * Remnant: n_u = g H(w), w_k independent N(0, 1) held over each step, H the shaping filter
//     (strictly proper and stable; default 1/(s/10 + 1), a first-order lag at the
//     neuromuscular frequency omega_n = 10 rad/s of Table 1: the project's choice, the paper
//     states none). The gain g makes the stationary variance of n_u equal to rms^2 (the given
//     remnant power), from the discrete Lyapunov equation P = Phi P Phi' + Gamma Gamma'.
//   * Random numbers: std::mt19937_64 seeded with `seed` (its output sequence is fixed by the
//     C++ standard); uniforms u = (x >> 11) 2^-53 in [0, 1) and normals by the Box-Muller
//     transform are implemented here, so results do not depend on the standard library's
//     distributions. Per step the switch draws one uniform (only when 0 < P1 < 1), then the
//     remnant one normal (only when rms > 0).
//   * A run stops early, reported as diverged, when |y|, |u_delta| or |e_d| exceed
//     tol::kSimDivergenceFactor times the forcing's scale (the sum of sine amplitudes, or the
//     largest |value| of a CSV signal, at least 1).
//
// Throws InputError (invalid options or model parts, naming them), NumericalError (poles of a
// block that cannot be computed, a matrix exponential that is not finite).
#pragma once

#include <complex>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "locus/core/transfer_function.hpp"
#include "locus/pilot/scenarios.hpp"
#include "locus/sim/tolerances.hpp"

namespace locus::sim {

// --- Forcing ----------------------------------------------------------------------------------

/// One sine of the command: amplitude * sin(omega t + phase_rad), omega = 2 pi cycles / W with
/// W the measurement window (the last window_steps of the run), so that every component has
/// an integer number of periods in the window and falls exactly on a DFT bin.
struct SineComponent {
  int cycles = 1;          ///< periods in the measurement window, >= 1, distinct
  double amplitude = 1.0;  ///< display units
  double phase_rad = 0.0;
};

/// The default sum of sines, as tracking experiments built it: `components` frequencies
/// log-spaced from omega_min to omega_max, each moved to the nearest unused prime number of
/// cycles in the window (no component is a harmonic of another), amplitude `amplitude` up to
/// `shelf_rad_s` and amplitude * high_ratio above (a "shelf" spectrum), Schroeder phases
/// phase_i = -pi i (i - 1) / components (a low crest factor).
/// Most components of a sum of sines (each is placed among the primes of its band).
inline constexpr int kMaxSumOfSinesComponents = 1000;

struct SumOfSinesDesign {
  int components = 10;
  double omega_min_rad_s = 0.3;
  double omega_max_rad_s = 15.0;
  double shelf_rad_s = 1.5;
  double amplitude = 1.0;
  double high_ratio = 0.1;
  bool IsValid(std::string* why) const;
};

/// The components of `design` for a window of window_s seconds, every one at a prime number of
/// cycles whose frequency bin (2 pi / window_s wide) lies in the bins of [omega_min_rad_s,
/// omega_max_rad_s]: inside the band to within half a bin at its ends. Throws InputError when the
/// design is invalid or the band holds fewer distinct prime cycle counts in the window than
/// `components` (the message starts "components:").
std::vector<SineComponent> DesignSumOfSines(const SumOfSinesDesign& design, double window_s);

/// The command r(t): a sum of sines, or a sampled signal (linearly interpolated between its
/// samples; it must cover the whole run). Exactly one kind is set.
struct Forcing {
  std::vector<SineComponent> sines;
  std::vector<double> signal_time_s;  ///< increasing; a CSV signal when not empty
  std::vector<double> signal_value;
  std::string description;
  bool IsSumOfSines() const { return signal_time_s.empty(); }
};

/// A CSV file with a header line and two columns, time_s,value (time increasing, at least two
/// rows). Throws InputError naming the file and line.
Forcing LoadForcingCsv(const std::string& path);
/// The same from text; `name` stands for the file in messages.
Forcing ParseForcingCsv(const std::string& text, const std::string& name);

// --- Options ----------------------------------------------------------------------------------

struct RemnantOptions {
  double rms = 0.0;  ///< standard deviation of n_u (manipulator units); 0: no remnant
  /// Shaping filter H (strictly proper, stable, no delay); its gain is rescaled (see above).
  TransferFunction filter =
      TransferFunction(Polynomial::Constant(1.0), Polynomial::FromAscending({1.0, 0.1}));
};

struct ManipulatorLimits {
  double saturation = std::numeric_limits<double>::infinity();        ///< |u_v| <= this, > 0
  double rate_limit_per_s = std::numeric_limits<double>::infinity();  ///< |du_v/dt| <= this
};

struct SimulationOptions {
  double duration_s = 110.0;  ///< whole run
  double warmup_s = 10.0;     ///< not measured; the window is the rest of the run
  double step_s = 1e-3;
  std::uint64_t seed = 1;
  double switch_dwell_s = 0.5;  ///< mean dwell time in position 1 (error rate), > 0
  RemnantOptions remnant;
  ManipulatorLimits limits;
  /// Largest dt * max|lambda| accepted; <= 0: tol::kSimMaxStepMode.
  double max_step_mode_product = 0.0;
  /// Called with the fraction done (0..1) about every 1 % of the run; may be empty.
  std::function<void(double)> progress;
  bool IsValid(std::string* why) const;
};

// --- Result -----------------------------------------------------------------------------------

/// A delay realised as a delay line.
struct DelayLine {
  std::string name;  ///< "tau0", "tau1", "vehicle", "display"
  double requested_s = 0.0;
  int steps = 0;
  double realised_s = 0.0;  ///< steps * dt
};

/// Recorded signals, one value per step (the run's steps actually taken).
struct TimeHistory {
  std::vector<double> time_s;
  std::vector<double> command;          ///< r
  std::vector<double> error;            ///< e = r - y
  std::vector<double> displayed_error;  ///< e_d
  std::vector<int> switch_position;     ///< 1 (error rate) or 2 (error)
  std::vector<double> pilot_command;    ///< u_c (after tau0)
  std::vector<double> remnant;          ///< n_u
  std::vector<double> pilot_output;     ///< u_delta = u_p + n_u
  std::vector<double> vehicle_input;    ///< u_v (after the limits)
  std::vector<double> output;           ///< y
};

struct SimulationResult {
  TimeHistory history;
  Forcing forcing;
  std::vector<double> sine_omega_rad_s;  ///< omega of each sine (2 pi cycles / window)
  double step_s = 0.0;
  int total_steps = 0;   ///< steps of the full run
  int warmup_steps = 0;  ///< the window is [warmup_steps, total_steps)
  double window_s = 0.0;
  double fastest_mode_rad_s = 0.0;  ///< max |lambda| over the blocks' poles
  double step_mode_product = 0.0;   ///< dt * fastest_mode_rad_s
  std::vector<DelayLine> delays;
  double remnant_gain = 0.0;        ///< g (0 without remnant)
  double fraction_position1 = 0.0;  ///< share of steps in position 1
  int switch_changes = 0;
  bool diverged = false;
  double diverged_at_s = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::string> notes;  ///< the assumptions and roundings of this run
};

/// Simulates `model` (its pilot and vehicle) driven by `forcing`. See the header comment.
SimulationResult Simulate(const pilot::PilotVehicleModel& model, const Forcing& forcing,
                          const SimulationOptions& options);

/// The history as CSV: header then one row per step, %.10g:
/// time_s,command,error,displayed_error,switch_position,pilot_command,remnant,pilot_output,
/// vehicle_input,output. Identical bytes for identical runs.
std::string HistoryCsv(const SimulationResult& result);

// --- Measurement ------------------------------------------------------------------------------

/// One forcing frequency. X(omega_i) = (2/N) sum_k x_k exp(-j omega_i (t_k - t_0)) over the
/// window (N steps from t_0): the complex amplitude at the forcing bin.
struct MeasuredPoint {
  double omega_rad_s = 0.0;
  std::complex<double> pilot_measured;      ///< U_delta / E_d  (Y_p)
  std::complex<double> pilot_analytic;      ///< Y_p(j omega) of the structural model
  std::complex<double> open_loop_measured;  ///< Y / E_d  (Y_p Y_c)
  std::complex<double> open_loop_analytic;  ///< Y_p Y_c (j omega)
  /// Remnant share of u_delta at omega: the mean |U_delta|^2 of the neighbouring bins that
  /// carry no forcing (up to two each side), divided by |U_delta(omega)|^2, at most 1: the
  /// part of the power at this frequency that is not linearly coherent with the forcing (the
  /// remnant and, for 0 < P1 < 1, the random switching).
  double remnant_share = 0.0;
};

struct Measurement {
  std::vector<MeasuredPoint> points;  ///< ascending omega
  int window_steps = 0;
  std::vector<std::string> notes;
};

/// Measures the describing functions from a finished run of `model` (the run must be a
/// sum-of-sines run that did not diverge, else InputError / NumericalError).
Measurement Measure(const SimulationResult& result, const pilot::PilotVehicleModel& model);

}  // namespace locus::sim
