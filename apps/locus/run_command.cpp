// `locus run SCENARIO [-p NAME=VALUE]... [--json]`: everything a scenario file asks for. Prints
// the margins summary of its loop (the table of `locus margins`, or with --json
// {"scenario", "description", "analysis", "margins": <locus margins --json>, "plots":
// [{"type", "file"}]}) and makes every [[plot]] of the file:
//   bode     Bode plot with every gain and phase crossover and its margin marked (locus bode)
//   nyquist  Nyquist curve with -1 and the unit circle (locus nyquist)
//   nichols  Nichols curve with the M contours (locus nichols)
//   rlocus   root locus in the model's gain variable (locus rlocus); a loop with a delay needs
//            analysis.delay = "pade:N" (a quasi-polynomial has infinitely many branches)
// with the file's [analysis] options (delay, range_rad_s, points for the frequency plots; delay,
// gains, at_gain for the locus). Plot files are relative to the scenario's folder. All files are
// made or none: a failure in any plot leaves no plot file behind (staged_outputs.hpp).
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "figures.hpp"
#include "frequency_inputs.hpp"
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
#include "staged_outputs.hpp"

namespace locus::cli::run_command {
namespace {

struct State {
  std::string scenario;
  std::vector<std::string> parameters;
  bool json = false;
};

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

#if LOCUS_HAVE_PLOTS
plots::RootLocusPlot LocusFigure(const FrequencyInputs& in, std::size_t index) {
  const Scenario& sc = *in.input.scenario;
  const ModelSource& model = in.input.model;
  const std::string key = "plot[" + std::to_string(index) + "]";
  TransferFunction g = model.loop.Scaled(1.0 / model.nominal_gain);
  if (g.HasDelay()) {
    if (in.pade_order == 0) {
      throw InputError({.input = sc.file, .key = key + ".type", .text = "rlocus"},
                       "the loop has a delay exp(-" + locus::Format(g.Delay()) +
                           " s): a root locus needs analysis.delay = \"pade:N\" (the exact "
                           "quasi-polynomial has infinitely many branches)");
    }
    g = SubstitutePade(g, in.pade_order);
  }
  RootLocusOptions options;
  if (sc.analysis.gains) {
    options.gain_min = sc.analysis.gains->first;
    options.gain_max = sc.analysis.gains->second;
  }
  options.at_gain = sc.analysis.at_gain ? *sc.analysis.at_gain : model.nominal_gain;
  const RootLocusResult r = RootLocus(g, options);
  if (!r.diagnostics.traced) {
    throw NumericalError(sc.file + ", " + key + ": the root locus was not traced (" +
                         r.diagnostics.why_not_traced + ")");
  }
  const std::string name = sc.description.empty() ? sc.file : sc.description;
  std::string title = "Root locus of " + name + " in " + model.gain_name;
  if (in.pade_order > 0) {
    title += ", delay as [" + std::to_string(in.pade_order) + "/" + std::to_string(in.pade_order) +
             "] Pade";
  }
  LocusFigureExtras extras;
  extras.gain_name = model.gain_name;
  return RootLocusFigure(r, title, extras);
}

plots::Figure MakeFigure(const FrequencyInputs& in, const MarginReport& margins,
                         const ScenarioPlot& plot, std::size_t index) {
  if (plot.type == "bode") {
    const BodeData bode = Bode(in.loop, in.bode);
    MarginOptions mo = in.margins;
    mo.omega_min_rad_s = bode.omega_rad_s.front();
    mo.omega_max_rad_s = bode.omega_rad_s.back();
    mo.closed_loop_poles = false;
    const MarginReport shown = (mo.omega_min_rad_s == margins.range.lo_rad_s &&
                                mo.omega_max_rad_s == margins.range.hi_rad_s)
                                   ? margins
                                   : Margins(in.input.model.loop, mo);
    return BodeFigure(bode, &shown, in.Title("Bode"), in.CurveLabel());
  }
  if (plot.type == "nyquist")
    return NyquistFigure(NyquistCurve(in.loop, in.bode), in.Title("Nyquist"));
  if (plot.type == "nichols")
    return NicholsFigure(NicholsCurve(in.loop, in.bode), in.Title("Nichols"));
  return LocusFigure(in, index);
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
      ResolveFrequencyInputs(st.scenario, "", "", "", true, parameters, /*report=*/false);
  const Scenario& sc = *in.input.scenario;
  {
    AnalysisChoices choices(in.input.scenario);
    choices.Delay("");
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
    out.Plot(request, MakeFigure(in, margins, sc.plots[i], i));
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
    for (const ScenarioPlot& p : sc.plots)
      j["plots"].push_back({{"type", p.type}, {"file", p.file}});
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
                 "NAME=VALUE: override a [parameters] value of the scenario (repeatable)");
  sub.add_flag("--json", state->json, "print the margins and the list of plots as JSON");
  return [state] { return Run(*state); };
}

}  // namespace

LOCUS_COMMAND(Command{.name = "run",
                      .description = "run a scenario file: margins summary and every [[plot]]",
                      .setup = Setup,
                      .order = 20});

}  // namespace locus::cli::run_command
