// The builders behind BuildModel (resolve.cpp) for the forms that need no file: a built-in
// scenario's outer loop and a transfer-function expression (model_source.cpp).
#pragma once

#include <string>

#include "locus/model/expression.hpp"
#include "locus/pilot/scenarios.hpp"
#include "locus/scenario/model_source.hpp"

namespace locus::detail {

/// The outer loop L = Y_de Y_p Y_c of a built-in scenario with `parameters` applied, as the
/// header comment of model_source.hpp says.
ModelSource BuiltinModel(const pilot::BuiltinScenario& scenario, const std::string& input_name,
                         const Parameters& parameters);
/// The transfer function of an expression; a mistyped scenario name ("hess-row99") gets both
/// readings in the message.
ModelSource ExpressionModel(const std::string& spec, const std::string& input_name,
                            const Parameters& parameters);

}  // namespace locus::detail
