// The frequency-command family: `locus bode`, `nyquist`, `nichols` and `margins` share one set of
// options (MODEL, -p, --delay, --range, --points, --json, --csv, --plot, --show), one resolution of
// MODEL (parsed once: a sparse state-space loop or the transfer-function inputs with the scenario
// file's [analysis]), and one skeleton for the curve commands (nyquist, nichols).
#pragma once

#include <CLI/CLI.hpp>

#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "figures.hpp"
#include "frequency_inputs.hpp"
#include "locus/core/format.hpp"
#include "locus/frequency/frd.hpp"
#include "locus/frequency/frequency.hpp"
#include "locus/frequency/margins.hpp"
#include "locus/frequency/response_function.hpp"
#include "locus/io/margins_io.hpp"
#include "locus/scenario/model_source.hpp"
#include "locus/sparse/sparse_loop.hpp"
#include "param_option.hpp"
#include "plot_option.hpp"
#include "staged_outputs.hpp"

namespace locus::cli {

/// What the user typed; empty strings mean "not given".
struct FrequencyCommandOptions {
  std::string model;
  std::vector<std::string> parameters;  ///< -p NAME=VALUE
  std::string delay;
  std::string range;
  std::string points;
  std::string csv;
  bool json = false;
  PlotRequest plot;
  std::string column;               ///< --column NAME (frequency-response data)
  std::string open_loop_rhp_poles;  ///< --open-loop-rhp-poles P (frequency-response data)
};

/// The help texts that differ between the commands.
struct FrequencyOptionHelp {
  std::string model = "open loop L(s): an expression, a built-in scenario or a scenario file";
  std::string range = "the frequencies in rad/s (default: from the model)";
  bool points = true;  ///< the command takes --points (margins has no grid)
  std::string json = "print JSON";
  std::string csv{};     ///< what --csv FILE writes
  PlotAxes plot_axes{};  ///< what --xlim and --ylim set on the command's figure
};

/// Adds the family's options to `sub`; the values go to *options, which must outlive the parse.
void AddFrequencyOptions(CLI::App& sub, FrequencyCommandOptions* options,
                         const FrequencyOptionHelp& help);

/// MODEL resolved once: either a sparse state-space loop (`sparse`, its analyses response-based,
/// with `bode` and `margins` holding the command line's range and points) or the
/// transfer-function inputs (`inputs`).
struct FrequencyModel {
  /// Frequency-response data (a .csv MODEL or a scenario's [model] frd): the commands report at
  /// the given points and margins interpolate (locus/frequency/frd.hpp). `frd_range` is --range
  /// (0, 0 when not given).
  std::optional<FrequencyResponseData> frd;
  std::pair<double, double> frd_range{0.0, 0.0};
  std::optional<ModelSource> sparse;
  BodeOptions sparse_bode;       ///< range and points from the command line (sparse only)
  MarginOptions sparse_margins;  ///< range from the command line (sparse only)
  FrequencyInputs inputs;        ///< set when `sparse` is empty
};

/// Checks the options (a bad option is reported before the model is loaded), then parses MODEL
/// once. Frequency-response data (`frd`) take --range, --column and --open-loop-rhp-poles (those
/// two only with data) and refuse --delay, --points and -p: the data are what they are.
/// `accepts_sparse` false refuses a sparse model as the other commands do; for a sparse model
/// --delay, --plot and --show are refused (its delay is always exact, and it has no figure yet).
/// Throws InputError naming the option or the input.
FrequencyModel ResolveFrequencyModel(const FrequencyCommandOptions& options, bool uses_points,
                                     bool accepts_sparse);

/// The table a curve command prints: the grid, the margins of the loop over the curve's range
/// and the closed-loop verdict, the assumptions and notes, and what was written.
void PrintCurveSummary(const std::string& what, const FrequencyInputs& in,
                       const std::vector<double>& omega_rad_s, int base_points, int added_points,
                       const std::string& range_rule, const std::vector<std::string>& notes,
                       const FrequencyCommandOptions& options, const std::string& csv_columns);

/// A curve command (nyquist, nichols): the curve of the loop on the adaptive Bode grid, written
/// as CSV, JSON or a figure, with the summary table by default.
template <class Data>
struct CurveCommand {
  std::string what;         ///< "Nyquist"
  std::string csv_columns;  ///< "omega_rad_s,real,imag"
  Data (*curve)(const TransferFunction& loop, const BodeOptions& options);
  Data (*frd_curve)(const FrequencyResponseData& data, double lo_rad_s, double hi_rad_s);
  Data (*sparse_curve)(const ResponseFunction& loop, const BodeOptions& options);
  std::string (*csv)(const Data& data);
  nlohmann::ordered_json (*json)(const Data& data);
#if LOCUS_HAVE_PLOTS
  plots::Figure (*figure)(const Data& data, std::string title);
#endif
};

/// The summary of a curve command for frequency-response data: the points, the interpolated
/// margins (FrdMargins) and what was written.
void PrintFrdCurveSummary(const std::string& what, const FrequencyResponseData& data,
                          const std::vector<double>& omega_rad_s,
                          const FrequencyCommandOptions& options, const std::string& csv_columns);

/// The summary of a curve command for a sparse (response-based) model: the grid, its margins
/// (response-based, margins.hpp), the model's assumptions and notes, what was written.
void PrintSparseCurveSummary(const std::string& what, const FrequencyModel& model,
                             const std::vector<double>& omega_rad_s, int base_points,
                             int added_points, const std::vector<std::string>& notes,
                             const FrequencyCommandOptions& options,
                             const std::string& csv_columns);

template <class Data>
int RunCurveCommand(const FrequencyCommandOptions& st, const CurveCommand<Data>& command) {
  const FrequencyModel m = ResolveFrequencyModel(st, /*uses_points=*/true, /*accepts_sparse=*/true);
  if (m.sparse) {
    const Data data = command.sparse_curve(*m.sparse->sparse, m.sparse_bode);
    StagedOutputs out;
    if (!st.csv.empty()) out.WriteText(st.csv, command.csv(data));
    out.Commit();
    if (st.json) {
      nlohmann::ordered_json j = command.json(data);
      j["method"] = "response function (" + m.sparse->description + ")";
      std::cout << j.dump(2) << "\n";
      return 0;
    }
    PrintSparseCurveSummary(command.what, m, data.omega_rad_s, data.base_points, data.added_points,
                            data.notes, st, command.csv_columns);
    return 0;
  }
  if (m.frd) {
    const Data data = command.frd_curve(*m.frd, m.frd_range.first, m.frd_range.second);
    StagedOutputs out;
    if (!st.csv.empty()) out.WriteText(st.csv, command.csv(data));
#if LOCUS_HAVE_PLOTS
    if (st.plot.Requested()) {
      out.Plot(st.plot, command.figure(data, command.what + ": " + m.frd->name + " (data)"));
    }
#endif
    out.Commit();
    if (st.json) {
      nlohmann::ordered_json j = command.json(data);
      j["method"] = "frequency-response data (the given points)";
      std::cout << j.dump(2) << "\n";
      return 0;
    }
    PrintFrdCurveSummary(command.what, *m.frd, data.omega_rad_s, st, command.csv_columns);
    return 0;
  }
  const FrequencyInputs& in = m.inputs;
  const Data data = command.curve(in.loop, in.bode);
  StagedOutputs out;
  if (!st.csv.empty()) out.WriteText(st.csv, command.csv(data));
#if LOCUS_HAVE_PLOTS
  if (st.plot.Requested()) out.Plot(st.plot, command.figure(data, in.Title(command.what)));
#endif
  out.Commit();
  if (st.json) {
    nlohmann::ordered_json j = command.json(data);
    j["delay_model"] = in.DelayModel();
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  PrintCurveSummary(command.what, in, data.omega_rad_s, data.base_points, data.added_points,
                    data.range.rule, data.notes, st, command.csv_columns);
  return 0;
}

}  // namespace locus::cli
