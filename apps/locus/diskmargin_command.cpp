// `locus diskmargin MODEL [--skew S] [--delay exact|pade:N] [--range WMIN:WMAX] [--csv FILE]
//  [--json] [--plot FILE] [--show]`: the disk margin of the unity negative-feedback loop around
// L(s) = MODEL (locus/frequency/disk_margins.hpp: python-control's disk_margins, MATLAB's
// diskmargin) and the frequency-wise margin alpha(w) = 1/|S(jw) + (S - 1)/2| with its gain and
// phase margins. A summary table by default (the curve at two points per decade); --csv FILE
// writes the whole curve (omega_rad_s,alpha,gain_margin_lo,gain_margin_hi,gain_margin_lo_db,
// gain_margin_hi_db,phase_margin_deg); --json prints locus/io/closed_loop_io.hpp's schema; --plot
// draws alpha(w), the gain margins (dB) and the phase margin over frequency (--show: in a window).
// The closed-loop verdict comes from `margins`' Nyquist count: an unstable closed loop has disk
// margin 0. Bad options exit 2 naming the option; no file is written when the command fails.
#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "disk_margin_options.hpp"
#include "frequency_command.hpp"
#include "frequency_inputs.hpp"
#include "locus/core/error.hpp"
#include "locus/frequency/disk_margins.hpp"
#include "locus/frequency/margins.hpp"
#include "locus/io/closed_loop_io.hpp"
#include "locus/scenario/sparse_model.hpp"
#include "locus/sparse/sparse_loop.hpp"
#include "plot_option.hpp"
#include "staged_outputs.hpp"

#if LOCUS_HAVE_PLOTS
#include "locus/plots/line_plot.hpp"
#endif

namespace locus::cli::diskmargin_command {
namespace {

struct DiskMarginState {
  FrequencyCommandOptions frequency;
  std::string skew;
};

#if LOCUS_HAVE_PLOTS
// Three panels over frequency: alpha(w), the disk-based gain margins (dB) and the phase margin.
plots::LinePlot DiskMarginFigure(const DiskMarginReport& d, const std::string& title) {
  plots::LinePlot p;
  p.title = title + ": minimum α = " + locus::Format(d.margin.alpha, 4) +
            (std::isfinite(d.omega_rad_s) && d.omega_rad_s > 0.0
                 ? " at " + locus::Format(d.omega_rad_s, 4) + " rad/s"
                 : std::string());
  p.x_label = "ω (rad/s)";
  p.log_x = true;
  plots::LineSeries alpha{
      .label = "skew " + locus::Format(d.skew), .x = d.curve_omega_rad_s, .y = {}};
  plots::LineSeries lo{.label = "lower", .x = d.curve_omega_rad_s, .y = {}};
  plots::LineSeries hi{.label = "upper", .x = d.curve_omega_rad_s, .y = {}};
  plots::LineSeries pm{.label = "", .x = d.curve_omega_rad_s, .y = {}};
  for (const DiskMarginValues& v : d.curve) {
    alpha.y.push_back(v.alpha);
    lo.y.push_back(v.gain_lo_db);
    hi.y.push_back(v.gain_hi_db);
    pm.y.push_back(v.phase_deg);
  }
  p.panels.push_back({.y_label = "Disk margin α", .series = {alpha}});
  p.panels.push_back({.y_label = "Gain margin (dB)", .series = {lo, hi}});
  p.panels.push_back({.y_label = "Phase margin (deg)", .series = {pm}});
  return p;
}
#endif

int RunDiskMargin(const DiskMarginState& state) {
  const FrequencyCommandOptions& st = state.frequency;
  const double skew = ParseSkew(state.skew);
  const FrequencyModel m =
      ResolveFrequencyModel(st, /*uses_points=*/false, /*accepts_sparse=*/true);
  DiskMarginOptions o;
  o.skew = skew;
  DiskMarginReport report;
  std::string name;
  std::string title;
  if (m.sparse) {
    const MarginReport margins = Margins(*m.sparse, m.sparse_margins);
    o.closed_loop_stable = margins.closed_loop_stable;
    o.omega_min_rad_s = m.sparse_margins.omega_min_rad_s;
    o.omega_max_rad_s = m.sparse_margins.omega_max_rad_s;
    report = DiskMargins(*m.sparse->sparse, o);
    name = m.sparse->name;
    title = "Disk margin of " + name;
  } else {
    const FrequencyInputs& in = m.inputs;
    MarginOptions mo = in.margins;
    mo.closed_loop_poles = false;
    o.closed_loop_stable = Margins(in.loop, mo).closed_loop_stable;
    o.omega_min_rad_s = in.margins.omega_min_rad_s;
    o.omega_max_rad_s = in.margins.omega_max_rad_s;
    report = DiskMargins(in.loop, o);
    name = in.input.model.name;
    title = in.Title("Disk margin");
  }
  StagedOutputs out;
  if (!st.csv.empty()) out.WriteText(st.csv, io::DiskMarginCsv(report));
#if LOCUS_HAVE_PLOTS
  if (st.plot.Requested()) out.LinePlot(st.plot, DiskMarginFigure(report, title));
#endif
  out.Commit();
  if (st.json) {
    std::cout << io::DiskMarginCurveToJson(report).dump(2) << "\n";
    return 0;
  }
  std::cout << io::DiskMarginTable(report, name);
  if (!st.csv.empty()) std::cout << "wrote " << st.csv << "\n";
  if (!st.plot.path.empty()) std::cout << "wrote " << st.plot.path << "\n";
  return 0;
}

Runner Setup(CLI::App& sub) {
  auto state = std::make_shared<DiskMarginState>();
  AddFrequencyOptions(
      sub, &state->frequency,
      {.range = "the frequencies in rad/s of the search (default: from the poles, zeros and delay)",
       .points = false,
       .json = "print JSON: the disk margin and the whole curve",
       .csv = "write the curve to FILE: omega_rad_s,alpha,gain_margin_lo,gain_margin_hi,"
              "gain_margin_lo_db,gain_margin_hi_db,phase_margin_deg",
       .plot_axes = {.x = "the frequency in rad/s (logarithmic: LO > 0)",
                     .y = "the disk margin α (the top panel)",
                     .log_x = true}});
  sub.add_option("--skew", state->skew,
                 "skew sigma (default 0, balanced; 1: S-based, alpha = 1/Ms; -1: T-based, "
                 "alpha = 1/Mt)");
  return [state] { return RunDiskMargin(*state); };
}

}  // namespace

LOCUS_COMMAND(Command{.name = "diskmargin",
                      .description = "disk margin (python-control disk_margins, MATLAB "
                                     "diskmargin) and its curve over frequency",
                      .setup = Setup,
                      .order = 32});

}  // namespace locus::cli::diskmargin_command
