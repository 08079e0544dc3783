// `locus solve MODEL --find NAME --such-that MEASURE=VALUE [--bracket LO:HI] [-p NAME=VALUE]...
// [--delay exact|pade:N] [--rel-tol X] [--max-evaluations N] [--json]`: the value of one
// parameter at which a measure of locus/study/study.hpp meets a target, by Brent's method, with the
// residual, the tolerance and the number of evaluations. A bracket without a sign change exits 2;
// no convergence (or a jump of the measure instead of a root) exits 1. --set NAME=VALUE is an
// alias of -p NAME=VALUE.
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "command.hpp"
#include "frequency_options.hpp"
#include "locus/core/error.hpp"
#include "locus/io/io.hpp"
#include "locus/study/study.hpp"
#include "study_options.hpp"

namespace locus::cli::solve_command {
namespace {

struct State {
  std::string model;
  std::string find;
  std::string such_that;
  std::string bracket;
  std::vector<std::string> set;
  std::vector<std::string> params;  ///< -p NAME=VALUE (--set is its alias)
  std::string delay = "exact";
  double rel_tol = 0.0;
  int max_evaluations = 0;
  bool json = false;
};

std::pair<double, double> ParseBracket(const std::string& text) {
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos || text.find(':', colon + 1) != std::string::npos) {
    throw InputError({.input = "--bracket", .text = text}, "expected LO:HI, e.g. 0:2");
  }
  const double lo = ParseNumber(text.substr(0, colon), "--bracket", text);
  const double hi = ParseNumber(text.substr(colon + 1), "--bracket", text);
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi)) {
    throw InputError({.input = "--bracket", .text = text}, "LO and HI must be finite, LO < HI");
  }
  return {lo, hi};
}

int RunSolve(const State& s) {
  const std::size_t eq = s.such_that.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError({.input = "--such-that", .text = s.such_that},
                     "expected MEASURE=VALUE, e.g. phase_margin_deg=45");
  }
  const std::string measure = s.such_that.substr(0, eq);
  const double value = ParseNumber(s.such_that.substr(eq + 1), "--such-that", s.such_that);
  std::optional<std::pair<double, double>> bracket;
  if (!s.bracket.empty()) bracket = ParseBracket(s.bracket);
  if (!std::isfinite(s.rel_tol) || s.rel_tol >= 1e-2) {
    throw InputError({.input = "--rel-tol", .text = locus::Format(s.rel_tol)},
                     "the relative tolerance must be finite and below 1e-2 (<= 0: the default)");
  }
  if (s.rel_tol > 0.0 && s.rel_tol < 4.0 * std::numeric_limits<double>::epsilon()) {
    throw InputError({.input = "--rel-tol", .text = locus::Format(s.rel_tol)},
                     "a relative tolerance below 4 eps (8.9e-16) cannot be met in double "
                     "precision: the bracket's points are 2.2e-16 apart relative to their size");
  }
  study::SolveOptions options;
  options.measure.pade_order = ParseDelayModel(s.delay);
  options.relative_tolerance = s.rel_tol;
  options.max_evaluations = s.max_evaluations;
  const Parameters fixed = FixedParameters(s.params, s.set);
  if (fixed.contains(s.find)) {
    const bool by_p = ParseParamAssignments(s.params).contains(s.find);
    throw InputError({.input = by_p ? "--param" : "--set", .key = s.find},
                     "'" + s.find + "' is the unknown (--find): it cannot be fixed too");
  }
  const study::StudyTarget target = study::StudyTarget::Load(s.model, "MODEL");
  const study::SolveResult r =
      study::Solve(target, s.find, measure, value, bracket, fixed, options);
  if (s.json) {
    nlohmann::ordered_json j;
    j["scenario"] = s.model;
    j["parameter"] = r.parameter;
    j["value"] = r.value;
    j["measure"] = r.measure;
    j["target"] = r.target;
    j["measure_value"] = r.measure_value;
    j["residual"] = r.residual;
    j["tolerance"] = r.tolerance;
    j["residual_tolerance"] = r.residual_tolerance;
    j["bracket"] = {r.bracket_lo, r.bracket_hi};
    j["bracket_residuals"] = {r.residual_lo, r.residual_hi};
    j["bracket_automatic"] = r.bracket_automatic;
    j["evaluations"] = r.evaluations;
    j["iterations"] = r.iterations;
    j["delay_model"] = options.measure.pade_order > 0
                           ? "pade:" + std::to_string(options.measure.pade_order)
                           : "exact";
    j["assumptions"] = r.assumptions;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << r.parameter << " = " << locus::Format(r.value, 15) << "\n"
            << "  " << r.measure << " = " << locus::Format(r.measure_value, 15) << " (target "
            << locus::Format(r.target, 15) << ", residual " << locus::Format(r.residual, 3)
            << ", allowed " << locus::Format(r.residual_tolerance, 3) << ")\n"
            << "  bracket " << locus::Format(r.bracket_lo) << ":" << locus::Format(r.bracket_hi)
            << (r.bracket_automatic ? " (searched around the nominal value)" : " (given)")
            << ", tolerance " << locus::Format(r.tolerance, 3) << " in " << r.parameter << "\n"
            << "  Brent: " << r.iterations << " iterations, " << r.evaluations
            << " evaluations of the measure\n";
  for (const auto& a : r.assumptions) std::cout << "  - assumes: " << a << "\n";
  return 0;
}

Runner Setup(CLI::App& sub) {
  auto s = std::make_shared<State>();
  sub.add_option("MODEL", s->model,
                 "a built-in scenario, a scenario file (.toml), an expression with parameters or a "
                 "sparse model (\"mass-chain:N,...\", parameters n, m, k, c, mu, gain and the "
                 "pilot's)")
      ->required();
  sub.add_option("--find", s->find, "the parameter to solve for")->required();
  sub.add_option("--such-that", s->such_that,
                 "MEASURE=VALUE: a measure column of locus sweep and its target")
      ->required();
  sub.add_option("--bracket", s->bracket,
                 "an interval with a sign change of MEASURE - VALUE (default: searched around the "
                 "parameter's nominal value)");
  sub.add_option("-p,--param", s->params,
                 "repeatable: another parameter fixed, as in every command");
  sub.add_option("--set", s->set, "repeatable: the same as -p NAME=VALUE")->type_name("NAME=VALUE");
  sub.add_option("--delay", s->delay, "exact (default) or pade:N for the loop's delay");
  sub.add_option("--rel-tol", s->rel_tol,
                 "stop when the bracket is below this times max(|LO|, |HI|) (default 1e-12)");
  sub.add_option("--max-evaluations", s->max_evaluations, "Brent's limit (default 100)")
      ->check(CLI::Range(0, 100000));
  sub.add_flag("--json", s->json, "print JSON");
  return [s] { return RunSolve(*s); };
}

}  // namespace

LOCUS_COMMAND(Command{.name = "solve",
                      .description = "the parameter value that meets a target measure (Brent)",
                      .setup = Setup,
                      .order = 62});

}  // namespace locus::cli::solve_command
