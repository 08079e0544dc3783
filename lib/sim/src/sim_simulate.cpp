// The fixed-step simulation of the pilot/vehicle loop (sim.hpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/sim/sim.hpp"
#include "locus/sim/tolerances.hpp"
#include "sim_detail.hpp"

namespace locus::sim {
namespace {

using detail::ContinuousSystem;
using detail::DiscreteSystem;

/// One discretized block with its state, the matrices copied into plain row-major arrays: the
/// per-step update of these small systems is a few short loops (Eigen's dynamic-size kernels
/// cost more than the arithmetic at orders 1 to 10); above order 16 Eigen's product is used.
struct Block {
  std::string name;
  DiscreteSystem sys;
  int n = 0;
  std::vector<double> phi;  // row-major n x n
  std::vector<double> gamma, c, x, next;
  double d = 0.0;
  double fastest_rad_s = 0.0;

  void Load(const DiscreteSystem& s) {
    sys = s;
    n = s.Order();
    const auto un = static_cast<std::size_t>(n);
    phi.assign(un * un, 0.0);
    gamma.assign(un, 0.0);
    c.assign(un, 0.0);
    x.assign(un, 0.0);
    next.assign(un, 0.0);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) phi[static_cast<std::size_t>(i * n + j)] = s.Phi(i, j);
      gamma[static_cast<std::size_t>(i)] = s.Gamma(i);
      c[static_cast<std::size_t>(i)] = s.C(i);
    }
    d = s.D;
  }
  double Output(double u) const {
    double y = d * u;
    for (std::size_t i = 0; i < x.size(); ++i) y += c[i] * x[i];
    return y;
  }
  void Advance(double u) {
    const std::size_t un = x.size();
    if (n > 16) {  // Eigen's vectorised product is faster from here on
      using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
      const Eigen::Map<const RowMajor> m(phi.data(), n, n);
      Eigen::Map<Eigen::VectorXd> out(next.data(), n);
      out.noalias() = m * Eigen::Map<const Eigen::VectorXd>(x.data(), n);
      out += u * Eigen::Map<const Eigen::VectorXd>(gamma.data(), n);
      x.swap(next);
      return;
    }
    for (std::size_t i = 0; i < un; ++i) {
      const double* row = phi.data() + i * un;
      double acc = gamma[i] * u;
      for (std::size_t j = 0; j < un; ++j) acc += row[j] * x[j];
      next[i] = acc;
    }
    x.swap(next);
  }
};

Block MakeBlock(const std::string& name, const TransferFunction& g, double dt) {
  const ContinuousSystem c = detail::Realize(g.WithDelay(0.0), name);
  Block b;
  b.name = name;
  b.Load(detail::ZeroOrderHold(c, dt));
  for (const Complex& p : c.poles) b.fastest_rad_s = std::max(b.fastest_rad_s, std::abs(p));
  return b;
}

DelayLine MakeDelay(const std::string& name, double delay_s, double dt) {
  DelayLine d;
  d.name = name;
  d.requested_s = delay_s;
  d.steps = static_cast<int>(std::llround(delay_s / dt));
  d.realised_s = d.steps * dt;
  return d;
}

/// x[k] or 0 before the start.
double At(const std::vector<double>& x, long k) {
  return k >= 0 ? x[static_cast<std::size_t>(k)] : 0.0;
}

std::string Num(double x) {
  return locus::Format(x, 6);
}

}  // namespace

bool SimulationOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(std::isfinite(step_s) && step_s > 0.0)) return fail("step_s must be finite and > 0");
  if (!(std::isfinite(duration_s) && duration_s > 0.0)) {
    return fail("duration_s must be finite and > 0");
  }
  if (!(std::isfinite(warmup_s) && warmup_s >= 0.0 && warmup_s < duration_s)) {
    return fail("warmup_s must be finite, >= 0 and below duration_s");
  }
  if ((duration_s - warmup_s) / step_s < 2.0) {
    return fail("the measurement window (duration_s - warmup_s) must hold at least two steps");
  }
  // The run keeps its time history in memory, about 90 bytes a step (ten signals and the switch
  // position): refused before anything is allocated beyond 2e7 steps (1.8 GB).
  if (duration_s / step_s > 2e7) {
    return fail("too many steps: duration_s / step_s = " + Num(duration_s / step_s) +
                ", above the 2e7 steps a run keeps in memory (about 90 bytes a step); shorten "
                "the run or lengthen the step");
  }
  if (!(std::isfinite(switch_dwell_s) && switch_dwell_s > 0.0)) {
    return fail("switch_dwell_s must be finite and > 0");
  }
  if (!(std::isfinite(remnant.rms) && remnant.rms >= 0.0)) {
    return fail("remnant.rms must be finite and >= 0");
  }
  // The signals' squares are summed over up to 2e7 steps (the rms and spectra measured): with
  // rms <= 1e100 they stay far inside double precision.
  if (remnant.rms > 1e100) return fail("remnant.rms must be at most 1e100");
  if (!(limits.saturation > 0.0)) return fail("limits.saturation must be > 0 (inf: none)");
  if (!(limits.rate_limit_per_s > 0.0)) {
    return fail("limits.rate_limit_per_s must be > 0 (inf: none)");
  }
  if (!std::isfinite(max_step_mode_product)) return fail("max_step_mode_product must be finite");
  return true;
}

SimulationResult Simulate(const pilot::PilotVehicleModel& model, const Forcing& forcing,
                          const SimulationOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError({.input = "simulation options"}, why);
  const pilot::StructuralModel& p = model.pilot;
  p.Validate("pilot model");
  const double dt = options.step_s;

  SimulationResult res;
  res.forcing = forcing;
  res.step_s = dt;
  res.total_steps = static_cast<int>(std::llround(options.duration_s / dt));
  res.warmup_steps = static_cast<int>(std::llround(options.warmup_s / dt));
  const int n_window = res.total_steps - res.warmup_steps;
  res.window_s = n_window * dt;
  if (std::abs(res.total_steps * dt - options.duration_s) > 1e-9 * options.duration_s) {
    res.notes.push_back("duration rounded to " + Num(res.total_steps * dt) + " s (" +
                        std::to_string(res.total_steps) + " steps of " + Num(dt) + " s)");
  }

  // --- Blocks ---------------------------------------------------------------------------------
  const TransferFunction inner_tf = p.InnerClosedLoop();
  if (!inner_tf.IsStrictlyProper()) {
    throw InputError({.input = "pilot model", .text = inner_tf.ToString()},
                     "the inner closed loop must be strictly proper for the simulation");
  }
  Block inner = MakeBlock("inner closed loop Y_pn/(1 + Y_pn Y_f Y_m)", inner_tf, dt);
  Block vehicle = MakeBlock("vehicle Y_c", model.vehicle, dt);
  Block display = MakeBlock("display Y_de", p.display, dt);
  const bool remnant_on = options.remnant.rms > 0.0;
  Block remnant;
  if (remnant_on) {
    const TransferFunction& h = options.remnant.filter;
    if (!h.IsStrictlyProper() || h.HasDelay()) {
      throw InputError({.input = "remnant filter", .text = h.ToString()},
                       "the remnant shaping filter must be strictly proper and delay-free");
    }
    for (const Complex& pole : h.Poles()) {
      if (!(pole.real() < 0.0)) {
        throw InputError(
            {.input = "remnant filter", .text = h.ToString()},
            "the remnant shaping filter must be stable (a pole at " + locus::Format(pole) + ")");
      }
    }
    remnant = MakeBlock("remnant filter", h, dt);
    const double var = detail::StationaryVariance(remnant.sys);
    res.remnant_gain = options.remnant.rms / std::sqrt(var);
    res.notes.push_back("remnant: white N(0,1) held per step through H(s) = " + h.ToString() +
                        " scaled by " + Num(res.remnant_gain) + " to rms " +
                        Num(options.remnant.rms) + " (stationary, discrete Lyapunov)");
  }

  // --- Step check against the fastest mode ----------------------------------------------------
  const double limit =
      options.max_step_mode_product > 0.0 ? options.max_step_mode_product : tol::kSimMaxStepMode;
  std::string fastest_name;
  for (const Block* b : {&inner, &vehicle, &display, &remnant}) {
    if (b->fastest_rad_s > res.fastest_mode_rad_s) {
      res.fastest_mode_rad_s = b->fastest_rad_s;
      fastest_name = b->name;
    }
  }
  res.step_mode_product = dt * res.fastest_mode_rad_s;
  if (res.step_mode_product > limit) {
    throw InputError(
        {.input = "--step", .text = Num(dt)},
        "step " + Num(dt) + " s times the fastest mode |lambda| = " + Num(res.fastest_mode_rad_s) +
            " rad/s (" + fastest_name + ") is " + Num(res.step_mode_product) + " > " + Num(limit) +
            "; use a step <= " + Num(limit / res.fastest_mode_rad_s) + " s");
  }

  // --- Forcing --------------------------------------------------------------------------------
  double scale = 0.0;
  std::vector<double> omega_per_step;  // radians per step of each sine (exact fraction of 2 pi)
  if (forcing.IsSumOfSines()) {
    if (forcing.sines.empty()) {
      throw InputError({.input = "forcing"}, "the sum of sines has no components");
    }
    std::vector<int> seen;
    for (const SineComponent& c : forcing.sines) {
      if (c.cycles < 1 || 2 * static_cast<long>(c.cycles) >= n_window) {
        throw InputError({.input = "forcing", .text = std::to_string(c.cycles)},
                         "a sine must have between 1 and " + std::to_string((n_window - 1) / 2) +
                             " cycles in the window of " + std::to_string(n_window) +
                             " steps (below half the sampling rate)");
      }
      if (std::find(seen.begin(), seen.end(), c.cycles) != seen.end()) {
        throw InputError({.input = "forcing", .text = std::to_string(c.cycles)},
                         "two sines on the same number of cycles");
      }
      if (!std::isfinite(c.amplitude) || !std::isfinite(c.phase_rad)) {
        throw InputError({.input = "forcing"}, "sine amplitudes and phases must be finite");
      }
      seen.push_back(c.cycles);
      res.sine_omega_rad_s.push_back(2.0 * std::numbers::pi * c.cycles / res.window_s);
      scale += std::abs(c.amplitude);
    }
  } else {
    if (forcing.signal_time_s.size() != forcing.signal_value.size() ||
        forcing.signal_time_s.size() < 2) {
      throw InputError({.input = "forcing"}, "a signal needs matching times and values");
    }
    const double t_end = (res.total_steps - 1) * dt;
    if (forcing.signal_time_s.front() > 0.0 || forcing.signal_time_s.back() < t_end) {
      throw InputError({.input = "forcing", .text = Num(forcing.signal_time_s.back())},
                       "the signal must cover the run from 0 to " + Num(t_end) + " s (it covers " +
                           Num(forcing.signal_time_s.front()) + " to " +
                           Num(forcing.signal_time_s.back()) + " s)");
    }
    for (double v : forcing.signal_value) scale = std::max(scale, std::abs(v));
  }
  const double divergence = tol::kSimDivergenceFactor * std::max(1.0, scale);

  // --- Delays and the switch ------------------------------------------------------------------
  const bool rate_used = p.P1 > 0.0;
  const bool error_used = p.P1 < 1.0;
  res.delays.push_back(MakeDelay("tau0", p.tau0, dt));
  res.delays.push_back(MakeDelay("tau1", rate_used ? p.tau1 : 0.0, dt));
  res.delays.push_back(MakeDelay("vehicle", model.vehicle.Delay(), dt));
  res.delays.push_back(MakeDelay("display", p.display.Delay(), dt));
  for (const DelayLine& d : res.delays) {
    if (d.realised_s != d.requested_s) {
      res.notes.push_back("delay " + d.name + " = " + Num(d.requested_s) + " s realised as " +
                          std::to_string(d.steps) + " steps = " + Num(d.realised_s) +
                          " s (rounded to the nearest step)");
    }
  }
  const long n0 = res.delays[0].steps;
  const long n1 = res.delays[1].steps;
  const long nv = res.delays[2].steps;
  const long nd = res.delays[3].steps;
  if (rate_used && n1 == 0) {
    res.notes.push_back(
        "tau1 rounds to 0 steps: the error rate is the backward difference "
        "(half-step lag)");
  }
  const double K_e = error_used ? p.K_e : 0.0;
  const double K_edot = rate_used ? p.K_edot : 0.0;
  const bool switching = rate_used && error_used;
  double leave_1 = 0.0;  // P(1 -> 2) per step
  double leave_2 = 0.0;  // P(2 -> 1) per step
  if (switching) {
    const double d1 = options.switch_dwell_s;
    const double d2 = d1 * (1.0 - p.P1) / p.P1;
    const double tc = 1.0 / (1.0 / d1 + 1.0 / d2);
    const double q = -std::expm1(-dt / tc);
    leave_1 = (1.0 - p.P1) * q;
    leave_2 = p.P1 * q;
    res.notes.push_back("switch: Markov process, P(position 1) = " + Num(p.P1) + ", mean dwell " +
                        Num(d1) + " s in position 1 and " + Num(d2) + " s in position 2");
  }
  if (std::isfinite(options.limits.saturation) || std::isfinite(options.limits.rate_limit_per_s)) {
    res.notes.push_back("manipulator limits on u_v: |u_v| <= " + Num(options.limits.saturation) +
                        ", |du_v/dt| <= " + Num(options.limits.rate_limit_per_s) + " per s");
  }

  // --- Run ------------------------------------------------------------------------------------
  detail::Random rng(options.seed);
  TimeHistory& h = res.history;
  const auto n_total = static_cast<std::size_t>(res.total_steps);
  for (auto* v : {&h.time_s, &h.command, &h.error, &h.displayed_error, &h.pilot_command, &h.remnant,
                  &h.pilot_output, &h.vehicle_input, &h.output}) {
    v->reserve(n_total);
  }
  h.switch_position.reserve(n_total);
  std::vector<double> visual;  // v_k, before tau0
  visual.reserve(n_total);
  const double rate_limit_step = options.limits.rate_limit_per_s * dt;
  const int progress_every = std::max(1, res.total_steps / 100);
  int position = 2;
  int in_position1 = 0;
  std::size_t sine_index = 0;  // CSV interpolation cursor
  const long k0 = res.warmup_steps;
  for (long k = 0; k < res.total_steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    double r = 0.0;
    if (forcing.IsSumOfSines()) {
      for (const SineComponent& c : forcing.sines) {
        // The phase 2 pi m (k - k0) / N reduced modulo N in integers: exact at every step.
        const long long turns = (static_cast<long long>(c.cycles) * (k - k0)) % n_window;
        const double angle = 2.0 * std::numbers::pi * static_cast<double>(turns) / n_window;
        r += c.amplitude * std::sin(angle + c.phase_rad);
      }
    } else {
      const auto& ts = forcing.signal_time_s;
      while (sine_index + 2 < ts.size() && ts[sine_index + 1] <= t) ++sine_index;
      const double t0 = ts[sine_index];
      const double t1 = ts[sine_index + 1];
      const double w = std::clamp((t - t0) / (t1 - t0), 0.0, 1.0);
      r = forcing.signal_value[sine_index] * (1.0 - w) + forcing.signal_value[sine_index + 1] * w;
    }
    const double u_p = inner.Output(0.0);
    const double n_u = remnant_on ? res.remnant_gain * remnant.Output(0.0) : 0.0;
    const double u_delta = u_p + n_u;
    double u_v = std::clamp(u_delta, -options.limits.saturation, options.limits.saturation);
    if (std::isfinite(rate_limit_step)) {
      const double prev = h.vehicle_input.empty() ? 0.0 : h.vehicle_input.back();
      u_v = std::clamp(u_v, prev - rate_limit_step, prev + rate_limit_step);
    }
    h.vehicle_input.push_back(u_v);
    const double u_vd = At(h.vehicle_input, k - nv);
    const double y = vehicle.Output(u_vd);
    const double e = r - y;
    h.error.push_back(e);
    const double e_in = At(h.error, k - nd);
    const double e_d = display.Output(e_in);
    h.displayed_error.push_back(e_d);

    if (switching) {
      const double u = rng.Uniform();
      if (k == 0) {
        position = u < p.P1 ? 1 : 2;
      } else if (position == 1 ? u < leave_1 : u < leave_2) {
        position = 3 - position;
        ++res.switch_changes;
      }
    } else {
      position = rate_used ? 1 : 2;
    }
    double v = 0.0;
    if (position == 2) {
      v = K_e * e_d;
    } else if (n1 >= 1) {
      v = K_edot * (At(h.displayed_error, k - n1 + 1) - At(h.displayed_error, k - n1 - 1)) /
          (2.0 * dt);
    } else {
      v = K_edot * (At(h.displayed_error, k) - At(h.displayed_error, k - 1)) / dt;
    }
    if (position == 1) ++in_position1;
    visual.push_back(v);
    const double u_c = At(visual, k - n0);

    h.time_s.push_back(t);
    h.command.push_back(r);
    h.switch_position.push_back(position);
    h.pilot_command.push_back(u_c);
    h.remnant.push_back(n_u);
    h.pilot_output.push_back(u_delta);
    h.output.push_back(y);

    if (!(std::abs(y) <= divergence && std::abs(u_delta) <= divergence &&
          std::abs(e_d) <= divergence)) {
      res.diverged = true;
      res.diverged_at_s = t;
      res.notes.push_back("diverged at t = " + Num(t) + " s: a signal exceeded " + Num(divergence) +
                          " (" + Num(tol::kSimDivergenceFactor) +
                          " times the forcing scale); the run stopped there");
      break;
    }
    inner.Advance(u_c);
    if (remnant_on) remnant.Advance(rng.Normal());
    vehicle.Advance(u_vd);
    display.Advance(e_in);
    if (options.progress && (k + 1) % progress_every == 0) {
      options.progress(static_cast<double>(k + 1) / res.total_steps);
    }
  }
  if (!h.time_s.empty()) {
    res.fraction_position1 =
        static_cast<double>(in_position1) / static_cast<double>(h.time_s.size());
  }
  res.notes.push_back("zero-order hold, step " + Num(dt) + " s, dt*max|lambda| = " +
                      Num(res.step_mode_product) + " (" + fastest_name + ")");
  return res;
}

std::string HistoryCsv(const SimulationResult& result) {
  const TimeHistory& h = result.history;
  std::string out =
      "time_s,command,error,displayed_error,switch_position,pilot_command,remnant,pilot_output,"
      "vehicle_input,output\n";
  out.reserve(out.size() + h.time_s.size() * 150);
  char buf[320];
  for (std::size_t i = 0; i < h.time_s.size(); ++i) {
    const int n = std::snprintf(
        buf, sizeof buf, "%.10g,%.10g,%.10g,%.10g,%d,%.10g,%.10g,%.10g,%.10g,%.10g\n", h.time_s[i],
        h.command[i], h.error[i], h.displayed_error[i], h.switch_position[i], h.pilot_command[i],
        h.remnant[i], h.pilot_output[i], h.vehicle_input[i], h.output[i]);
    out.append(buf, static_cast<std::size_t>(n));
  }
  return out;
}

}  // namespace locus::sim
