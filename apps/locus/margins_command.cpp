// `locus margins MODEL [--delay exact|pade:N] [--range WMIN:WMAX] [--json]`: every gain and
// phase crossover of the loop L(s) = MODEL with its phase, gain and delay margins, the headline
// margins as MATLAB's margin chooses them, and the closed-loop stability of 1 + L (Nyquist on
// the exact response, cross-checked with the closed-loop poles). A table by default; --json
// prints the schema of locus/io/margins_io.hpp. Bad options exit 2 naming the option.
#include <iostream>
#include <memory>
#include <string>

#include "command.hpp"
#include "frequency_options.hpp"
#include "locus/io/margins_io.hpp"
#include "locus/margins.hpp"
#include "locus/model_source.hpp"
#include "locus/sparse_model.hpp"

namespace locus::cli {
namespace {

int RunMargins(const std::string& spec, const std::string& delay, const std::string& range,
               bool json) {
  MarginOptions options;
  options.pade_order = ParseDelayModel(delay);
  if (!range.empty()) {
    const auto [lo, hi] = ParseRange(range);
    options.omega_min_rad_s = lo;
    options.omega_max_rad_s = hi;
  }
  const ModelSource model = LoadAnyModel(spec, "MODEL");
  const MarginReport report = Margins(model, options);
  if (json) {
    std::cout << io::MarginsToJson(report).dump(2) << "\n";
  } else {
    std::cout << io::MarginsTable(report, model.name);
    for (const std::string& a : model.assumptions) std::cout << "  - assumes: " << a << "\n";
  }
  return 0;
}

Runner Setup(CLI::App& sub) {
  struct State {
    std::string model;
    std::string delay = "exact";
    std::string range;
    bool json = false;
  };
  auto state = std::make_shared<State>();
  sub.add_option("MODEL", state->model,
                 "open loop L(s): an expression such as \"2*exp(-0.3*s)/(s*(s+1))\", a built-in "
                 "scenario or a scenario file")
      ->required();
  sub.add_option("--delay", state->delay,
                 "exact (default) or pade:N to replace the delay by its [N/N] Pade approximant");
  sub.add_option("--range", state->range,
                 "WMIN:WMAX in rad/s for the listed crossovers (default: from the poles, zeros "
                 "and delay); the stability verdict always covers every frequency");
  sub.add_flag("--json", state->json, "print JSON instead of a table");
  return [state] { return RunMargins(state->model, state->delay, state->range, state->json); };
}

}  // namespace

LOCUS_COMMAND(Command{.name = "margins",
                      .description = "gain, phase and delay margins at every crossover; "
                                     "closed-loop stability",
                      .setup = Setup,
                      .order = 30});

}  // namespace locus::cli
