// Options and output shared by `locus step`, `locus impulse` and `locus lsim`
// (locus/sim/time_response.hpp): MODEL, --closed-loop, --gain K, --time T, --step DT, -p,
// --csv FILE, --json[=FILE], --plot FILE. Every output is staged and written all or nothing.
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

#include "json_option.hpp"
#include "plot_option.hpp"

namespace locus::cli {

enum class ResponseKind { kStep, kImpulse, kInput };

struct TimeResponseCliState {
  std::string model;
  bool closed_loop = false;
  std::optional<double> gain;
  std::optional<double> time_s;
  std::optional<double> step_s;
  std::vector<std::string> parameters;
  std::string input;  ///< lsim --input FILE.csv
  std::string csv;
  JsonTarget json;    ///< --json[=FILE]
  std::string delay;  ///< --delay exact|pade:N
  PlotRequest plot;
};

/// Adds the options of `kind` to `sub`.
void AddTimeResponseOptions(CLI::App& sub, TimeResponseCliState* state, ResponseKind kind);

/// Runs the command: loads MODEL, computes the response, writes the outputs, prints a summary.
int RunTimeResponse(const TimeResponseCliState& state, ResponseKind kind);

}  // namespace locus::cli
