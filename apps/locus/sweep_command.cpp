// `locus sweep MODEL -p NAME=START:STOP:COUNT[:log] [-p ...] [-p NAME=VALUE ...] [--measure LIST]
// [--set NAME=VALUE ...] [--delay exact|pade:N] [--jobs N] [--shard I/N] [--out FILE.csv|.json]
// [--json] [--plot FILE]`: the measures of locus/study/study.hpp at every point of a full grid, one
// row per point in grid order whatever --jobs is; a failing point is a row with its error. -p
// (--param) with a range is a grid axis, with a value a parameter fixed at every point (--set is
// its alias). All cores by default; a progress bar on stderr when stderr is a terminal.
// --shard I/N evaluates one of N disjoint slices; `locus merge` joins the slices into the unsharded
// output. Sparse models (mass-chain specs, state_space / mass_chain scenario files) as
// locus/study/study.hpp says.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "frequency_options.hpp"
#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/io/study_io.hpp"
#include "locus/study/study.hpp"
#include "plot_option.hpp"
#include "staged_outputs.hpp"
#include "study_options.hpp"
#if LOCUS_HAVE_PLOTS
#include "locus/plots/line_plot.hpp"
#endif

namespace locus::cli::sweep_command {
namespace {

struct State {
  std::string model;
  std::vector<std::string> params;
  std::string measures = "all";
  std::vector<std::string> set;
  std::string delay = "exact";
  int jobs = 0;
  std::string shard = "1/1";
  std::string out;
  bool json = false;
  bool no_progress = false;
  PlotRequest plot;
};

/// "phase_margin_deg" -> "phase margin (deg)".
std::string AxisLabel(const std::string& column) {
  static const std::vector<std::pair<std::string, std::string>> kUnits = {
      {"_rad_s", "rad/s"}, {"_1_s", "1/s"}, {"_deg", "deg"}, {"_db", "dB"}, {"_s", "s"}};
  std::string name = column;
  std::string unit;
  for (const auto& [suffix, u] : kUnits) {
    if (name.size() > suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      name.resize(name.size() - suffix.size());
      unit = u;
      break;
    }
  }
  for (char& c : name) {
    if (c == '_') c = ' ';
  }
  return unit.empty() ? name : name + " (" + unit + ")";
}

#if LOCUS_HAVE_PLOTS
/// Each numeric measure against the first parameter; one curve per combination of the others.
plots::LinePlot SweepFigure(const study::SweepResult& r) {
  plots::LinePlot fig;
  fig.title = "locus sweep " + r.scenario;
  fig.x_label = AxisLabel(r.parameter_columns[0]);
  fig.log_x = r.grid.axes[0].log;
  for (std::size_t c = 0; c < r.measure_columns.size() && fig.panels.size() < 8; ++c) {
    if (study::IsBooleanColumn(r.measure_columns[c])) continue;
    plots::LinePanel panel;
    panel.y_label = AxisLabel(r.measure_columns[c]);
    std::map<std::vector<double>, std::size_t> group;
    for (const auto& row : r.rows) {
      const std::vector<double> others(row.parameters.begin() + 1, row.parameters.end());
      auto [it, fresh] = group.emplace(others, panel.series.size());
      if (fresh) {
        plots::LineSeries s;
        for (std::size_t a = 1; a < row.parameters.size(); ++a) {
          s.label += (a > 1 ? ", " : "") + r.grid.axes[a].name + " = " +
                     locus::Format(row.parameters[a], 4);
        }
        panel.series.push_back(s);
      }
      auto& s = panel.series[it->second];
      s.x.push_back(row.parameters[0]);
      const double v = row.values[c];
      s.y.push_back(std::isfinite(v) ? v : std::nan(""));
    }
    if (panel.series.size() > 8) {
      for (auto& s : panel.series) s.label.clear();
    }
    fig.panels.push_back(std::move(panel));
  }
  return fig;
}
#endif

int RunSweep(const State& s) {
  // -p NAME=START:STOP:COUNT[:log] is a grid axis, -p NAME=VALUE (or --set) a fixed value.
  std::vector<study::ParameterAxis> axes;
  std::vector<std::string> fixed_assignments;
  for (const auto& p : s.params) {
    const std::size_t eq = p.find('=');
    if (eq != std::string::npos && p.find(':', eq) == std::string::npos) {
      fixed_assignments.push_back(p);
    } else {
      axes.push_back(study::ParseParameterAxis(p, "--param"));
    }
  }
  const Parameters fixed = FixedParameters(fixed_assignments, s.set);
  const Parameters by_p = ParseParamAssignments(fixed_assignments);
  for (const auto& a : axes) {
    if (fixed.contains(a.name)) {
      throw InputError({.input = by_p.contains(a.name) ? "--param" : "--set", .key = a.name},
                       "'" + a.name + "' is both swept (-p " + a.name +
                           "=START:STOP:COUNT) and fixed (-p " + a.name + "=VALUE or --set)");
    }
  }
  if (axes.empty()) {
    throw InputError({.input = "--param"},
                     "no grid axis: give at least one -p NAME=START:STOP:COUNT[:log] (a -p "
                     "NAME=VALUE fixes a value)");
  }
  const study::StudyTarget target = study::StudyTarget::Load(s.model, "MODEL");
  const study::Grid grid = study::MakeGrid(std::move(axes));
  const std::vector<std::string> measures =
      study::ParseMeasureList(s.measures, target.IsPilot(), "--measure");
  const std::string format =
      s.out.empty() ? (s.json ? "json" : "csv") : OutputFormat(s.out, "--out");
  study::SweepOptions options;
  options.jobs = s.jobs;
  std::tie(options.shard_index, options.shard_count) = study::ParseShard(s.shard, "--shard");
  options.measure.pade_order = ParseDelayModel(s.delay);
  options.fixed = fixed;
  std::unique_ptr<ProgressBar> bar;
  if (!s.no_progress && isatty(fileno(stderr)) != 0) {
    bar = std::make_unique<ProgressBar>("sweep");
    options.progress = [&bar](std::size_t done, std::size_t total) { bar->Update(done, total); };
  }
  const study::SweepResult result = study::RunSweep(target, grid, measures, options);
  bar.reset();
  const std::string text = format == "json" ? io::SweepToJson(result) : io::SweepToCsv(result);
  // All or nothing: the output file and the plot are staged and moved into place together.
  StagedOutputs outputs;
#if LOCUS_HAVE_PLOTS
  if (s.plot.Requested()) outputs.LinePlot(s.plot, SweepFigure(result));
#endif
  if (!s.out.empty()) outputs.WriteText(s.out, text);
  outputs.Commit();
  if (s.out.empty()) std::cout << text;
  std::size_t failed = 0;
  for (const auto& row : result.rows) failed += row.error.empty() ? 0 : 1;
  if (failed > 0) {
    std::cerr << "locus: note: " << failed << " of " << result.rows.size()
              << " points have an error (see the error column)\n";
  }
  return 0;
}

Runner Setup(CLI::App& sub) {
  auto s = std::make_shared<State>();
  sub.add_option("MODEL", s->model,
                 "a built-in scenario (hess-row6), a scenario file (.toml) or an expression whose "
                 "identifiers are the parameters (\"K/(s*(s+1)*(s+2))\"), or a sparse model: "
                 "\"mass-chain:N,...\" (parameters n, m, k, c, mu, gain and, with pilot=NAME, "
                 "the pilot's K_e, K2, T1, tau0, ...) or a state_space / mass_chain scenario file "
                 "(its [parameters] and its pilot's)")
      ->required();
  sub.add_option("-p,--param", s->params,
                 "repeatable: NAME=RANGE, RANGE = START:STOP:COUNT[:log], a grid axis (first "
                 "axis slowest); NAME=VALUE, a parameter fixed at every point, as in every "
                 "command")
      ->required()
      ->type_name("NAME=RANGE|NAME=VALUE");
  std::string names;
  for (const auto& m : study::ListMeasures()) names += (names.empty() ? "" : ", ") + m.name;
  sub.add_option("--measure", s->measures, "comma-separated measures (default all): " + names)
      ->type_name("LIST");
  sub.add_option("--set", s->set,
                 "repeatable: a parameter fixed at every point (the same as -p "
                 "NAME=VALUE)")
      ->type_name("NAME=VALUE");
  sub.add_option("--delay", s->delay, "exact (default) or pade:N for the loop's delay");
  sub.add_option("--jobs", s->jobs, "threads (default: all cores)")->check(CLI::Range(0, 4096));
  sub.add_option("--shard", s->shard, "evaluate only the I-th of N disjoint slices")
      ->type_name("I/N");
  sub.add_option("--out", s->out, "write FILE.csv or FILE.json (default: CSV on stdout)")
      ->type_name("FILE");
  sub.add_flag("--json", s->json, "JSON on stdout instead of CSV");
  sub.add_flag("--no-progress", s->no_progress, "no progress bar even on a terminal");
  AddPlotOptions(sub, &s->plot,
                 {.x = "the first swept parameter (the first -p NAME=RANGE)",
                  .y = "the first measure (the top panel)",
                  .log_x = false});
  return [s] { return RunSweep(*s); };
}

}  // namespace

LOCUS_COMMAND(Command{.name = "sweep",
                      .description = "measures over a grid of scenario parameters, on all cores",
                      .setup = Setup,
                      .order = 60});

}  // namespace locus::cli::sweep_command
