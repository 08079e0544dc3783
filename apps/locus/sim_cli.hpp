// Options shared by `locus simulate` and `locus measure`: the scenario, the run, the forcing,
// the remnant, the switch and the manipulator limits, and the progress bar. Every bad value
// throws InputError naming the option (exit 2) before anything is written.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "locus/pilot/scenarios.hpp"
#include "locus/sim/sim.hpp"
#include "plot_option.hpp"

namespace locus::cli {

struct SimCliState {
  std::string scenario;
  std::optional<double> time_s;
  std::optional<double> warmup_s;
  std::optional<double> step_s;
  std::optional<std::uint64_t> seed;
  std::string csv;
  PlotRequest plot;
  std::vector<std::string> parameters;
  std::optional<double> remnant_rms;
  std::string remnant_filter;
  std::optional<double> dwell_s;
  std::optional<double> saturation;
  std::optional<double> rate_limit;
  std::optional<int> components;
  std::string band;
  std::optional<double> shelf_rad_s;
  std::string forcing_csv;
  bool quiet = false;
};

/// Adds SCENARIO and the shared options to `sub` (--csv with `csv_help`; --forcing-csv only when
/// `allow_forcing_csv`).
void AddSimOptions(CLI::App& sub, SimCliState* state, const std::string& csv_help,
                   bool allow_forcing_csv, const PlotAxes& plot_axes = TimeAxes());

/// The pilot/vehicle model of SCENARIO: a built-in pilot scenario name, or a scenario file
/// whose [model] is `builtin = "..."` (its [parameters] override the built-in's), then -p
/// NAME=VALUE overrides on top.
pilot::PilotVehicleModel LoadPilotVehicle(const SimCliState& state, std::string* description);

/// The simulation options and forcing from the parsed state.
sim::SimulationOptions MakeSimOptions(const SimCliState& state);
sim::Forcing MakeForcing(const SimCliState& state, const sim::SimulationOptions& options);

/// A progress bar on stderr when stderr is a terminal (and not --quiet); empty otherwise.
/// Call FinishProgress after the run.
std::function<void(double)> MakeProgress(const SimCliState& state);
void FinishProgress(const SimCliState& state);

}  // namespace locus::cli
