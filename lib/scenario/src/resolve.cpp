// The model resolver (locus/scenario/resolve.hpp) and the two entry points built on it,
// LoadModel (model_source.hpp) and LoadAnyModel (sparse_model.hpp).
#include "locus/scenario/resolve.hpp"

#include <string>

#include "locus/core/error.hpp"
#include "locus/scenario/frd_csv.hpp"
#include "locus/scenario/sparse_model.hpp"
#include "model_source_detail.hpp"

namespace locus {
namespace {

const std::string kChainPrefix = "mass-chain:";

bool StartsWith(const std::string& s, const std::string& prefix) {
  return s.rfind(prefix, 0) == 0;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool SparseKind(const std::string& model_kind) {
  return model_kind == "state_space" || model_kind == "mass_chain";
}

}  // namespace

bool ModelSpec::IsFrd() const {
  if (kind == Kind::kFrd) return true;
  return kind == Kind::kScenarioFile && scenario && scenario->model_kind == "frd";
}

bool ModelSpec::IsSparse() const {
  if (kind == Kind::kMassChain) return true;
  return kind == Kind::kScenarioFile && scenario && SparseKind(scenario->model_kind);
}

std::string ModelSpec::KindName() const {
  switch (kind) {
    case Kind::kBuiltin:
      return "builtin";
    case Kind::kScenarioFile:
      return "scenario-file";
    case Kind::kMassChain:
      return "mass-chain";
    case Kind::kFrd:
      return "frd";
    case Kind::kExpression:
      break;
  }
  return "expression";
}

ModelSpec ParseModelSpec(const std::string& text, const std::string& input_name) {
  ModelSpec m;
  m.text = text;
  m.input_name = input_name;
  if (const pilot::BuiltinScenario* builtin = pilot::FindBuiltinScenario(text)) {
    m.kind = ModelSpec::Kind::kBuiltin;
    m.builtin = builtin;
    return m;
  }
  if (StartsWith(text, kChainPrefix)) {
    m.kind = ModelSpec::Kind::kMassChain;
    m.chain = ParseMassChainSpec(text.substr(kChainPrefix.size()), input_name, &m.sparse_pilot);
    return m;
  }
  if (EndsWith(text, ".toml")) {
    m.kind = ModelSpec::Kind::kScenarioFile;
    m.scenario = LoadScenarioFile(text);
    const Scenario& f = *m.scenario;
    if (f.model_kind == "builtin") m.builtin = pilot::FindBuiltinScenario(f.builtin);
    if (SparseKind(f.model_kind)) m.sparse_pilot = f.sparse.pilot;
    if (f.model_kind == "mass_chain") {
      // A pilot= inside the spec is refused when the model is built ("give the pilot as
      // [model] pilot"), as ParseScenario leaves it.
      std::string ignored;
      m.chain =
          ParseMassChainSpec(f.sparse.mass_chain, text + ", key 'model.mass_chain'", &ignored);
    }
    return m;
  }
  if (EndsWith(text, ".csv")) {
    m.kind = ModelSpec::Kind::kFrd;  // read by LoadFrdModel, with the command's --column
    return m;
  }
  return m;  // an expression, parsed when built
}

ModelSpec ParseDenseModelSpec(const std::string& text, const std::string& input_name) {
  if (StartsWith(text, kChainPrefix) && pilot::FindBuiltinScenario(text) == nullptr) {
    throw InputError({.input = input_name, .position = 0, .text = text},
                     "a mass-chain model is a sparse state-space model: only `locus bode`, "
                     "`locus margins`, `locus nyquist` and `locus nichols` accept one");
  }
  return ParseModelSpec(text, input_name);
}

ModelSource BuildModel(const ModelSpec& spec, const Parameters& parameters) {
  switch (spec.kind) {
    case ModelSpec::Kind::kBuiltin:
      return detail::BuiltinModel(*spec.builtin, spec.input_name, parameters);
    case ModelSpec::Kind::kScenarioFile:
      return spec.scenario->Build(parameters);
    case ModelSpec::Kind::kMassChain:
      return MassChainModel(spec.text, *spec.chain, spec.sparse_pilot, parameters, spec.input_name);
    case ModelSpec::Kind::kFrd:
      RefuseFrdModel(spec.input_name, spec.text);
    case ModelSpec::Kind::kExpression:
      break;
  }
  return detail::ExpressionModel(spec.text, spec.input_name, parameters);
}

void RefuseFrdModel(const std::string& input_name, const std::string& text) {
  throw InputError({.input = input_name, .text = text},
                   "frequency-response data are not a model: only `locus bode`, `locus nyquist`, "
                   "`locus nichols` and `locus margins` accept them");
}

FrequencyResponseData LoadFrdModel(const ModelSpec& spec, const std::string& column,
                                   std::optional<int> open_loop_rhp_poles) {
  FrequencyResponseData d;
  if (spec.kind == ModelSpec::Kind::kFrd) {
    d = LoadFrdCsv(spec.text, column);
  } else {
    LOCUS_ASSERT(spec.IsFrd(), "LoadFrdModel of a model that is no frequency-response data");
    const ScenarioFrd& f = spec.scenario->frd;
    d = LoadFrdCsv(f.file, column.empty() ? f.column : column);
    d.open_loop_rhp_poles = f.open_loop_rhp_poles;
  }
  if (open_loop_rhp_poles) d.open_loop_rhp_poles = open_loop_rhp_poles;
  return d;
}

ModelSource LoadModel(const std::string& spec, const std::string& input_name,
                      const Parameters& parameters) {
  const ModelSpec m = ParseDenseModelSpec(spec, input_name);
  if (m.IsSparse()) {
    throw InputError({.input = input_name, .text = spec},
                     "the scenario holds a sparse state-space model: only `locus bode`, "
                     "`locus margins`, `locus sweep` and `locus solve` accept one");
  }
  return BuildModel(m, parameters);
}

ModelSource LoadAnyModel(const std::string& spec, const std::string& input_name,
                         const Parameters& parameters) {
  return BuildModel(ParseModelSpec(spec, input_name), parameters);
}

}  // namespace locus
