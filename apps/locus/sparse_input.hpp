// Sparse state-space models as MODEL (locus/scenario/sparse_model.hpp): "mass-chain:N[,...]" or a
// scenario file whose [model] is state_space or mass_chain. `locus bode` and `locus margins`
// accept them; the other commands refuse them through LoadModel with a message saying which do.
#pragma once

#include <optional>
#include <string>

#include "locus/model/expression.hpp"
#include "locus/scenario/model_source.hpp"

namespace locus::cli {

/// The sparse model when `spec` names one, else nullopt (then the transfer-function path
/// applies). Throws InputError like LoadAnyModel for a bad sparse spec or file.
std::optional<ModelSource> LoadSparseModel(const std::string& spec, const Parameters& parameters);

}  // namespace locus::cli
