// Sparse models as MODEL arguments: Matrix Market input, the mass-chain generator spec, a
// built-in pilot in series, and the analyses that accept them (`locus bode`, `locus margins`).
//
// MODEL forms added to those of model_source.hpp (LoadAnyModel):
//   * "mass-chain:N[,key=value...]"  the chain of sparse_state_space.hpp with N masses (2N
//     states); keys m (kg), k (N/m), c (N s/m), mu (mass coupling), ends = fixed | free,
//     output = position | velocity, gain, pilot = NAME (a built-in scenario whose pilot
//     Y_de Y_p, at its default parameters, is put in series: the pilot/vehicle loop).
//     Defaults: m = 1, k = 1, c = 0.01, mu = 0, ends = fixed, output = position, gain = 1.
//   * a scenario file whose [model] has
//       state_space = { a = "A.mtx", b = "B.mtx", c = "C.mtx", d = "D.mtx", e = "E.mtx",
//                       delay_s = 0.0, open_loop_rhp_poles = 0 }   (d, e, delay_s, the count
//                       optional; file names relative to the scenario's folder)
//     or mass_chain = "N[,key=value...]", optionally with series = "EXPR" (a transfer function
//     in series, using [parameters]) and pilot = "NAME".
// open_loop_rhp_poles states P for the Nyquist count (an assumption the report repeats); without
// it P is computed from dense eigenvalues up to tol::kSparseDenseEigenMaxStates states, else the
// stability verdict is undecided.
//
// The Matrix Market reader and the mass-chain spec are in locus/sparse/matrix_market.hpp.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "locus/frequency/frequency.hpp"
#include "locus/frequency/margins.hpp"
#include "locus/pilot/tolerances.hpp"
#include "locus/scenario/model_source.hpp"
#include "locus/scenario/scenario.hpp"
#include "locus/sparse/matrix_market.hpp"
#include "locus/sparse/sparse_loop.hpp"
#include "locus/sparse/sparse_state_space.hpp"
#include "locus/sparse/tolerances.hpp"

namespace locus {

/// Builds the sparse model of a scenario's [model] (state_space or mass_chain), with the series
/// factors; `file` names the scenario in errors.
ModelSource BuildSparseModelSource(const ScenarioSparseModel& recipe, const Parameters& values,
                                   const std::string& file);
/// The same with `overrides` (parameter overrides, a sweep point) sorted into the parts of the
/// model they change, as SparseModelParameters says: [parameters] names go to the series
/// expression, chain keys to the mass chain, pilot names to the pilot's scenario. InputError for
/// a name that is no parameter or that two parts use.
ModelSource BuildSparseModelSource(const ScenarioSparseModel& recipe,
                                   const Parameters& file_parameters, const Parameters& overrides,
                                   const std::string& file);

/// The parameters an override may set on a sparse model (a `locus sweep` axis, `--param` of
/// `locus margins`), each with the part of the model it changes:
///   "chain"  (mass_chain true) n (masses, an integer), m, k, c, mu, gain: the keys of the
///            mass-chain spec, which they replace;
///   "pilot"  (pilot not empty) the structural-model parameters of that built-in scenario
///            (pilot::StructuralModelParameterNames: K_e, K_edot, K1, K2, P1, T1, T2, tau0, tau1,
///            zeta_n, omega_n, and k, the pilot's order, unless the chain's k takes the name):
///            Y_de Y_p is rebuilt with them; the scenario's vehicle parameters are not
///            parameters here (the sparse model replaces the vehicle);
///   "series" a scenario file's [parameters] (used by series = "...").
/// A name two parts use is listed as "series+chain" (and so on) and cannot be overridden.
std::map<std::string, std::string> SparseModelParameters(bool mass_chain, const std::string& pilot,
                                                         const Parameters& file_parameters);
/// Y_de Y_p of built-in scenario `name` at its default parameters with `overrides` applied (the
/// vehicle left out): one delay exact; two delays (0 < P1 < 1) with the relative one replaced by
/// its [N/N] Pade approximant, N = tol::kScenarioRelativeDelayPadeOrder (said in *assumptions).
TransferFunction PilotFactor(const std::string& name, const std::string& input_name,
                             std::vector<std::string>* assumptions,
                             const Parameters& overrides = {});

/// The mass chain of "mass-chain:..." (`spec`, as given) with `options` as parsed from it and
/// `pilot` (a built-in scenario whose pilot is in series, "" none), with `parameters` sorted
/// into the chain's and the pilot's as SparseModelParameters says.
ModelSource MassChainModel(const std::string& spec, MassChainOptions options,
                           const std::string& pilot, const Parameters& parameters,
                           const std::string& input_name);

/// LoadModel (model_source.hpp) plus the sparse forms above (ModelSource::sparse set, loop left
/// zero): BuildModel(ParseModelSpec(spec)) of locus/scenario/resolve.hpp. For a sparse model
/// `parameters` are overrides as SparseModelParameters says.
ModelSource LoadAnyModel(const std::string& spec, const std::string& input_name = "MODEL",
                         const Parameters& parameters = {});

/// Bode / Margins of whichever the model holds: the transfer function or the sparse loop.
BodeData Bode(const ModelSource& model, const BodeOptions& options = {});
MarginReport Margins(const ModelSource& model, const MarginOptions& options = {});

}  // namespace locus
