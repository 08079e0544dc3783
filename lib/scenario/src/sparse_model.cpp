// Sparse models as MODEL arguments: pilot factors, scenario-file and mass-chain models,
// LoadAnyModel and the Bode/Margins dispatch.
#include "locus/scenario/sparse_model.hpp"

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/model/expression.hpp"
#include "locus/pilot/scenarios.hpp"
#include "locus/pilot/tolerances.hpp"

namespace locus {

namespace {

void RequireShape(const SparseMatrixD& m, long rows, long cols, const std::string& file,
                  const std::string& what) {
  if (m.rows() != rows || m.cols() != cols) {
    throw InputError({.input = file, .line = 1}, what + " must be " + std::to_string(rows) + "x" +
                                                     std::to_string(cols) + ", the file holds " +
                                                     std::to_string(m.rows()) + "x" +
                                                     std::to_string(m.cols()));
  }
}

SparseLoop MakeLoop(const SparseStateSpace& plant, const std::string& series,
                    const std::string& pilot, const Parameters& values,
                    const Parameters& pilot_values, const std::string& input_name,
                    std::vector<std::string>* assumptions) {
  TransferFunction factor = TransferFunction::Gain(1.0);
  if (!pilot.empty()) factor = factor * PilotFactor(pilot, input_name, assumptions, pilot_values);
  if (!series.empty()) {
    const TransferFunction s = ParseTransferFunction(series, values, input_name + ", key 'series'");
    factor = factor * s;
    assumptions->push_back("in series: " + s.ToString());
  }
  return SparseLoop(plant, factor);
}

const std::vector<std::string>& ChainKeys() {
  static const std::vector<std::string> kKeys = {"n", "m", "k", "c", "mu", "gain"};
  return kKeys;
}

/// The parameter table of a sparse model (see SparseModelParameters).
std::map<std::string, std::string> ParameterTable(bool chain, const std::string& pilot,
                                                  const Parameters& file_parameters) {
  std::map<std::string, std::string> out;
  for (const auto& [name, value] : file_parameters) out[name] = "series";
  const auto add = [&](const std::string& name, const std::string& part) {
    const auto [it, fresh] = out.emplace(name, part);
    if (!fresh && it->second != part) it->second = it->second + "+" + part;
  };
  if (chain) {
    for (const auto& key : ChainKeys()) add(key, "chain");
  }
  if (!pilot.empty()) {
    for (const auto& name : pilot::StructuralModelParameterNames()) {
      if (name != "k" || !chain) add(name, "pilot");
    }
  }
  return out;
}

struct SplitValues {
  Parameters chain, pilot, series;
};

/// Sorts `overrides` into the parts of the model they change; InputError for a name that is no
/// parameter or that two parts use.
SplitValues SplitOverrides(const Parameters& overrides, bool chain, const std::string& pilot,
                           const Parameters& file_parameters, const std::string& input_name) {
  const std::map<std::string, std::string> table = ParameterTable(chain, pilot, file_parameters);
  SplitValues out;
  for (const auto& [name, value] : overrides) {
    const auto it = table.find(name);
    if (it == table.end()) {
      std::string known;
      for (const auto& [k, part] : table) known += (known.empty() ? "" : ", ") + k;
      throw InputError({.input = input_name, .key = name},
                       "not a parameter of this sparse model (its parameters: " +
                           (known.empty() ? std::string("none") : known) + ")");
    }
    if (it->second == "chain")
      out.chain[name] = value;
    else if (it->second == "pilot")
      out.pilot[name] = value;
    else if (it->second == "series")
      out.series[name] = value;
    else {
      throw InputError({.input = input_name, .key = name},
                       "the name is used by two parts of the model (" + it->second +
                           "): rename the [parameters] entry");
    }
  }
  return out;
}

}  // namespace

std::map<std::string, std::string> SparseModelParameters(bool mass_chain, const std::string& pilot,
                                                         const Parameters& file_parameters) {
  return ParameterTable(mass_chain, pilot, file_parameters);
}

TransferFunction PilotFactor(const std::string& name, const std::string& input_name,
                             std::vector<std::string>* assumptions, const Parameters& overrides) {
  const pilot::BuiltinScenario* scenario = pilot::FindBuiltinScenario(name);
  if (scenario == nullptr) {
    std::string names;
    for (const auto& s : pilot::ListBuiltinScenarios())
      names += (names.empty() ? "" : ", ") + s.name;
    throw InputError({.input = input_name, .key = "pilot", .text = name},
                     "not a built-in scenario (" + names + ")");
  }
  const pilot::PilotVehicleModel model = scenario->Build(overrides, input_name);
  const DelaySum y = model.pilot.OuterLoop(TransferFunction::Gain(1.0));
  TransferFunction out;
  if (y.HasSingleDelay()) {
    out = y.ToTransferFunction();
  } else {
    out = y.ToPadeKeepingCommonDelay(tol::kScenarioRelativeDelayPadeOrder);
    assumptions->push_back("pilot " + name + ": the relative delay tau1 is replaced by its [" +
                           std::to_string(tol::kScenarioRelativeDelayPadeOrder) + "/" +
                           std::to_string(tol::kScenarioRelativeDelayPadeOrder) +
                           "] Pade approximant");
  }
  std::string changed;
  for (const auto& [k, v] : overrides) {
    changed += (changed.empty() ? " except " : ", ") + k + " = " + locus::Format(v);
  }
  assumptions->push_back("pilot Y_de Y_p of built-in scenario " + name +
                         " at its default parameters" + changed +
                         " (its vehicle left out): " + out.ToString());
  return out;
}

ModelSource BuildSparseModelSource(const ScenarioSparseModel& r, const Parameters& values,
                                   const std::string& file) {
  return BuildSparseModelSource(r, values, {}, file);
}

ModelSource BuildSparseModelSource(const ScenarioSparseModel& r, const Parameters& file_parameters,
                                   const Parameters& overrides, const std::string& file) {
  ModelSource out;
  SparseStateSpace plant;
  const bool chain = !r.dense && (!r.mass_chain.empty() || r.a.empty());
  const SplitValues split = SplitOverrides(overrides, chain, r.pilot, file_parameters, file);
  Parameters values = file_parameters;
  for (const auto& [k, v] : split.series) values[k] = v;
  if (chain) {
    std::string pilot;
    const MassChainOptions o = ApplyMassChainOverrides(
        ParseMassChainSpec(r.mass_chain, file + ", key 'model.mass_chain'", &pilot), split.chain,
        file + ", key 'model.mass_chain'");
    if (!pilot.empty()) {
      throw InputError({.input = file, .key = "model.mass_chain"},
                       "give the pilot as [model] pilot = \"...\"");
    }
    plant = MassChain(o);
    out.description = "mass chain of " + std::to_string(o.masses) + " masses (" +
                      std::to_string(2 * o.masses) + " states)";
  } else if (r.dense) {
    plant = SparseStateSpace::FromDense(*r.dense);
    out.description = std::to_string(r.dense->States()) + "-state inline state space";
    out.assumptions.push_back("inline state space of " + std::to_string(r.dense->States()) +
                              " states answered through its response function C (jwI - A)^-1 B "
                              "+ D, not converted to a transfer function: " +
                              r.dense_reason);
  } else {
    const SparseMatrixD a = ReadMatrixMarket(r.a);
    const long n = a.rows();
    if (n == 0) throw InputError({.input = r.a, .line = 2}, "A has no states (0 rows)");
    RequireShape(a, n, n, r.a, "A");
    const SparseMatrixD b = ReadMatrixMarket(r.b);
    RequireShape(b, n, 1, r.b, "B");
    const SparseMatrixD c = ReadMatrixMarket(r.c);
    RequireShape(c, 1, n, r.c, "C");
    double d = 0.0;
    if (!r.d.empty()) {
      const SparseMatrixD dm = ReadMatrixMarket(r.d);
      RequireShape(dm, 1, 1, r.d, "D");
      d = dm.coeff(0, 0);
    }
    SparseMatrixD e(0, 0);
    if (!r.e.empty()) {
      e = ReadMatrixMarket(r.e);
      RequireShape(e, n, n, r.e, "E");
    }
    plant = SparseStateSpace(a, e, Eigen::VectorXd(b.col(0)), Eigen::RowVectorXd(c.row(0)), d,
                             r.delay_s);
    if (r.open_loop_rhp_poles) {
      PoleFacts f;
      f.rhp_poles = *r.open_loop_rhp_poles;
      f.source = "stated in " + file +
                 " (open_loop_rhp_poles = " + std::to_string(*r.open_loop_rhp_poles) + ")";
      plant = plant.WithPoleFacts(f);
      out.assumptions.push_back("open-loop right-half-plane poles of the state-space model: " +
                                std::to_string(*r.open_loop_rhp_poles) + " (stated, not checked)");
    }
    out.description = std::to_string(n) + "-state sparse model from " + r.a;
  }
  out.sparse = std::make_shared<const SparseLoop>(
      MakeLoop(plant, r.series, r.pilot, values, split.pilot, file, &out.assumptions));
  out.loop = TransferFunction();
  out.kind = "scenario-file";
  out.name = file;
  return out;
}

ModelSource MassChainModel(const std::string& spec, MassChainOptions options,
                           const std::string& pilot, const Parameters& parameters,
                           const std::string& input_name) {
  const SplitValues split = SplitOverrides(parameters, true, pilot, {}, input_name);
  const MassChainOptions o = ApplyMassChainOverrides(options, split.chain, input_name);
  ModelSource out;
  out.kind = "mass-chain";
  out.name = spec;
  out.description = "mass chain of " + std::to_string(o.masses) + " masses (" +
                    std::to_string(2 * o.masses) + " states)";
  const SparseStateSpace chain = MassChain(o);
  out.assumptions.push_back(chain.Facts().source);
  out.sparse = std::make_shared<const SparseLoop>(
      MakeLoop(chain, "", pilot, {}, split.pilot, input_name, &out.assumptions));
  for (const auto& [k, v] : parameters) out.assumptions.push_back(k + " = " + locus::Format(v));
  return out;
}

BodeData Bode(const ModelSource& model, const BodeOptions& options) {
  return model.sparse ? Bode(*model.sparse, options) : Bode(model.loop, options);
}

MarginReport Margins(const ModelSource& model, const MarginOptions& options) {
  return model.sparse ? Margins(*model.sparse, options) : Margins(model.loop, options);
}

}  // namespace locus
