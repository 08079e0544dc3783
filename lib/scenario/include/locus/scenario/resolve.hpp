// The model resolver: a MODEL argument parsed once into one description (ModelSpec), from which
// every command and every study builds its model (BuildModel) as often as it needs, with
// parameter values applied. The forms (model_source.hpp and sparse_model.hpp say more):
//
//   * a built-in scenario name        "hess-row6"           (locus/pilot/scenarios.hpp)
//   * a mass-chain spec               "mass-chain:N[,key=value...]"   sparse
//   * a scenario file                 "examples/row6-lag.toml" (parsed here, once); sparse when
//                                     its [model] is state_space or mass_chain
//   * a transfer-function expression  "0.77*exp(-0.5*s)/s"   (parsed when built: parameter values
//                                     given with -p are part of the expression)
//   * frequency-response data         "loop.csv" (a MODEL ending in .csv, frd_csv.hpp), or a
//                                     scenario file whose [model] is frd = "loop.csv": only the
//                                     frequency commands take it (LoadFrdModel); BuildModel
//                                     refuses it, naming them
//
// LoadModel (model_source.hpp) and LoadAnyModel (sparse_model.hpp) are ParseModelSpec followed
// by BuildModel; LoadModel refuses the sparse forms, naming the commands that accept them.
#pragma once

#include <optional>
#include <string>

#include "locus/frequency/frd.hpp"
#include "locus/model/expression.hpp"
#include "locus/pilot/scenarios.hpp"
#include "locus/scenario/model_source.hpp"
#include "locus/scenario/scenario.hpp"
#include "locus/sparse/sparse_state_space.hpp"

namespace locus {

struct ModelSpec {
  enum class Kind { kExpression, kBuiltin, kScenarioFile, kMassChain, kFrd };
  Kind kind = Kind::kExpression;
  std::string text{};                ///< the MODEL as given
  std::string input_name = "MODEL";  ///< how errors name it
  /// kBuiltin, or a scenario file whose [model] is builtin = "..." (null otherwise).
  const pilot::BuiltinScenario* builtin = nullptr;
  std::optional<Scenario> scenario{};  ///< kScenarioFile
  /// kMassChain, or a scenario file's mass_chain: the chain's options as written.
  std::optional<MassChainOptions> chain{};
  /// A sparse model's pilot in series: the built-in scenario's name ("" none).
  std::string sparse_pilot{};

  /// A sparse state-space model (mass-chain spec, or a state_space / mass_chain scenario file):
  /// BuildModel sets ModelSource::sparse, and only the response-based analyses apply.
  bool IsSparse() const;
  /// Frequency-response data: a .csv MODEL (kFrd, `text` is the file) or a scenario file whose
  /// [model] is frd.
  bool IsFrd() const;
  /// "expression", "builtin", "scenario-file", "mass-chain" or "frd".
  std::string KindName() const;
};

/// Parses MODEL once: a built-in name, a mass-chain spec (its keys checked), a scenario file
/// (read and checked: ParseScenario builds its model once), else an expression (its text is
/// kept; BuildModel parses it). Throws InputError naming `input_name`, the file, line and key.
ModelSpec ParseModelSpec(const std::string& text, const std::string& input_name = "MODEL");

/// ParseModelSpec for the commands that take no sparse model: a mass-chain spec is refused
/// before its keys are parsed (InputError naming `input_name` at position 0 and the commands
/// that accept one). A scenario file holding a sparse model is returned; callers refuse it
/// with their own wording.
ModelSpec ParseDenseModelSpec(const std::string& text, const std::string& input_name = "MODEL");

/// The model of `spec` with `parameters` applied: overrides of a built-in scenario's or a
/// scenario file's parameters, the names of an expression, or a sparse model's parameters as
/// SparseModelParameters says. Throws InputError for an unknown name or a model that does not
/// build; NumericalError as the model's construction does.
ModelSource BuildModel(const ModelSpec& spec, const Parameters& parameters = {});

/// The data of a frequency-response MODEL (spec.IsFrd()): the CSV read with `column` (empty: a
/// scenario's model.column, else the file's one response), P from `open_loop_rhp_poles` (empty:
/// a scenario's model.open_loop_rhp_poles, else unknown). Throws InputError as frd_csv.hpp says.
FrequencyResponseData LoadFrdModel(const ModelSpec& spec, const std::string& column = "",
                                   std::optional<int> open_loop_rhp_poles = std::nullopt);

/// The refusal of a frequency-response MODEL by a command that needs a model (InputError naming
/// `input_name` and the commands that accept data).
[[noreturn]] void RefuseFrdModel(const std::string& input_name, const std::string& text);

}  // namespace locus
