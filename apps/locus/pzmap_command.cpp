// `locus pzmap MODEL [--gain K] [--delay exact|pade:N] [--plot FILE] [--json[=FILE]]`: the
// pole-zero map of the open loop (poles x, zeros o) and, with --gain K, the closed-loop poles at K
// (squares; for a delay loop those that locus/delay/closed_loop_poles.hpp lists). Prints the three
// lists; the plot is the root-locus figure without branches.
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "command.hpp"
#include "delay_option.hpp"
#include "json_option.hpp"
#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/delay/closed_loop_poles.hpp"
#include "locus/io/io.hpp"
#include "model_input.hpp"
#include "param_option.hpp"
#include "plot_option.hpp"
#include "staged_outputs.hpp"

namespace locus::cli::pzmap_command {
namespace {

struct State {
  std::string model;
  std::optional<double> gain;
  std::vector<std::string> parameters;
  JsonTarget json;
  std::string delay;
  PlotRequest plot;
};

std::vector<Complex> RootsOf(const Polynomial& p, const char* what) {
  if (p.Degree() <= 0) return {};
  const RootsResult r = p.Roots();
  if (!r.converged) {
    throw NumericalError(std::string("the ") + what + " did not meet the backward-error test (" +
                         r.message + ")");
  }
  return r.All();
}

void PrintList(const std::string& title, const std::vector<Complex>& zs) {
  std::cout << title << " (" << zs.size() << ")\n";
  if (zs.empty()) std::cout << "  none\n";
  for (const Complex& z : zs) {
    std::cout << "  " << locus::Format(z.real(), 12);
    if (z.imag() != 0.0) {
      std::cout << (z.imag() < 0 ? " - " : " + ") << locus::Format(std::abs(z.imag()), 12) << "j";
    }
    std::cout << "\n";
  }
}

int Run(const State& s) {
  if (s.gain && !std::isfinite(*s.gain)) {
    throw InputError({.input = "--gain", .text = locus::Format(*s.gain)},
                     "must be a finite number");
  }
  ModelInput input = LoadModelInput(s.model, ParseParamAssignments(s.parameters));
  AnalysisChoices choices(input.scenario);
  const DelayChoice chosen = ChooseDelay(choices, s.delay, input.model.loop);
  choices.Report();
  const ModelSource& model = input.model;
  const TransferFunction& loop = chosen.loop;
  const std::vector<Complex> poles = RootsOf(loop.Den(), "poles");
  const std::vector<Complex> zeros = RootsOf(loop.Num(), "zeros");
  std::optional<ClosedLoopPoleList> closed;
  if (s.gain) closed = ClosedLoopPoles(loop.Scaled(*s.gain / model.nominal_gain));

  StagedOutputs outputs;
  std::string json_text;
  if (s.json.Requested()) {
    nlohmann::json j = {{"model", model.name},
                        {"poles", io::ToJson(poles)},
                        {"zeros", io::ToJson(zeros)},
                        {"delay_s", io::Number(loop.Delay())}};
    if (model.loop.HasDelay()) j["delay_model"] = chosen.ModelName();
    if (closed) {
      j["closed_loop"] = {{"gain_name", model.gain_name},
                          {"gain", io::Number(*s.gain)},
                          {"poles", io::ToJson(closed->poles)},
                          {"notes", closed->notes}};
    }
    json_text = j.dump(2) + "\n";
    StageJson(s.json, json_text, &outputs);
  }
#if LOCUS_HAVE_PLOTS
  if (s.plot.Requested()) {
    plots::RootLocusPlot p;
    p.open_loop_poles = poles;
    p.open_loop_zeros = zeros;
    if (closed) p.closed_loop_poles.push_back({*s.gain, closed->poles});
    p.gain_ticks = false;
    p.gain_name = model.gain_name;
    p.title = "Pole-zero map of " + model.name;
    outputs.Plot(s.plot, p);
  }
#endif
  const std::vector<std::string> written = outputs.Paths();
  outputs.Commit();
  if (s.json.ToStdout()) {
    std::cout << json_text;
    return 0;
  }
  std::cout << "model  " << model.name << "  (" << model.kind << ")\n"
            << "L(s)   " << loop.ToString() << "\n";
  if (chosen.pade_order > 0) std::cout << "delay  " << chosen.Describe(model.loop) << "\n";
  std::cout << "\n";
  PrintList("poles x", poles);
  PrintList("zeros o", zeros);
  if (closed) {
    PrintList("closed-loop poles at " + model.gain_name + " = " + locus::Format(*s.gain, 10),
              closed->poles);
    for (const std::string& n : closed->notes) std::cout << "note   " << n << "\n";
  }
  for (const std::string& p : written) std::cout << "wrote  " << p << "\n";
  return 0;
}

Runner Setup(CLI::App& sub) {
  auto s = std::make_shared<State>();
  sub.add_option("MODEL", s->model,
                 "the loop L: an expression, a built-in scenario or a scenario file; put a MODEL "
                 "that starts with '-' after --")
      ->required();
  sub.add_option("--gain", s->gain,
                 "also the closed-loop poles (1 + L = 0) at this value of the model's loop gain");
  sub.add_option("-p,--param", s->parameters, "a value for a name used in MODEL");
  AddJsonOption(sub, &s->json, "{\"poles\", \"zeros\", \"delay_s\", \"closed_loop\"}");
  AddDelayOption(sub, &s->delay);
  AddPlotOptions(sub, &s->plot, LocusAxes());
  return [s] { return Run(*s); };
}

}  // namespace

LOCUS_COMMAND(Command{.name = "pzmap",
                      .description = "pole-zero map (plot and lists), closed-loop poles at a gain",
                      .setup = Setup,
                      .order = 22});

}  // namespace locus::cli::pzmap_command
