// Resolving a MODEL argument: every command accepts the same forms wherever it takes a model.
//
//   * a transfer-function expression           "0.77*exp(-0.5*s)/s"
//   * the name of a built-in scenario           "hess-row6" (see `locus scenarios`)
//   * a scenario file                           "examples/row6.toml"
//
// The result is the open loop L(s) at its nominal gain, with the name of the loop gain (the
// root-locus gain variable) and the assumptions the model rests on, so that every output can
// name them.
//
// Built-in scenarios (locus/pilot/scenarios.hpp): `parameters` override the scenario's named
// parameters (an unknown name is an InputError listing the valid ones). The loop is the outer
// loop L = Y_de Y_p Y_c of the structural model, kind "builtin", gain_name the visual gain
// (K_e for P1 = 0, K_edot for P1 = 1, visual_gain_scale for 0 < P1 < 1) at its nominal value.
// With one delay the delay is exact. With two delays in parallel (0 < P1 < 1, tau1 > 0: rows
// 1-3) the common delay tau0 stays exact and the relative delay tau1 is replaced by its [N/N]
// Pade approximant, N = tol::kScenarioRelativeDelayPadeOrder; the assumptions say so. A zero
// nominal gain (for example K_e = 0 with P1 = 0) is an InputError: the loop would be zero.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "locus/core/transfer_function.hpp"
#include "locus/model/expression.hpp"
#include "locus/pilot/tolerances.hpp"

namespace locus {

class SparseLoop;  // locus/frequency/response_function.hpp

struct ModelSource {
  TransferFunction loop;                 ///< L(s) at the nominal gain, exact delays kept
  std::string kind;                      ///< "expression", "builtin", "scenario-file"
  std::string name;                      ///< the text, scenario name or file name as given
  std::string description;               ///< one line
  std::string gain_name = "K";           ///< the root-locus gain variable: L = gain * G
  double nominal_gain = 1.0;             ///< its value in `loop`
  std::vector<std::string> assumptions;  ///< what the model rests on, for reports
  /// Set for a sparse state-space model (locus/scenario/sparse_model.hpp: LoadAnyModel); `loop` is
  /// then zero and only the analyses of sparse_model.hpp apply. LoadModel never sets it (it refuses
  /// a scenario file with a sparse model, naming the commands that accept one).
  std::shared_ptr<const SparseLoop> sparse;
};

/// Resolves `spec` (see above). `input_name` is how errors name the argument ("MODEL").
/// Throws InputError for anything that is none of the forms, naming the position.
ModelSource LoadModel(const std::string& spec, const std::string& input_name = "MODEL",
                      const Parameters& parameters = {});

}  // namespace locus
