// `locus poles MODEL [--json] [--csv FILE] [--delay exact|pade:N] [--param NAME=VALUE]...`: gain,
// delay, poles and zeros of a model.
//
//   G(s) = gain * prod(s - z) / prod(s - p) * exp(-delay_s s),   gain = lead(N) / lead(D)
//
// The table lists each distinct root once with its multiplicity, natural frequency |r| and
// damping ratio -Re(r)/|r|; the JSON {"gain", "delay_s", "poles", "zeros"} repeats every root
// by its multiplicity, complex numbers as {"re", "im"}; the CSV (--csv FILE, written
// atomically) has one row per distinct root: kind,re_1_s,im_rad_s,wn_rad_s,zeta,multiplicity. A bad
// MODEL exits 2 with the expression and a caret under the offending text on stderr; roots that miss
// their backward-error test exit 1 (NumericalError). The JSON and the CSV are written by
// locus/io/poles_io.hpp.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "command.hpp"
#include "delay_option.hpp"
#include "locus/core/error.hpp"
#include "locus/core/polynomial.hpp"
#include "locus/io/io.hpp"
#include "locus/io/poles_io.hpp"
#include "locus/io/roots_accuracy_io.hpp"
#include "locus/model/expression.hpp"
#include "locus/scenario/model_source.hpp"
#include "model_input.hpp"
#include "param_option.hpp"

namespace locus::cli::poles_command {
namespace {

// The roots of p (none for a constant or the zero polynomial); NumericalError if any root
// misses its backward-error test. Notes (trimmed coefficients) go to stderr.
RootsResult RootsOf(const Polynomial& p, const char* what) {
  if (p.Degree() <= 0) return {};
  RootsResult r = p.Roots();
  if (!r.converged) {
    throw NumericalError(std::string("the ") + what +
                         " roots did not meet the backward-error test (" + r.message + ")");
  }
  if (!r.message.empty()) std::cerr << "locus: note: " << what << ": " << r.message << "\n";
  return r;
}

// Number of UTF-8 code points in `s` (continuation bytes 10xxxxxx are not counted).
std::size_t CodePoints(std::string_view s) {
  std::size_t n = 0;
  for (char c : s) n += (static_cast<unsigned char>(c) & 0xC0) != 0x80 ? 1 : 0;
  return n;
}

// The expression with a caret under the error, like a compiler:
//     1/(s+1))
//            ^
void ShowCaret(const std::string& spec, const InputLocation& where) {
  std::string line = spec;
  for (char& c : line) {
    if (static_cast<unsigned char>(c) < 0x20) c = ' ';  // tabs, newlines: one column each
  }
  const std::size_t position = std::min(*where.position, spec.size());
  const std::size_t column = CodePoints(std::string_view(spec).substr(0, position));
  const std::size_t width = std::max<std::size_t>(1, CodePoints(where.text));
  std::cerr << "    " << line << "\n"
            << "    " << std::string(column, ' ') << "^" << std::string(width - 1, '~') << "\n";
}

std::string Cell(const std::string& s, std::size_t width) {
  return s.size() >= width ? s + " " : s + std::string(width - s.size(), ' ');
}

void PrintRoots(const char* title, const RootsResult& r) {
  std::size_t count = 0;
  for (const Root& root : r.roots) count += static_cast<std::size_t>(root.multiplicity);
  std::cout << "\n" << title << " (" << count << ")\n";
  if (r.roots.empty()) {
    std::cout << "  none\n";
    return;
  }
  std::cout << "  " << Cell("re", 20) << Cell("im", 20) << Cell("wn_rad_s", 18) << Cell("zeta", 14)
            << "multiplicity\n";
  for (const Root& root : r.roots) {
    const double wn = std::abs(root.value);
    const std::string zeta = wn == 0.0 ? "-" : locus::Format(-root.value.real() / wn, 8);
    std::cout << "  " << Cell(locus::Format(root.value.real(), 14), 20)
              << Cell(locus::Format(root.value.imag(), 14), 20) << Cell(locus::Format(wn, 12), 18)
              << Cell(zeta, 14) << root.multiplicity << "\n";
  }
}

int RunPoles(const std::string& spec, bool json, const std::vector<std::string>& assignments,
             const std::string& csv, const std::string& delay) {
  Parameters parameters;
  parameters = ParseParamAssignments(assignments);

  ModelSource model;
  DelayChoice chosen;
  try {
    ModelInput input = LoadModelInput(spec, parameters);
    // poles takes only analysis.delay: a scenario file's other [analysis] keys are listed as
    // unused.
    AnalysisChoices choices(input.scenario);
    chosen = ChooseDelay(choices, delay, input.model.loop);
    choices.Report();
    model = std::move(input.model);
  } catch (const InputError& e) {
    if (e.where().input != "MODEL" || !e.where().position) throw;
    std::cerr << "locus: error: " << e.what() << "\n";
    ShowCaret(spec, e.where());
    return 2;
  }
  const TransferFunction& g = chosen.loop;
  const RootsResult poles = RootsOf(g.Den(), "denominator");
  const RootsResult zeros = RootsOf(g.Num(), "numerator");
  // What the roots achieved, against what they state (a note and a JSON flag when short).
  const RootsVerification poles_check = VerifyRoots(g.Den(), poles);
  const RootsVerification zeros_check = VerifyRoots(g.Num(), zeros);
  for (const auto& [what, r, v] : {std::tuple{"denominator", &poles, &poles_check},
                                   std::tuple{"numerator", &zeros, &zeros_check}}) {
    const std::string note = io::RootsAccuracyNote(*r, *v);
    if (!note.empty()) std::cerr << "locus: note: " << what << ": " << note << "\n";
  }
  if (!csv.empty()) io::WriteFileAtomic(csv, io::PolesCsv(poles, zeros));

  if (json) {
    nlohmann::json j = io::PolesToJson(g, poles, zeros);
    if (model.loop.HasDelay()) j["delay_model"] = chosen.ModelName();
    j["accuracy"] = {{"poles", io::RootsAccuracyToJson(poles, poles_check)},
                     {"zeros", io::RootsAccuracyToJson(zeros, zeros_check)}};
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << "model    " << model.name << "  (" << model.kind << ")\n"
            << "G(s)     " << g.ToString() << "\n"
            << "gain     " << locus::Format(g.ZpkGain(), 14)
            << "   (zero/pole/gain: lead(N)/lead(D))\n"
            << "delay_s  " << locus::Format(g.Delay(), 14) << "\n";
  if (chosen.pade_order > 0)
    std::cout << "delay    " << chosen.Describe(model.loop)
              << " (--delay pade:" << chosen.pade_order << "): its poles and zeros are listed\n";
  for (const std::string& a : model.assumptions) std::cout << "assumes  " << a << "\n";
  if (g.Num().IsZero()) std::cout << "G = 0: no zeros, no gain\n";
  PrintRoots("poles", poles);
  PrintRoots("zeros", zeros);
  if (!csv.empty()) std::cout << "\nwrote " << csv << "\n";
  return 0;
}

Runner Setup(CLI::App& sub) {
  struct State {
    std::string model;
    bool json = false;
    std::vector<std::string> parameters;
    std::string csv;
    std::string delay;
  };
  auto state = std::make_shared<State>();
  sub.add_option(
         "MODEL", state->model,
         "transfer function of s, e.g. \"0.77*exp(-0.5*s)/s\" (numbers in any C++ "
         "floating form, + - * / ^integer, exp(-T*s) delays); put a MODEL that starts with '-' "
         "after --")
      ->required();
  sub.add_flag("--json", state->json, "print {\"gain\", \"delay_s\", \"poles\", \"zeros\"}");
  sub.add_option("-p,--param", state->parameters, "a value for a name used in MODEL (repeatable)");
  sub.add_option("--csv", state->csv,
                 "write one row per distinct root to FILE: "
                 "kind,re_1_s,im_rad_s,wn_rad_s,zeta,multiplicity");
  AddDelayOption(sub, &state->delay);
  return [state] {
    return RunPoles(state->model, state->json, state->parameters, state->csv, state->delay);
  };
}

}  // namespace

LOCUS_COMMAND(Command{.name = "poles",
                      .description = "gain, delay, poles and zeros of a model",
                      .setup = Setup,
                      .order = 20});

}  // namespace locus::cli::poles_command
