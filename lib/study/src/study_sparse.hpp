// The measures of one study point on a sparse state-space model (study.hpp, "Sparse targets").
// Internal to the study unit.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "locus/scenario/model_source.hpp"
#include "locus/study/study.hpp"

namespace locus::study::detail {

/// Computes `measures` for `model` (model.sparse set): set(column, value) receives each value,
/// add_error(message) each per-row error. Never throws for a failing analysis.
void EvaluateSparseMeasures(const ModelSource& model, const std::vector<std::string>& measures,
                            const MeasureOptions& options,
                            const std::function<void(const std::string&, double)>& set,
                            const std::function<void(const std::string&)>& add_error);

}  // namespace locus::study::detail
