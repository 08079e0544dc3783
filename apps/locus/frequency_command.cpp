#include "frequency_command.hpp"

#include "frequency_options.hpp"
#include "locus/core/error.hpp"
#include "locus/frequency/tolerances.hpp"
#include "locus/scenario/resolve.hpp"
#include "locus/scenario/sparse_model.hpp"

namespace locus::cli {

void AddFrequencyOptions(CLI::App& sub, FrequencyCommandOptions* o,
                         const FrequencyOptionHelp& help) {
  sub.add_option("MODEL", o->model, help.model)->required();
  AddParamOption(sub, &o->parameters);
  sub.add_option("--delay", o->delay,
                 "exact (default) or pade:N to replace the delay by its [N/N] Pade approximant");
  sub.add_option("--range", o->range, help.range);
  if (help.points) {
    sub.add_option("--points", o->points,
                   "base log-spaced points (default " + std::to_string(tol::kBodeDefaultPoints) +
                       "); the adaptive grid adds more");
  }
  sub.add_flag("--json", o->json, help.json);
  sub.add_option("--csv", o->csv, help.csv);
  AddPlotOptions(sub, &o->plot, help.plot_axes);
  sub.add_option("--column", o->column,
                 "frequency-response data: the response NAME of a file holding several (columns "
                 "NAME_db,NAME_deg as `locus measure --csv` writes, or NAME_re,NAME_im)")
      ->type_name("NAME");
  sub.add_option("--open-loop-rhp-poles", o->open_loop_rhp_poles,
                 "frequency-response data: P, the open-loop poles in the right half-plane, for "
                 "the Nyquist verdict (unknown without it: the verdict is undecided)")
      ->type_name("P");
}

namespace {

// A frequency-response MODEL: its options checked, the data read.
FrequencyModel ResolveFrd(const FrequencyCommandOptions& o, const ModelSpec& spec,
                          const std::optional<std::pair<double, double>>& range,
                          std::optional<int> rhp) {
  for (const auto& [given, name] :
       {std::pair<bool, const char*>{!o.delay.empty(), "--delay"},
        std::pair<bool, const char*>{!o.points.empty(), "--points"},
        std::pair<bool, const char*>{!o.parameters.empty(), "-p/--param"}}) {
    if (given) {
      throw InputError({.input = name},
                       "not with frequency-response data (MODEL " + o.model +
                           "): the data are the given points, their delay included");
    }
  }
  FrequencyModel out;
  out.frd = LoadFrdModel(spec, o.column, rhp);
  if (range) out.frd_range = *range;
  return out;
}

}  // namespace

FrequencyModel ResolveFrequencyModel(const FrequencyCommandOptions& o, bool uses_points,
                                     bool accepts_sparse) {
  // Options first: a bad option is reported before the model is loaded.
  if (!o.delay.empty()) (void)ParseDelayModel(o.delay);
  std::optional<std::pair<double, double>> range;
  if (!o.range.empty()) range = ParseRange(o.range);
  std::optional<int> points;
  if (uses_points && !o.points.empty()) {
    points = ParseCount(o.points, "--points", 2, tol::kBodeMaxPoints);
  }
  std::optional<int> rhp;
  if (!o.open_loop_rhp_poles.empty()) {
    rhp = ParseCount(o.open_loop_rhp_poles, "--open-loop-rhp-poles", 0, 999999999);
  }
  const ModelSpec spec = accepts_sparse ? ParseModelSpec(o.model) : ParseDenseModelSpec(o.model);
  if (spec.IsFrd()) return ResolveFrd(o, spec, range, rhp);
  if (!o.column.empty() || rhp) {
    throw InputError({.input = o.column.empty() ? "--open-loop-rhp-poles" : "--column"},
                     "only with frequency-response data (a MODEL ending in .csv, or a scenario "
                     "whose [model] is frd)");
  }
  const Parameters parameters = ParseParamAssignments(o.parameters);
  FrequencyModel out;
  if (spec.IsSparse() && accepts_sparse) {
    if (!o.delay.empty() || o.plot.Requested()) {
      throw InputError({.input = "MODEL", .text = o.model},
                       "--delay, --plot and --show are not available for a sparse state-space "
                       "model (its delay is always exact)");
    }
    out.sparse = BuildModel(spec, parameters);
    if (range) {
      out.sparse_bode.omega_min_rad_s = out.sparse_margins.omega_min_rad_s = range->first;
      out.sparse_bode.omega_max_rad_s = out.sparse_margins.omega_max_rad_s = range->second;
    }
    if (points) out.sparse_bode.points = *points;
    return out;
  }
  out.inputs = ResolveFrequencyInputs(spec, o.delay, o.range, uses_points ? o.points : "",
                                      uses_points, parameters);
  return out;
}

void PrintCurveSummary(const std::string& what, const FrequencyInputs& in,
                       const std::vector<double>& omega_rad_s, int base_points, int added_points,
                       const std::string& range_rule, const std::vector<std::string>& notes,
                       const FrequencyCommandOptions& options, const std::string& csv_columns) {
  MarginOptions mo = in.margins;
  mo.omega_min_rad_s = omega_rad_s.front();
  mo.omega_max_rad_s = omega_rad_s.back();
  const MarginReport margins = Margins(in.input.model.loop, mo);
  std::cout << what << " curve of " << in.input.model.name << " (" << in.DelayModel() << " delay)\n"
            << "  " << omega_rad_s.size() << " points (" << base_points << " base, " << added_points
            << " adaptive) from " << locus::Format(omega_rad_s.front()) << " to "
            << locus::Format(omega_rad_s.back()) << " rad/s (" << range_rule << ")\n";
  std::cout << io::MarginsTable(margins, in.input.model.name);
  for (const std::string& a : in.input.model.assumptions) std::cout << "  - assumes: " << a << "\n";
  for (const std::string& n : notes) std::cout << "  - note: " << n << "\n";
  if (!options.csv.empty()) std::cout << "wrote " << options.csv << " (" << csv_columns << ")\n";
  if (!options.plot.path.empty()) std::cout << "wrote " << options.plot.path << "\n";
}

}  // namespace locus::cli

namespace locus::cli {

void PrintFrdCurveSummary(const std::string& what, const FrequencyResponseData& data,
                          const std::vector<double>& omega_rad_s,
                          const FrequencyCommandOptions& options, const std::string& csv_columns) {
  const MarginReport margins = FrdMargins(data);
  std::cout << what << " curve of " << data.name << " (frequency-response data)\n"
            << "  " << omega_rad_s.size() << " of the " << data.Size() << " given points, from "
            << locus::Format(omega_rad_s.front()) << " to " << locus::Format(omega_rad_s.back())
            << " rad/s\n";
  std::cout << io::MarginsTable(margins, data.name);
  if (!options.csv.empty()) std::cout << "wrote " << options.csv << " (" << csv_columns << ")\n";
  if (!options.plot.path.empty()) std::cout << "wrote " << options.plot.path << "\n";
}

}  // namespace locus::cli

namespace locus::cli {

void PrintSparseCurveSummary(const std::string& what, const FrequencyModel& model,
                             const std::vector<double>& omega_rad_s, int base_points,
                             int added_points, const std::vector<std::string>& notes,
                             const FrequencyCommandOptions& options,
                             const std::string& csv_columns) {
  const ModelSource& source = *model.sparse;
  const MarginReport margins = Margins(source, model.sparse_margins);
  std::cout << what << " curve of " << source.name << " (" << source.description << ")\n"
            << "  " << omega_rad_s.size() << " points (" << base_points << " base, " << added_points
            << " adaptive) from " << locus::Format(omega_rad_s.front()) << " to "
            << locus::Format(omega_rad_s.back()) << " rad/s\n";
  std::cout << io::MarginsTable(margins, source.name);
  for (const std::string& a : source.assumptions) std::cout << "  - assumes: " << a << "\n";
  for (const std::string& n : notes) std::cout << "  - note: " << n << "\n";
  if (!options.csv.empty()) std::cout << "wrote " << options.csv << " (" << csv_columns << ")\n";
}

}  // namespace locus::cli
