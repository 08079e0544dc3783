#include "sparse_input.hpp"

#include "locus/scenario/scenario.hpp"
#include "locus/scenario/sparse_model.hpp"

namespace locus::cli {

std::optional<ModelSource> LoadSparseModel(const std::string& spec, const Parameters& parameters) {
  if (spec.rfind("mass-chain:", 0) == 0) return LoadAnyModel(spec, "MODEL", parameters);
  const std::string ext = ".toml";
  if (spec.size() > ext.size() && spec.compare(spec.size() - ext.size(), ext.size(), ext) == 0) {
    const Scenario s = LoadScenarioFile(spec);
    if (s.model_kind == "state_space" || s.model_kind == "mass_chain") {
      return LoadAnyModel(spec, "MODEL", parameters);
    }
  }
  return std::nullopt;
}

}  // namespace locus::cli
