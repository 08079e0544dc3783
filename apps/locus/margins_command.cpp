// `locus margins MODEL [--delay exact|pade:N] [--range WMIN:WMAX] [--json] [--csv FILE]
//  [--plot FILE] [--show]`: every gain and phase crossover of the loop L(s) = MODEL with its
// phase, gain and delay margins, the headline margins as MATLAB's margin chooses them, and the
// closed-loop stability of 1 + L (Nyquist on the exact response, cross-checked with the
// closed-loop poles). MODEL may be frequency-response data (FILE.csv, --column NAME,
// --open-loop-rhp-poles P; locus/frequency/frd.hpp): crossovers of the interpolated data, the
// verdict only when P is given and the data reach low and high enough. A table by default; --json
// prints the schema of locus/io/margins_io.hpp;
// --csv FILE writes one row per crossover:
//   kind,omega_rad_s,phase_deg,phase_margin_deg,delay_margin_s,magnitude,gain_margin,gain_margin_db
// (kind "gain" or "phase"; the cells that do not apply to the kind are empty). --plot draws the
// Bode plot over the crossover range with every gain and phase crossover and its margin marked.
// A scenario file's [analysis] delay and range_rad_s apply unless given here. Bad options exit 2
// naming the option; no file is written when the command fails.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "disk_margin_options.hpp"
#include "figures.hpp"
#include "frequency_command.hpp"
#include "frequency_inputs.hpp"
#include "frequency_options.hpp"
#include "locus/core/error.hpp"
#include "locus/frequency/closed_loop.hpp"
#include "locus/frequency/disk_margins.hpp"
#include "locus/frequency/frd.hpp"
#include "locus/frequency/margins.hpp"
#include "locus/io/closed_loop_io.hpp"
#include "locus/io/frd_io.hpp"
#include "locus/io/io.hpp"
#include "locus/io/margins_io.hpp"
#include "locus/scenario/sparse_model.hpp"
#include "locus/sparse/sparse_loop.hpp"
#include "param_option.hpp"
#include "staged_outputs.hpp"

namespace locus::cli::margins_command {
namespace {

struct MarginsState {
  FrequencyCommandOptions frequency;
  std::string skew;  ///< --skew S, "" = 0
};

// The closed-loop quantities and the disk margin of `loop` (a TransferFunction or a
// ResponseFunction) over the command's range, read with the margins' stability verdict.
template <class Loop>
std::pair<ClosedLoopFrequencyReport, DiskMarginReport> ClosedLoopOf(const Loop& loop,
                                                                    const MarginOptions& mo,
                                                                    const MarginReport& report,
                                                                    double skew) {
  ClosedLoopOptions co;
  co.omega_min_rad_s = mo.omega_min_rad_s;
  co.omega_max_rad_s = mo.omega_max_rad_s;
  co.closed_loop_stable = report.closed_loop_stable;
  DiskMarginOptions dopt;
  dopt.skew = skew;
  dopt.omega_min_rad_s = mo.omega_min_rad_s;
  dopt.omega_max_rad_s = mo.omega_max_rad_s;
  dopt.closed_loop_stable = report.closed_loop_stable;
  return {ClosedLoopFrequency(loop, co), DiskMargins(loop, dopt)};
}

std::string Cell(double x) {
  if (!std::isfinite(x)) return locus::Format(x);
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string MarginsCsv(const MarginReport& r) {
  std::string out =
      "kind,omega_rad_s,phase_deg,phase_margin_deg,delay_margin_s,magnitude,gain_margin,"
      "gain_margin_db\n";
  for (const GainCrossover& g : r.gain_crossovers) {
    out += "gain," + Cell(g.omega_rad_s) + "," + Cell(g.phase_deg) + "," +
           Cell(g.phase_margin_deg) + "," + Cell(g.delay_margin_s) + ",1,,\n";
  }
  for (const PhaseCrossover& p : r.phase_crossovers) {
    out += "phase," + Cell(p.omega_rad_s) + "," + Cell(p.phase_deg) + ",,," + Cell(p.magnitude) +
           "," + Cell(p.gain_margin) + "," + Cell(p.gain_margin_db) + "\n";
  }
  return out;
}

#if LOCUS_HAVE_PLOTS
// The Bode data behind the margins plot: the crossover range, the same delay model.
BodeData BodeForMargins(const FrequencyInputs& in, const MarginReport& report) {
  BodeOptions bo = in.bode;
  bo.omega_min_rad_s = report.range.lo_rad_s;
  bo.omega_max_rad_s = report.range.hi_rad_s;
  return Bode(in.loop, bo);
}
#endif

// A sparse state-space loop: the response-based margins, no plot or Pade.
int RunSparseMargins(const FrequencyCommandOptions& st, const FrequencyModel& m, double skew) {
  const ModelSource& model = *m.sparse;
  const MarginReport report = Margins(model, m.sparse_margins);
  const auto [closed, disk] = ClosedLoopOf(*model.sparse, m.sparse_margins, report, skew);
  StagedOutputs out;
  if (!st.csv.empty()) out.WriteText(st.csv, MarginsCsv(report));
  out.Commit();
  if (st.json) {
    nlohmann::ordered_json j = io::MarginsToJson(report);
    io::AppendClosedLoopJson(closed, disk, &j);
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << io::MarginsTable(report, model.name) << io::ClosedLoopTable(closed, disk);
    for (const std::string& a : model.assumptions) std::cout << "  - assumes: " << a << "\n";
    if (!st.csv.empty()) std::cout << "wrote " << st.csv << "\n";
  }
  return 0;
}

// Frequency-response data: the interpolated margins of locus/frequency/frd.hpp.
int RunFrdMargins(const FrequencyCommandOptions& st, const FrequencyModel& m, double skew) {
  const FrequencyResponseData& d = *m.frd;
  const MarginReport report =
      FrdMargins(d, {.omega_min_rad_s = m.frd_range.first, .omega_max_rad_s = m.frd_range.second});
  const auto [closed, disk] = FrdClosedLoop(d, skew, report.closed_loop_stable);
  StagedOutputs out;
  if (!st.csv.empty()) out.WriteText(st.csv, MarginsCsv(report));
#if LOCUS_HAVE_PLOTS
  if (st.plot.Requested()) {
    out.Plot(st.plot,
             BodeFigure(FrdBode(d), &report, "Margins: " + d.name + " (data)", "L(jω), data"));
  }
#endif
  out.Commit();
  if (st.json) {
    std::cout << io::FrdMarginsToJson(d, report, closed, disk).dump(2) << "\n";
  } else {
    std::cout << io::FrdMarginsTable(d, report, closed, disk);
    if (!st.csv.empty()) std::cout << "wrote " << st.csv << "\n";
    if (!st.plot.path.empty()) std::cout << "wrote " << st.plot.path << "\n";
  }
  return 0;
}

int RunMargins(const MarginsState& state) {
  const FrequencyCommandOptions& st = state.frequency;
  const double skew = ParseSkew(state.skew);
  const FrequencyModel m =
      ResolveFrequencyModel(st, /*uses_points=*/false, /*accepts_sparse=*/true);
  if (m.frd) return RunFrdMargins(st, m, skew);
  if (m.sparse) return RunSparseMargins(st, m, skew);
  const FrequencyInputs& in = m.inputs;
  const MarginReport report = Margins(in.input.model.loop, in.margins);
  const auto [closed, disk] = ClosedLoopOf(in.loop, in.margins, report, skew);
  StagedOutputs out;
  if (!st.csv.empty()) out.WriteText(st.csv, MarginsCsv(report));
#if LOCUS_HAVE_PLOTS
  if (st.plot.Requested()) {
    const BodeData bode = BodeForMargins(in, report);
    out.Plot(st.plot, BodeFigure(bode, &report, in.Title("Margins"), in.CurveLabel()));
  }
#endif
  out.Commit();
  if (st.json) {
    nlohmann::ordered_json j = io::MarginsToJson(report);
    io::AppendClosedLoopJson(closed, disk, &j);
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << io::MarginsTable(report, in.input.model.name) << io::ClosedLoopTable(closed, disk);
    for (const std::string& a : in.input.model.assumptions)
      std::cout << "  - assumes: " << a << "\n";
    if (!st.csv.empty()) std::cout << "wrote " << st.csv << "\n";
    if (!st.plot.path.empty()) std::cout << "wrote " << st.plot.path << "\n";
  }
  return 0;
}

Runner Setup(CLI::App& sub) {
  auto state = std::make_shared<MarginsState>();
  AddFrequencyOptions(
      sub, &state->frequency,
      {.model = "open loop L(s): an expression such as \"2*exp(-0.3*s)/(s*(s+1))\", a built-in "
                "scenario or a scenario file",
       .range = "the frequencies in rad/s of the listed crossovers (default: from the poles, zeros "
                "and delay); the stability verdict always covers every frequency",
       .points = false,
       .json = "print JSON instead of a table",
       .csv = "write one row per crossover to FILE: kind,omega_rad_s,phase_deg,"
              "phase_margin_deg,delay_margin_s,magnitude,gain_margin,gain_margin_db",
       .plot_axes = BodeAxes()});
  sub.add_option("--skew", state->skew,
                 "skew sigma of the disk margin (default 0, balanced; 1: S-based, -1: T-based)");
  return [state] { return RunMargins(*state); };
}

}  // namespace

LOCUS_COMMAND(Command{.name = "margins",
                      .description = "gain, phase and delay margins at every crossover; "
                                     "closed-loop stability",
                      .setup = Setup,
                      .order = 30});

}  // namespace locus::cli::margins_command
