// `locus run SCENARIO [-p NAME=VALUE]... [--json]`: everything a scenario file asks for. Prints
// the margins summary of its loop (the table of `locus margins`, or with --json
// {"scenario", "description", "analysis", "margins": <locus margins --json>, "plots":
// [{"type", "file", "delay"}]}, "delay" the plot's delay model) and makes every [[plot]] of the
// file:
//   bode     Bode plot with every gain and phase crossover and its margin marked (locus bode)
//   nyquist  Nyquist curve with -1 and the unit circle (locus nyquist)
//   nichols  Nichols curve with the M contours (locus nichols)
//   rlocus   root locus in the model's gain variable (locus rlocus); for a loop with a delay and
//            delay "exact", the exact-delay locus in a window (delay_locus.hpp), as locus rlocus
// with the file's [analysis] options (delay, range_rad_s, points for the frequency plots; delay,
// gains, at_gain for the locus) and each [[plot]]'s own keys (title, delay, gains, window, xlim,
// ylim: locus/scenario/scenario.hpp), which apply to that plot only; the margins are those of
// [analysis]. A key the plot cannot use (a window for a Pade or rational locus) is exit 2 naming
// plot[N].key and its line. Plot files are relative to the scenario's folder. All files are
// made or none: a failure in any plot leaves no plot file behind (staged_outputs.hpp).
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "command.hpp"
#include "delay_locus.hpp"
#include "figures.hpp"
#include "frequency_inputs.hpp"
#include "frequency_options.hpp"
#include "locus/core/error.hpp"
#include "locus/delay/pade.hpp"
#include "locus/frequency/frequency_curves.hpp"
#include "locus/frequency/margins.hpp"
#include "locus/frequency/tolerances.hpp"
#include "locus/io/io.hpp"
#include "locus/io/margins_io.hpp"
#include "locus/model/expression.hpp"
#include "locus/rootlocus/root_locus.hpp"
#include "param_option.hpp"
#include "plot_option.hpp"
#include "staged_outputs.hpp"

namespace locus::cli::run_command {
namespace {

struct State {
  std::string scenario;
  std::vector<std::string> parameters;
  std::string delay;  ///< --delay exact|pade:N: overrides analysis.delay (not a plot's own key)
  bool json = false;
};

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

#if LOCUS_HAVE_PLOTS
std::string Num17(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// "LO:HI" with every digit (ApplyAxisLimits reads it back exactly).
std::string LimitsText(const std::optional<std::pair<double, double>>& lim) {
  return lim ? Num17(lim->first) + ":" + Num17(lim->second) : std::string();
}

// The rlocus [[plot]]: with the exact delay (a loop with a delay and delay "exact") the branches
// of the quasi-polynomial in a window (delay_locus.hpp), else the rational (or Pade) locus.
plots::RootLocusPlot LocusFigure(const FrequencyInputs& in, const ScenarioPlot& plot, int pade) {
  const Scenario& sc = *in.input.scenario;
  const ModelSource& model = in.input.model;
  const std::string key = "plot[" + std::to_string(plot.index) + "]";
  TransferFunction g = model.loop.Scaled(1.0 / model.nominal_gain);
  RootLocusOptions options;
  if (const auto& gains = plot.gains ? plot.gains : sc.analysis.gains) {
    options.gain_min = gains->first;
    options.gain_max = gains->second;
  }
  options.at_gain = sc.analysis.at_gain ? *sc.analysis.at_gain : model.nominal_gain;
  const std::string name = sc.description.empty() ? sc.file : sc.description;
  std::string title = "Root locus of " + name + " in " + model.gain_name;
  LocusFigureExtras extras;
  extras.gain_name = model.gain_name;
  if (g.HasDelay() && pade == 0) {
    const DelayRootLocusResult r =
        TraceExactDelayLocus(g, options, plot.window, plot.Where("window"));
    if (!r.locus.diagnostics.complete) {
      std::cerr << "locus: note: " << sc.file << ", " << key << ": the exact-delay locus is "
                << "INCOMPLETE (" << r.locus.diagnostics.why_incomplete << ")\n";
    }
    return ExactLocusFigure(r, plot.title.empty() ? title + ", exact delay" : plot.title, extras);
  }
  if (plot.window) {
    throw InputError(plot.Where("window"),
                     g.HasDelay()
                         ? "a window is for the exact-delay locus: this plot traces the "
                           "delay as pade:" +
                               std::to_string(pade)
                         : "a window is for the exact-delay locus: this loop has no delay");
  }
  if (g.HasDelay()) {
    g = SubstitutePade(g, pade);
    title += ", delay as [" + std::to_string(pade) + "/" + std::to_string(pade) + "] Pade";
  }
  const RootLocusResult r = RootLocus(g, options);
  if (!r.diagnostics.traced) {
    throw NumericalError(sc.file + ", " + key + ": the root locus was not traced (" +
                         r.diagnostics.why_not_traced + ")");
  }
  return SmoothRootLocusFigure(g, options, r, plot.title.empty() ? title : plot.title, extras);
}

plots::Figure MakeFigure(const FrequencyInputs& analysis, const MarginReport& margins,
                         const ScenarioPlot& plot) {
  // This plot's delay model: its own key, else the [analysis] one.
  const int pade = plot.delay.empty() ? analysis.pade_order : ParseDelayModel(plot.delay);
  FrequencyInputs in = analysis;
  if (pade != analysis.pade_order) {
    in.pade_order = pade;
    in.margins.pade_order = pade;
    in.loop = pade > 0 ? SubstitutePade(in.input.model.loop, pade) : in.input.model.loop;
  }
  plots::Figure figure;
  if (plot.type == "bode") {
    const BodeData bode = Bode(in.loop, in.bode);
    MarginOptions mo = in.margins;
    mo.omega_min_rad_s = bode.omega_rad_s.front();
    mo.omega_max_rad_s = bode.omega_rad_s.back();
    mo.closed_loop_poles = false;
    const MarginReport shown =
        (pade == analysis.pade_order && mo.omega_min_rad_s == margins.range.lo_rad_s &&
         mo.omega_max_rad_s == margins.range.hi_rad_s)
            ? margins
            : Margins(in.input.model.loop, mo);
    figure = BodeFigure(bode, &shown, in.Title("Bode"), in.CurveLabel());
  } else if (plot.type == "nyquist") {
    figure = NyquistFigure(NyquistCurve(in.loop, in.bode), in.Title("Nyquist"));
  } else if (plot.type == "nichols") {
    figure = NicholsFigure(NicholsCurve(in.loop, in.bode), in.Title("Nichols"));
  } else {
    figure = LocusFigure(in, plot, pade);
  }
  if (!plot.title.empty()) std::visit([&plot](auto& f) { f.title = plot.title; }, figure);
  if (plot.xlim && !(plot.xlim->first > 0.0) && plots::XAxisIsLogarithmic(figure)) {
    throw InputError(plot.Where("xlim"),
                     "the x axis of a " + plot.type +
                         " plot is the frequency on a logarithmic axis: LO must be > 0 rad/s");
  }
  if (plot.xlim || plot.ylim) {
    ApplyAxisLimits(LimitsText(plot.xlim), LimitsText(plot.ylim), plot.Where("xlim").Describe(),
                    plot.Where("ylim").Describe(), &figure);
  }
  return figure;
}
#endif

int Run(const State& st) {
  if (!EndsWith(st.scenario, ".toml")) {
    throw InputError({.input = "SCENARIO", .text = st.scenario},
                     "expected a scenario file (*.toml); for a model use bode, margins, nyquist, "
                     "nichols or rlocus");
  }
  Parameters parameters;
  parameters = ParseParamAssignments(st.parameters);
  const FrequencyInputs in =
      ResolveFrequencyInputs(st.scenario, st.delay, "", "", true, parameters, /*report=*/false);
  const Scenario& sc = *in.input.scenario;
  {
    AnalysisChoices choices(in.input.scenario);
    choices.Delay(st.delay);
    choices.Range("");
    choices.Points("", tol::kBodeMaxPoints);
    choices.Gains(false);
    choices.AtGain(std::nullopt);
    choices.Report();
  }
  const MarginReport margins = Margins(in.input.model.loop, in.margins);
  StagedOutputs out;
#if LOCUS_HAVE_PLOTS
  for (std::size_t i = 0; i < sc.plots.size(); ++i) {
    PlotRequest request;
    request.path = sc.plots[i].file;
    out.Plot(request, MakeFigure(in, margins, sc.plots[i]));
  }
#else
  if (!sc.plots.empty()) {
    throw InputError({.input = sc.file, .key = "plot"},
                     "this locus was built without plots (LOCUS_BUILD_PLOTS=OFF)");
  }
#endif
  out.Commit();
  if (st.json) {
    nlohmann::ordered_json j;
    j["scenario"] = sc.file;
    j["description"] = sc.description;
    j["analysis"] = in.analysis_summary;
    j["margins"] = io::MarginsToJson(margins);
    j["plots"] = nlohmann::ordered_json::array();
    for (const ScenarioPlot& p : sc.plots) {
      j["plots"].push_back({{"type", p.type},
                            {"file", p.file},
                            {"delay", p.delay.empty() ? in.DelayModel() : p.delay}});
    }
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  if (!sc.description.empty()) std::cout << sc.description << "\n";
  std::cout << io::MarginsTable(margins, in.input.model.name);
  for (const std::string& a : in.input.model.assumptions) std::cout << "  - assumes: " << a << "\n";
  if (sc.plots.empty()) std::cout << "no [[plot]] in " << sc.file << "\n";
  for (const ScenarioPlot& p : sc.plots) std::cout << "wrote " << p.file << " (" << p.type << ")\n";
  return 0;
}

Runner Setup(CLI::App& sub) {
  auto state = std::make_shared<State>();
  sub.add_option("SCENARIO", state->scenario, "a scenario file (*.toml)")->required();
  sub.add_option("-p,--param", state->parameters,
                 "override a [parameters] value of the scenario (repeatable)");
  sub.add_option("--delay", state->delay,
                 "exact or pade:N for the margins and every [[plot]] without its own delay key "
                 "(default: the file's analysis.delay)");
  sub.add_flag("--json", state->json, "print the margins and the list of plots as JSON");
  return [state] { return Run(*state); };
}

}  // namespace

LOCUS_COMMAND(Command{.name = "run",
                      .description = "run a scenario file: margins summary and every [[plot]]",
                      .setup = Setup,
                      .order = 20});

}  // namespace locus::cli::run_command
