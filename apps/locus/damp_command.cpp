// `locus damp MODEL [--closed-loop] [--gain K] [--csv FILE] [--json[=FILE]]`: MATLAB's damp table
// (natural frequency, damping ratio, time constant, damped frequency of every pole) of the open
// loop's poles, or of the closed loop's at the model's gain or at K (locus/io/damp_io.hpp; the
// closed-loop poles of a delay loop as locus/delay/closed_loop_poles.hpp finds them).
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
#include "locus/io/damp_io.hpp"
#include "model_input.hpp"
#include "param_option.hpp"
#include "staged_outputs.hpp"

namespace locus::cli::damp_command {
namespace {

struct State {
  std::string model;
  bool closed_loop = false;
  std::optional<double> gain;
  std::vector<std::string> parameters;
  std::string csv;
  JsonTarget json;
  std::string delay;
};

std::string Cell(const std::string& s, std::size_t width) {
  return s.size() >= width ? s + " " : s + std::string(width - s.size(), ' ');
}

std::string PoleText(Complex p) {
  if (p.imag() == 0.0) return locus::Format(p.real(), 12);
  return locus::Format(p.real(), 12) + (p.imag() < 0 ? " - " : " + ") +
         locus::Format(std::abs(p.imag()), 12) + "j";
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
  const bool closed = s.closed_loop || s.gain.has_value();
  const double gain = s.gain.value_or(model.nominal_gain);
  const TransferFunction loop =
      s.gain ? chosen.loop.Scaled(gain / model.nominal_gain) : chosen.loop;
  std::vector<Complex> poles;
  std::vector<std::string> notes;
  if (closed) {
    ClosedLoopPoleList cl = ClosedLoopPoles(loop);
    poles = std::move(cl.poles);
    notes = std::move(cl.notes);
  } else if (loop.Den().Degree() > 0) {
    const RootsResult r = loop.Den().Roots();
    if (!r.converged) {
      throw NumericalError("the poles did not meet the backward-error test (" + r.message + ")");
    }
    poles = r.All();
  }
  const std::vector<io::DampEntry> table = io::DampTable(poles);
  StagedOutputs outputs;
  if (!s.csv.empty()) outputs.WriteText(s.csv, io::DampCsv(table));
  std::string json_text;
  if (s.json.Requested()) {
    nlohmann::json j = io::DampToJson(table);
    j["model"] = model.name;
    j["closed_loop"] = closed;
    j["gain_name"] = model.gain_name;
    j["gain"] = gain;
    j["notes"] = notes;
    if (model.loop.HasDelay()) j["delay_model"] = chosen.ModelName();
    json_text = j.dump(2) + "\n";
    StageJson(s.json, json_text, &outputs);
  }
  const std::vector<std::string> written = outputs.Paths();
  outputs.Commit();
  if (s.json.ToStdout()) {
    std::cout << json_text;
    return 0;
  }
  std::cout << "model  " << model.name << "  (" << model.kind << ")\n"
            << "poles  of the " << (closed ? "closed loop 1 + L = 0" : "open loop L") << ", "
            << model.gain_name << " = " << locus::Format(gain, 10) << "\n";
  if (chosen.pade_order > 0) std::cout << "delay  " << chosen.Describe(model.loop) << "\n";
  std::cout << "\n"
            << "  " << Cell("pole", 36) << Cell("zeta", 14) << Cell("wn_rad_s", 16)
            << Cell("time_constant_s", 18) << "damped_frequency_rad_s\n";
  for (const io::DampEntry& e : table) {
    std::cout << "  " << Cell(PoleText(e.pole), 36) << Cell(locus::Format(e.zeta, 8), 14)
              << Cell(locus::Format(e.wn_rad_s, 10), 16)
              << Cell(locus::Format(e.time_constant_s, 10), 18)
              << locus::Format(e.damped_frequency_rad_s, 10) << "\n";
  }
  if (table.empty()) std::cout << "  none\n";
  for (const std::string& n : notes) std::cout << "\nnote   " << n << "\n";
  for (const std::string& p : written) std::cout << "wrote  " << p << "\n";
  return 0;
}

Runner Setup(CLI::App& sub) {
  auto s = std::make_shared<State>();
  sub.add_option("MODEL", s->model,
                 "the loop L: an expression, a built-in scenario or a scenario file; put a MODEL "
                 "that starts with '-' after --")
      ->required();
  sub.add_flag("--closed-loop", s->closed_loop,
               "the poles of the unity negative-feedback loop, roots of 1 + L = 0");
  sub.add_option("--gain", s->gain,
                 "the closed loop at this value of the model's loop gain (implies --closed-loop)");
  sub.add_option("-p,--param", s->parameters, "a value for a name used in MODEL");
  sub.add_option("--csv", s->csv,
                 "write re_1_s,im_rad_s,wn_rad_s,zeta,time_constant_s,damped_frequency_rad_s");
  AddJsonOption(sub, &s->json, "{\"poles\": [...], ...}");
  AddDelayOption(sub, &s->delay);
  return [s] { return Run(*s); };
}

}  // namespace

LOCUS_COMMAND(Command{.name = "damp",
                      .description = "natural frequency, damping and time constant of each pole",
                      .setup = Setup,
                      .order = 21});

}  // namespace locus::cli::damp_command
