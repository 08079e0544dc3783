// `locus nichols MODEL [--delay exact|pade:N] [--range WMIN:WMAX] [--points N] [--json]
//  [--csv FILE] [--plot FILE] [--show]`: the Nichols curve, magnitude (dB) against unwrapped
// phase (deg) of L(j omega) on the adaptive Bode grid (locus/frequency/frequency_curves.hpp), exact
// delay or its [N/N] Pade approximant. A summary table by default (range, points, the crossovers
// with their margins, the closed-loop verdict of `locus margins`); --json prints the schema of
// locus/io/curves_io.hpp, --csv FILE writes "omega_rad_s,phase_deg,magnitude_db". --plot draws
// the curve with the critical points and the closed-loop M contours.
// A scenario file's [analysis] delay, range_rad_s and points apply unless given here. Bad
// options exit 2 naming the option; no file is written when the command fails.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "figures.hpp"
#include "frequency_inputs.hpp"
#include "locus/frequency/frequency_curves.hpp"
#include "locus/frequency/margins.hpp"
#include "locus/frequency/tolerances.hpp"
#include "locus/io/curves_io.hpp"
#include "locus/io/io.hpp"
#include "locus/io/margins_io.hpp"
#include "param_option.hpp"
#include "staged_outputs.hpp"

namespace locus::cli {
namespace {

struct State {
  std::string model;
  std::vector<std::string> parameters;  ///< -p NAME=VALUE
  std::string delay;
  std::string range;
  std::string points;
  bool json = false;
  std::string csv;
  PlotRequest plot;
};

int Run(const State& st) {
  const FrequencyInputs in =
      ResolveFrequencyInputs(st.model, st.delay, st.range, st.points, /*uses_points=*/true,
                             ParseParamAssignments(st.parameters));
  const BodeData data = NicholsCurve(in.loop, in.bode);
  StagedOutputs out;
  if (!st.csv.empty()) out.WriteText(st.csv, io::NicholsCsv(data));
#if LOCUS_HAVE_PLOTS
  if (st.plot.Requested()) out.Plot(st.plot, NicholsFigure(data, in.Title("Nichols")));
#endif
  out.Commit();
  if (st.json) {
    nlohmann::ordered_json j = io::NicholsToJson(data);
    j["delay_model"] = in.DelayModel();
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  MarginOptions mo = in.margins;
  mo.omega_min_rad_s = data.omega_rad_s.front();
  mo.omega_max_rad_s = data.omega_rad_s.back();
  const MarginReport margins = Margins(in.input.model.loop, mo);
  std::cout << "Nichols curve of " << in.input.model.name << " (" << in.DelayModel() << " delay)\n"
            << "  " << data.omega_rad_s.size() << " points (" << data.base_points << " base, "
            << data.added_points << " adaptive) from " << locus::Format(data.omega_rad_s.front())
            << " to " << locus::Format(data.omega_rad_s.back()) << " rad/s (" << data.range.rule
            << ")\n";
  std::cout << io::MarginsTable(margins, in.input.model.name);
  for (const std::string& a : in.input.model.assumptions) std::cout << "  - assumes: " << a << "\n";
  for (const std::string& n : data.notes) std::cout << "  - note: " << n << "\n";
  if (!st.csv.empty()) std::cout << "wrote " << st.csv << " (omega_rad_s,phase_deg,magnitude_db)\n";
  if (!st.plot.path.empty()) std::cout << "wrote " << st.plot.path << "\n";
  return 0;
}

Runner Setup(CLI::App& sub) {
  auto state = std::make_shared<State>();
  sub.add_option("MODEL", state->model,
                 "open loop L(s): an expression, a built-in scenario or a scenario file")
      ->required();
  AddParamOption(sub, &state->parameters);
  sub.add_option("--delay", state->delay,
                 "exact (default) or pade:N to replace the delay by its [N/N] Pade approximant");
  sub.add_option("--range", state->range, "WMIN:WMAX in rad/s (default: from the model)");
  sub.add_option("--points", state->points,
                 "base log-spaced points (default " + std::to_string(tol::kBodeDefaultPoints) +
                     "); the adaptive grid adds more");
  sub.add_flag("--json", state->json, "print the curve as JSON");
  sub.add_option("--csv", state->csv, "write omega_rad_s,phase_deg,magnitude_db to FILE");
  AddPlotOptions(sub, &state->plot);
  return [state] { return Run(*state); };
}

}  // namespace

LOCUS_COMMAND(Command{.name = "nichols",
                      .description = "Nichols curve of L(j omega) (MATLAB nichols)",
                      .setup = Setup,
                      .order = 33});

}  // namespace locus::cli
