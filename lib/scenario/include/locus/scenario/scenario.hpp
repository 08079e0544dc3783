// Scenario files (TOML): a model, its named parameters, the analysis options and the plots.
//
//   description = "Row 6 of Hess's Table 1 with a K/s effective vehicle"
//
//   [parameters]              # named numbers the model may use; sweeps and `solve` vary them
//   K = 0.77
//   tau = 0.5
//
//   [model]                   # exactly one of: expression | poles/zeros/gain | builtin | pilot
//   expression = "K*exp(-tau*s)/s"
//   # zeros = [-1.0, [-0.5, 2.0]]     a number is a real root, [re, im] a conjugate pair re +- im j
//   # poles = [0.0, -2.0]
//   # gain = 3.0                      ZPK gain; delay_s = 0.1 optional
//   # builtin = "hess-row6"           a built-in scenario; [parameters] override its parameters
//   # state_space = { a = "A.mtx", b = "B.mtx", c = "C.mtx" }   a sparse model (Matrix Market
//   # mass_chain = "5000,c=0.02"        files) or the mass-chain generator; optional series =
//   #                                   "EXPR" and pilot = "hess-row6": see sparse_model.hpp
//   # frd = "loop.csv"                  frequency-response data (frd_csv.hpp; relative to the
//   #                                   scenario's folder), optional open_loop_rhp_poles = P and
//   #                                   column = "NAME" (a `locus measure --csv` response); only
//   #                                   bode, nyquist, nichols and margins take it
//   gain_name = "K"           # optional: the parameter that is the loop gain (the locus gain)
//
//   [analysis]                # every key optional
//   delay = "exact"           # or "pade:N"
//   range_rad_s = [0.01, 100.0]
//   points = 400
//   gains = [1e-3, 1e3]
//   at_gain = 0.77
//
//   [[plot]]                  # any number
//   type = "bode"             # bode | nyquist | nichols | rlocus
//   file = "row6-bode.svg"    # relative to the scenario file's folder
//   # optional, for this plot only (each overrides its [analysis] key):
//   # title = "..."                     the figure's title
//   # delay = "pade:3"                  "exact" or "pade:N"
//   # gains = [1e-3, 1e3]               rlocus: the |K| range
//   # window = { re = [-4.0, 1.0], im = [-10.0, 10.0] }   rlocus, exact delay: the s-plane
//   #                                   window traced (default: the dominant region)
//   # xlim = [-4.0, 1.0]                the x axis (rlocus: Re s; bode: omega, rad/s; ...)
//   # ylim = [-3.0, 3.0]                the y axis (rlocus: Im s; bode: magnitude, dB; ...)
//
// Every error (TOML syntax, unknown key, wrong type, missing value, bad value) is an InputError
// with the file, line and column, and the dotted key.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "locus/core/error.hpp"
#include "locus/delay/quasi_polynomial_window.hpp"
#include "locus/model/expression.hpp"
#include "locus/model/state_space.hpp"
#include "locus/scenario/model_source.hpp"

namespace locus {

struct ScenarioAnalysis {
  std::string delay = "exact";  ///< "exact" or "pade:N"
  std::optional<std::pair<double, double>> range_rad_s;
  std::optional<int> points;
  std::optional<std::pair<double, double>> gains;
  std::optional<double> at_gain;
};

/// A sparse model of a scenario (locus/scenario/sparse_model.hpp); file names resolved against the
/// scenario's folder.
struct ScenarioSparseModel {
  std::string a, b, c, d, e;  ///< Matrix Market files (d and e optional)
  double delay_s = 0.0;
  std::optional<int> open_loop_rhp_poles;
  std::string mass_chain;  ///< "N[,key=value...]" (the text after "mass-chain:")
  std::string series;      ///< a transfer-function expression in series (may be empty)
  std::string pilot;       ///< a built-in scenario whose pilot is put in series (may be empty)
  /// An inline dense state space answered through its response function (above
  /// tol::kStateSpaceToTransferMaxStates states, or an ill-conditioned conversion): the model,
  /// and why it is not converted (the reports repeat it).
  std::shared_ptr<const StateSpace> dense;
  std::string dense_reason;
};

/// Frequency-response data of a scenario ([model] frd = "..."; locus/scenario/frd_csv.hpp).
struct ScenarioFrd {
  std::string file;    ///< resolved against the scenario's folder
  std::string column;  ///< model.column ("" none)
  std::optional<int> open_loop_rhp_poles;
};

/// A [[plot]] table. The optional keys apply to this plot only.
struct ScenarioPlot {
  std::string type;                                ///< bode | nyquist | nichols | rlocus
  std::string file;                                ///< resolved against the scenario's folder
  std::string title;                               ///< empty: the command's own title
  std::string delay;                               ///< "exact" or "pade:N"; empty: analysis.delay
  std::optional<std::pair<double, double>> gains;  ///< rlocus only: |K| range (> 0)
  std::optional<SPlaneWindow> window;              ///< rlocus only: the exact-delay locus window
  std::optional<std::pair<double, double>> xlim;   ///< axis limits, low < high
  std::optional<std::pair<double, double>> ylim;
  /// Where each key of the table was (file, line, column, "plot[N].key"), for the messages about
  /// values only the command can judge (a window for a loop without a delay).
  std::map<std::string, InputLocation> where;
  /// where[key], or the file and "plot[N].key" without a line when the key is not there.
  InputLocation Where(const std::string& key) const;
  std::size_t index = 0;  ///< N of plot[N]
  std::string scenario_file;
};

/// A parsed scenario: what to build and how to analyse it. Build() makes the model; sweeps call
/// it again with parameter overrides.
struct Scenario {
  std::string file;
  std::string description;
  Parameters parameters;  ///< [parameters], in file order of keys irrelevant (a map)
  ScenarioAnalysis analysis;
  std::vector<ScenarioPlot> plots;

  // The model recipe (exactly one kind is set).
  /// "expression", "zpk", "builtin", "state_space", "mass_chain", "frd"
  std::string model_kind;
  std::string expression;
  std::vector<Complex> zeros, poles;
  double gain = 1.0;
  double delay_s = 0.0;
  std::string builtin;
  std::string gain_name;
  std::size_t model_line = 0;  ///< where [model] is, for error messages
  ScenarioSparseModel sparse;  ///< for "state_space" and "mass_chain"
  ScenarioFrd frd;             ///< for "frd"

  /// The model with `overrides` applied on top of `parameters` (an override of a name that is
  /// not a parameter is an InputError listing the known ones). Frequency-response data are no
  /// model: InputError (LoadFrdModel of resolve.hpp reads them).
  ModelSource Build(const Parameters& overrides = {}) const;
};

/// Parses a scenario file. Throws InputError (file:line:column, key) on any problem.
Scenario LoadScenarioFile(const std::string& path);
/// Parses scenario text; `name` stands for the file in messages and `base_dir` resolves plot
/// file names.
Scenario ParseScenario(const std::string& text, const std::string& name,
                       const std::string& base_dir = ".");

}  // namespace locus
