// The shared part of `locus step`, `impulse` and `lsim` (time_response_cli.hpp).
#include "time_response_cli.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <stdexcept>

#include "delay_option.hpp"
#include "json_option.hpp"
#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/delay/closed_loop_poles.hpp"
#include "locus/frequency/margins.hpp"
#include "locus/io/time_response_io.hpp"
#include "locus/sim/time_response.hpp"
#include "model_input.hpp"
#include "param_option.hpp"
#include "staged_outputs.hpp"

namespace locus::cli {
namespace {

const char* KindName(ResponseKind kind) {
  switch (kind) {
    case ResponseKind::kStep:
      return "step";
    case ResponseKind::kImpulse:
      return "impulse";
    case ResponseKind::kInput:
      return "lsim";
  }
  return "";
}

bool AllStable(const std::vector<Complex>& poles) {
  // Re p < 0 beyond rounding: a computed pole at the origin is not stable.
  return std::all_of(poles.begin(), poles.end(),
                     [](Complex p) { return p.real() < -1e-10 * std::max(1.0, std::abs(p)); });
}

/// The final value of the response when it settles (stable), else empty with the reason.
std::optional<double> SteadyState(const TransferFunction& loop, bool closed, ResponseKind kind,
                                  std::string* why) {
  std::optional<bool> stable;
  if (!closed) {
    const RootsResult r = loop.Den().Degree() > 0 ? loop.Den().Roots() : RootsResult{};
    if (r.converged) stable = AllStable(r.All());
    if (!r.converged) *why = "the open-loop poles did not converge";
  } else if (!loop.HasDelay()) {
    const ClosedLoopPoleList cl = ClosedLoopPoles(loop);
    stable = AllStable(cl.poles);
  } else {
    MarginOptions mo;
    mo.closed_loop_poles = false;
    const MarginReport m = Margins(loop, mo);
    stable = m.closed_loop_stable;
    if (!stable) *why = "the Nyquist count did not decide the closed loop's stability";
  }
  if (stable && !*stable) {
    *why = closed ? "the closed loop is unstable"
                  : "the open loop is not stable (a pole with Re >= 0)";
    return std::nullopt;
  }
  if (!stable) return std::nullopt;
  if (kind == ResponseKind::kImpulse) return 0.0;
  const double n0 = loop.Num().Evaluate(0.0);
  const double d0 = loop.Den().Evaluate(0.0);
  const double value = closed ? n0 / (d0 + n0) : n0 / d0;
  if (!std::isfinite(value)) return std::nullopt;
  return value;
}

/// A "nice" default duration: about 7 time constants of the slowest stable pole (the delay
/// added), rounded up to 1, 2 or 5 times a power of ten; 10 s when no pole decides it.
double DefaultDuration(const TransferFunction& loop, bool closed) {
  std::vector<Complex> poles;
  try {
    if (closed) {
      poles = ClosedLoopPoles(loop).poles;
    } else if (loop.Den().Degree() > 0) {
      poles = loop.Den().Roots().All();
    }
  } catch (const std::runtime_error&) {
    return 10.0;
  }
  double slowest = 0.0;
  for (const Complex& p : poles) {
    if (p.real() >= 0.0) return 10.0;
    const double sigma = -p.real();
    slowest = slowest == 0.0 ? sigma : std::min(slowest, sigma);
  }
  if (slowest == 0.0) return std::max(10.0, 5.0 * loop.Delay());
  const double t = 7.0 / slowest + loop.Delay();
  const double decade = std::pow(10.0, std::floor(std::log10(t)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * decade >= t * (1.0 - 1e-12)) return m * decade;
  }
  return 10.0 * decade;
}

void CheckPositive(const std::optional<double>& v, const std::string& option) {
  if (v && (!(*v > 0.0) || !std::isfinite(*v))) {
    throw InputError({.input = option, .text = locus::Format(*v)},
                     "must be a finite number of seconds > 0");
  }
}

#if LOCUS_HAVE_PLOTS
plots::TimePlot MakePlot(const sim::TimeResponse& r, ResponseKind kind, const std::string& title) {
  plots::TimePlot p;
  p.title = title;
  p.y_label = kind == ResponseKind::kImpulse ? "Impulse response" : "Response";
  if (kind == ResponseKind::kInput) {
    p.signals.push_back({"input u", "", r.time_s, r.input});
  }
  p.signals.push_back({"response y", "", r.time_s, r.response});
  if (kind == ResponseKind::kStep && std::isfinite(r.info.steady_state)) {
    p.signals.push_back({"steady state",
                         "",
                         {r.time_s.front(), r.time_s.back()},
                         {r.info.steady_state, r.info.steady_state}});
  }
  return p;
}
#endif

std::string Value(double x) {
  return std::isfinite(x) ? locus::Format(x, 10) : "none";
}

}  // namespace

void AddTimeResponseOptions(CLI::App& sub, TimeResponseCliState* s, ResponseKind kind) {
  sub.add_option("MODEL", s->model,
                 "the loop L: an expression such as \"4*exp(-0.3*s)/(s*(s+2))\", a built-in "
                 "scenario (locus scenarios) or a scenario file; put a MODEL that starts with '-' "
                 "after --")
      ->required();
  if (kind == ResponseKind::kInput) {
    sub.add_option("--input", s->input,
                   "CSV of the input: header time_s,u, uniform steps from t = 0; the input is "
                   "linear between samples (first-order hold) and 0 before t = 0")
        ->required();
  }
  sub.add_flag("--closed-loop", s->closed_loop,
               "the response of the unity negative-feedback loop y = L/(1 + L) r (default: L)");
  sub.add_option("--gain", s->gain,
                 "the value K of the model's loop gain (K for an expression: L = K * MODEL; K_e "
                 "for hess-row6, ...); default: the model as given");
  if (kind != ResponseKind::kInput) {
    sub.add_option("--time", s->time_s,
                   "duration in s (default: about 7 time constants of the slowest pole)");
    sub.add_option("--step", s->step_s,
                   "sample step in s (default: automatic); the samples are exact at any step; "
                   "with a delay in a closed loop the step is T/ceil(T/DT)");
  }
  sub.add_option("-p,--param", s->parameters, "a value for a name used in MODEL (repeatable)");
  sub.add_option("--csv", s->csv,
                 kind == ResponseKind::kInput ? "write time_s,u,response to FILE"
                                              : "write time_s,response to FILE");
  AddDelayOption(sub, &s->delay);
  AddJsonOption(sub, &s->json,
                kind == ResponseKind::kInput ? "{\"time_s\", \"input\", \"response\", ...}"
                                             : "{\"time_s\", \"response\", \"info\", ...}");
  AddPlotOptions(sub, &s->plot, TimeAxes());
}

int RunTimeResponse(const TimeResponseCliState& state, ResponseKind kind) {
  CheckPositive(state.time_s, "--time");
  CheckPositive(state.step_s, "--step");
  if (state.gain && !std::isfinite(*state.gain)) {
    throw InputError({.input = "--gain", .text = locus::Format(*state.gain)},
                     "must be a finite number");
  }
  const Parameters parameters = ParseParamAssignments(state.parameters);
  ModelInput input = LoadModelInput(state.model, parameters);
  AnalysisChoices choices(input.scenario);
  const DelayChoice chosen = ChooseDelay(choices, state.delay, input.model.loop);
  choices.Report();
  const ModelSource& model = input.model;
  const double gain = state.gain.value_or(model.nominal_gain);
  const TransferFunction loop =
      state.gain ? chosen.loop.Scaled(gain / model.nominal_gain) : chosen.loop;

  sim::SampledInput samples;
  if (kind == ResponseKind::kInput) samples = sim::LoadSampledInputCsv(state.input);

  sim::TimeResponseOptions options;
  options.closed_loop = state.closed_loop;
  if (kind != ResponseKind::kInput) {
    options.duration_s = state.time_s ? *state.time_s : DefaultDuration(loop, state.closed_loop);
    if (state.step_s) {
      if (*state.step_s > options.duration_s) {
        throw InputError({.input = "--step", .text = locus::Format(*state.step_s)},
                         "longer than the duration " + locus::Format(options.duration_s) + " s");
      }
      options.step_s = *state.step_s;
    }
  }
  std::string no_steady_state;
  if (kind != ResponseKind::kInput) {
    options.steady_state = SteadyState(loop, state.closed_loop, kind, &no_steady_state);
  }
  const sim::TimeResponse r = kind == ResponseKind::kStep ? sim::StepResponse(loop, options)
                              : kind == ResponseKind::kImpulse
                                  ? sim::ImpulseResponse(loop, options)
                                  : sim::InputResponse(loop, samples, options);

  io::TimeResponseLabel label{.kind = KindName(kind),
                              .model = model.name,
                              .closed_loop = state.closed_loop,
                              .gain_name = model.gain_name,
                              .gain = gain};
  // As the frequency plots: the scenario's description when it has one, and the delay model.
  const char* kind_title = kind == ResponseKind::kStep      ? "Step response"
                           : kind == ResponseKind::kImpulse ? "Impulse response"
                                                            : "Response";
  const std::string order = std::to_string(chosen.pade_order);
  const std::string delay_words = !model.loop.HasDelay() ? ""
                                  : chosen.pade_order == 0
                                      ? ", exact delay"
                                      : ", delay as [" + order + "/" + order + "] Pade";
  const std::string title =
      std::string(kind_title) + ": " +
      (input.scenario && !input.scenario->description.empty() ? input.scenario->description
                                                              : model.name) +
      (state.closed_loop ? ", closed loop" : ", open loop") + delay_words;
  StagedOutputs outputs;
  if (!state.csv.empty()) {
    outputs.WriteText(state.csv, io::TimeResponseCsv(r, kind == ResponseKind::kInput));
  }
  std::string json_text;
  if (state.json.Requested()) {
    nlohmann::json j = io::TimeResponseToJson(r, label);
    if (model.loop.HasDelay()) j["delay_model"] = chosen.ModelName();
    json_text = j.dump(2) + "\n";
    StageJson(state.json, json_text, &outputs);
  }
#if LOCUS_HAVE_PLOTS
  if (state.plot.Requested()) outputs.Plot(state.plot, MakePlot(r, kind, title));
#endif
  const std::vector<std::string> written = outputs.Paths();
  outputs.Commit();
  if (state.json.ToStdout()) {
    std::cout << json_text;
    return 0;
  }

  std::cout << "model     " << model.name << "  (" << model.kind << ")\n"
            << "loop      " << loop.ToString() << "   (" << model.gain_name << " = "
            << locus::Format(gain, 10) << ")\n";
  if (chosen.pade_order > 0) std::cout << "delay     " << chosen.Describe(model.loop) << "\n";
  std::cout << "response  " << KindName(kind) << ", "
            << (state.closed_loop ? "closed loop L/(1 + L)" : "open loop L") << "\n"
            << "method    " << r.method << "\n"
            << "samples   " << r.time_s.size() << " over " << locus::Format(r.time_s.back())
            << " s, step " << locus::Format(r.step_s, 8) << " s";
  if (r.delay_steps > 0) std::cout << " (" << r.delay_steps << " per delay)";
  if (r.history_levels > 0) std::cout << ", " << r.history_levels << " delay levels";
  std::cout << "\n";
  if (kind != ResponseKind::kInput) {
    const sim::StepInfo& i = r.info;
    std::cout << "steady_state     " << Value(i.steady_state);
    if (!options.steady_state) std::cout << "   (" << no_steady_state << ")";
    std::cout << "\n";
    if (kind == ResponseKind::kStep) {
      std::cout << "rise_time_s      " << Value(i.rise_time_s) << "   (10 % to 90 %)\n"
                << "settling_time_s  " << Value(i.settling_time_s) << "   (within 2 %)\n"
                << "overshoot_pct    " << Value(i.overshoot_pct) << "\n"
                << "undershoot_pct   " << Value(i.undershoot_pct) << "\n";
    }
    std::cout << "peak             " << Value(i.peak) << "   at peak_time_s "
              << Value(i.peak_time_s) << "\n";
  } else {
    std::cout << "final     y(" << locus::Format(r.time_s.back())
              << " s) = " << locus::Format(r.response.back(), 10) << "\n";
  }
  for (const std::string& n : r.notes) std::cout << "note      " << n << "\n";
  for (const std::string& p : written) std::cout << "wrote     " << p << "\n";
  return 0;
}

}  // namespace locus::cli
