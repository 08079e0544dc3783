// Options shared by `locus simulate` and `locus measure` (sim_cli.hpp).
#include "sim_cli.hpp"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/model/expression.hpp"
#include "locus/scenario/scenario.hpp"
#include "param_option.hpp"

namespace locus::cli {
namespace {

double Number(const std::string& text, const std::string& option) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(begin, &end);
  if (text.empty() || end != begin + text.size() || errno == ERANGE || !std::isfinite(x)) {
    throw InputError({.input = option, .text = text}, "'" + text + "' is not a finite number");
  }
  return x;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool ShowProgress(const SimCliState& state) {
  return !state.quiet && isatty(fileno(stderr)) != 0;
}

}  // namespace

void AddSimOptions(CLI::App& sub, SimCliState* s, const std::string& csv_help,
                   bool allow_forcing_csv, const PlotAxes& plot_axes) {
  const sim::SimulationOptions d;
  sub.add_option("SCENARIO", s->scenario,
                 "a built-in pilot scenario (locus scenarios) or a scenario file with [model] "
                 "builtin = \"...\"")
      ->required();
  sub.add_option(
      "--time", s->time_s,
      "simulated seconds, warm-up included (default " + locus::Format(d.duration_s) + ")");
  sub.add_option("--warmup", s->warmup_s,
                 "seconds before the measurement window (default " + locus::Format(d.warmup_s) +
                     "); the sines have integer periods in the rest");
  sub.add_option("--step", s->step_s,
                 "fixed step DT in s (default " + locus::Format(d.step_s) + ")");
  sub.add_option("--seed", s->seed, "seed of the random switch and remnant (default 1)")
      ->check(CLI::Validator(
          [](std::string& text) {
            // Checked as written: the conversion to an unsigned integer would wrap "-1" and
            // saturate values beyond 2^64 - 1.
            const bool digits = !text.empty() && text.size() <= 20 &&
                                text.find_first_not_of("0123456789") == std::string::npos;
            errno = 0;
            if (digits) (void)std::strtoull(text.c_str(), nullptr, 10);
            if (!digits || errno == ERANGE) {
              return "--seed: '" + text + "' is not an integer from 0 to 18446744073709551615";
            }
            return std::string();
          },
          "SEED", "seed"));
  sub.add_option("--csv", s->csv, csv_help);
  AddPlotOptions(sub, &s->plot, plot_axes);
  sub.add_option("-p,--param", s->parameters,
                 "override a scenario parameter (repeatable), e.g. P1=0");
  sub.add_option("--remnant-rms", s->remnant_rms,
                 "remnant standard deviation at the pilot's output (default 0: none)");
  sub.add_option("--remnant-filter", s->remnant_filter,
                 "remnant shaping filter H(s), strictly proper and stable (default 1/(0.1*s+1))");
  sub.add_option("--dwell", s->dwell_s,
                 "mean dwell time in switch position 1 (error rate), s (default " +
                     locus::Format(d.switch_dwell_s) + ")");
  sub.add_option("--saturation", s->saturation, "manipulator saturation |u_v| <= X (default none)");
  sub.add_option("--rate-limit", s->rate_limit,
                 "manipulator rate limit |du_v/dt| <= X per s (default none)");
  sub.add_option("--components", s->components, "sines in the command (default 10)");
  sub.add_option("--band", s->band, "the frequency band of the sines in rad/s (default 0.3:15)");
  sub.add_option("--shelf", s->shelf_rad_s,
                 "sines above this frequency (rad/s) get 1/10 of the amplitude (default 1.5)");
  if (allow_forcing_csv) {
    sub.add_option("--forcing-csv", s->forcing_csv,
                   "command from a CSV file time_s,value (header line; linear interpolation) "
                   "instead of the sum of sines");
  }
  sub.add_flag("--quiet", s->quiet, "no progress bar");
}

pilot::PilotVehicleModel LoadPilotVehicle(const SimCliState& state, std::string* description) {
  Parameters overrides;
  for (const auto& [name, value] : ParseParamAssignments(state.parameters)) overrides[name] = value;
  if (const pilot::BuiltinScenario* b = pilot::FindBuiltinScenario(state.scenario)) {
    *description = b->name + ": " + b->description;
    return b->Build(overrides, "SCENARIO");
  }
  if (EndsWith(state.scenario, ".toml")) {
    const Scenario sc = LoadScenarioFile(state.scenario);
    if (sc.model_kind != "builtin") {
      throw InputError({.input = state.scenario, .line = sc.model_line, .key = "model"},
                       "a simulation needs a pilot model: [model] builtin = \"hess-row...\" "
                       "(this file's model is a " +
                           sc.model_kind + ")");
    }
    const pilot::BuiltinScenario* b = pilot::FindBuiltinScenario(sc.builtin);
    if (b == nullptr) {
      throw InputError({.input = state.scenario, .key = "model.builtin", .text = sc.builtin},
                       "not a built-in scenario (see locus scenarios)");
    }
    Parameters values = sc.parameters;
    for (const auto& [k, v] : overrides) values[k] = v;
    *description = state.scenario + " (" + b->name + ")" +
                   (sc.description.empty() ? "" : ": " + sc.description);
    return b->Build(values, state.scenario);
  }
  throw InputError({.input = "SCENARIO", .text = state.scenario},
                   "not a built-in pilot scenario (see locus scenarios) nor a .toml scenario "
                   "file");
}

sim::SimulationOptions MakeSimOptions(const SimCliState& s) {
  sim::SimulationOptions o;
  if (s.time_s) o.duration_s = *s.time_s;
  if (s.warmup_s) o.warmup_s = *s.warmup_s;
  if (s.step_s) o.step_s = *s.step_s;
  if (s.seed) o.seed = *s.seed;
  if (s.remnant_rms) o.remnant.rms = *s.remnant_rms;
  if (!s.remnant_filter.empty()) {
    o.remnant.filter = ParseTransferFunction(s.remnant_filter, {}, "--remnant-filter");
  }
  if (s.dwell_s) o.switch_dwell_s = *s.dwell_s;
  if (s.saturation) o.limits.saturation = *s.saturation;
  if (s.rate_limit) o.limits.rate_limit_per_s = *s.rate_limit;
  std::string why;
  if (!o.IsValid(&why)) {
    // Name the option behind the field.
    std::string option = "options";
    if (why.rfind("step", 0) == 0) option = "--step";
    if (why.rfind("duration", 0) == 0 || why.find("window") != std::string::npos) {
      option = "--time";
    }
    if (why.find("too many steps") != std::string::npos) option = "--time";
    if (why.rfind("warmup", 0) == 0) option = "--warmup";
    if (why.rfind("switch", 0) == 0) option = "--dwell";
    if (why.rfind("remnant", 0) == 0) option = "--remnant-rms";
    if (why.find("saturation") != std::string::npos) option = "--saturation";
    if (why.find("rate_limit") != std::string::npos) option = "--rate-limit";
    throw InputError({.input = option}, why);
  }
  return o;
}

sim::Forcing MakeForcing(const SimCliState& s, const sim::SimulationOptions& o) {
  if (!s.forcing_csv.empty()) return sim::LoadForcingCsv(s.forcing_csv);
  sim::SumOfSinesDesign design;
  if (s.components) design.components = *s.components;
  if (!s.band.empty()) {
    const std::size_t colon = s.band.find(':');
    if (colon == std::string::npos) {
      throw InputError({.input = "--band", .text = s.band}, "expected WMIN:WMAX in rad/s");
    }
    design.omega_min_rad_s = Number(s.band.substr(0, colon), "--band");
    design.omega_max_rad_s = Number(s.band.substr(colon + 1), "--band");
  }
  if (s.shelf_rad_s) design.shelf_rad_s = *s.shelf_rad_s;
  std::string why;
  if (!design.IsValid(&why)) {
    const char* option = why.rfind("shelf", 0) == 0 ? "--shelf" : "--band";
    if (why.rfind("components", 0) == 0) option = "--components";
    throw InputError({.input = option}, why);
  }
  sim::Forcing f;
  // The window exactly as Simulate forms it: (round(T/dt) - round(W/dt)) steps.
  const double window = static_cast<double>(std::llround(o.duration_s / o.step_s) -
                                            std::llround(o.warmup_s / o.step_s)) *
                        o.step_s;
  try {
    f.sines = sim::DesignSumOfSines(design, window);
  } catch (const InputError& e) {
    if (e.message().rfind("components:", 0) != 0) throw;
    throw InputError({.input = "--components", .text = std::to_string(design.components)},
                     e.message().substr(12));
  }
  f.description = std::to_string(design.components) + " sines, " +
                  locus::Format(design.omega_min_rad_s) + " to " +
                  locus::Format(design.omega_max_rad_s) + " rad/s (prime cycle counts), shelf at " +
                  locus::Format(design.shelf_rad_s) + " rad/s";
  return f;
}

std::function<void(double)> MakeProgress(const SimCliState& state) {
  if (!ShowProgress(state)) return {};
  return [](double fraction) {
    const int width = 40;
    const int filled = static_cast<int>(fraction * width);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.append(static_cast<std::size_t>(width - filled), ' ');
    std::fprintf(stderr, "\r[%s] %3d%%", bar.c_str(), static_cast<int>(fraction * 100.0 + 0.5));
    std::fflush(stderr);
  };
}

void FinishProgress(const SimCliState& state) {
  if (ShowProgress(state)) std::fprintf(stderr, "\n");
}

}  // namespace locus::cli
