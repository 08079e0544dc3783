#include <algorithm>
#include <array>
#include <cmath>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/pilot/scenarios.hpp"

namespace locus::pilot {
namespace {

// Table 1 of Hess (1983) as NOTES.md reads the scan; kNotSet for "—".
struct Table1Entry {
  int k;
  double K_e, K_edot, K2, P1, T1, T2, K1, tau0, tau1, zeta_n, omega_n;
};
constexpr double kDash = kNotSet;
const std::array<Table1Entry, 6> kTable1 = {{
    {0, 11.1, 2.13, 2.0, 0.05, 5.0, 5.0, 1.0, 0.14, 0.2, 0.707, 10.0},
    {1, 22.2, 3.42, 2.0, 0.05, 5.0, kDash, 1.0, 0.14, 0.2, 0.707, 10.0},
    {2, 26.2, 10.50, 10.0, 0.20, 2.5, 2.5, 1.0, 0.14, 0.2, 0.707, 10.0},
    {0, 0.0, 87.50, 50.0, 1.00, 2.0, 0.5, 1.0, 0.20, 0.0, 0.707, 10.0},
    {0, 0.0, 87.50, 50.0, 1.00, 2.0, 0.5, 1.0, 0.50, 0.2, 0.707, 10.0},
    {1, 0.77, 0.0, 10.0, 0.00, 0.2, kDash, 1.0, 0.50, kDash, 0.707, 10.0},
}};

const std::vector<std::string> kModelNames = {"k",  "K_e", "K_edot", "K2",   "P1",     "T1",
                                              "T2", "K1",  "tau0",   "tau1", "zeta_n", "omega_n"};

double* Field(StructuralModel& m, std::string_view name) {
  if (name == "K_e") return &m.K_e;
  if (name == "K_edot") return &m.K_edot;
  if (name == "K1") return &m.K1;
  if (name == "K2") return &m.K2;
  if (name == "P1") return &m.P1;
  if (name == "T1") return &m.T1;
  if (name == "T2") return &m.T2;
  if (name == "tau0") return &m.tau0;
  if (name == "tau1") return &m.tau1;
  if (name == "zeta_n") return &m.zeta_n;
  if (name == "omega_n") return &m.omega_n;
  return nullptr;
}

std::string JoinNames(const std::vector<ScenarioParameter>& parameters) {
  std::string out;
  for (const auto& p : parameters) out += (out.empty() ? "" : ", ") + p.name;
  return out;
}

double Value(const Parameters& values, const std::string& key) {
  const auto it = values.find(key);
  return it == values.end() ? kNotSet : it->second;
}

void RequireFinitePositive(const char* input, const char* key, double value, const char* what) {
  if (!(std::isfinite(value) && value > 0.0)) {
    throw InputError({.input = input, .key = key, .text = locus::Format(value)},
                     std::string(key) + " (" + what + ") must be finite and > 0");
  }
}

// --- Scenario assembly ------------------------------------------------------------------------

const char* const kModelAssumption =
    "Hess (1983) structural model (Fig. 1) as a describing function: the error/error-rate "
    "switch is replaced by its expected value Y_v = (1 - P1) K_e + P1 K_edot s exp(-tau1 s); "
    "remnant not modelled";
const char* const kDisplayAssumption = "display Y_de = 1";
const char* const kEq4Assumption =
    "k = 0: Y_f Y_m = K1 K2 s (s + 1/T2)/(s + 1/T1), Eq. 4 with the factor s that the text "
    "after it requires (NOTES.md)";
const char* const kFig7Assumption =
    "Y_c = Fig. 7 effective vehicle (director plus aircraft) idealised as K_v/s, the form the "
    "text states (K/s-like for 0.1 <= omega <= 1 rad/s, no additional phase lag beyond); the "
    "paper gives no gain: K_v = 1 unless set";
const char* const kLagAssumption =
    "optional extra vehicle lag 1/(T_lag s + 1); T_lag = 0 (the default) means none";

std::vector<ScenarioParameter> ModelParameters(int row) {
  const StructuralModel m = HessTable1Model(row);
  auto value = [](double x) -> std::optional<double> {
    if (std::isnan(x)) return std::nullopt;
    return x;
  };
  return {
      {"k", static_cast<double>(m.k), "order of Y_c near crossover (Eq. 1): 0, 1 or 2; picks Y_m"},
      {"K_e", value(m.K_e), "visual gain on e_d (used when P1 < 1)"},
      {"K_edot", value(m.K_edot), "visual gain on de_d/dt, s (used when P1 > 0)"},
      {"K2", value(m.K2), "internal-model gain of Y_m (the inner-locus gain)"},
      {"P1", value(m.P1), "probability of error-rate control, 0..1"},
      {"T1", value(m.T1), "washout time constant of Y_f, s"},
      {"T2", value(m.T2), "internal-model time constant, s (used when k = 0 or 2)"},
      {"K1", value(m.K1), "spindle/tendon-organ gain of Y_f"},
      {"tau0", value(m.tau0), "central delay, s"},
      {"tau1", value(m.tau1), "error-rate delay, s (used when P1 > 0)"},
      {"zeta_n", value(m.zeta_n), "neuromuscular damping ratio"},
      {"omega_n", value(m.omega_n), "neuromuscular natural frequency, rad/s"},
  };
}

using VehicleBuilder = std::function<TransferFunction(const Parameters&, std::string*)>;

BuiltinScenario MakeScenario(std::string name, std::string description, int row,
                             std::vector<ScenarioParameter> vehicle_parameters,
                             std::vector<std::string> specific_assumptions,
                             VehicleBuilder vehicle) {
  BuiltinScenario s;
  s.name = std::move(name);
  s.description = std::move(description);
  s.parameters = ModelParameters(row);
  s.parameters.insert(s.parameters.end(), vehicle_parameters.begin(), vehicle_parameters.end());
  s.assumptions = {kModelAssumption, kDisplayAssumption,
                   "pilot parameters: Table 1 row " + std::to_string(row) +
                       " of Hess (1983) as read in NOTES.md"};
  s.assumptions.insert(s.assumptions.end(), specific_assumptions.begin(),
                       specific_assumptions.end());
  s.build = [vehicle = std::move(vehicle)](const Parameters& values,
                                           const std::string& input_name) {
    Parameters model_values;
    for (const auto& key : kModelNames) {
      if (const auto it = values.find(key); it != values.end()) model_values.insert(*it);
    }
    PilotVehicleModel out;
    out.pilot = StructuralModelFromParameters(model_values, input_name);
    out.vehicle = vehicle(values, &out.vehicle_description);
    return out;
  };
  return s;
}

std::vector<BuiltinScenario> MakeBuiltins() {
  std::vector<BuiltinScenario> list;
  const std::array<const char*, 3> power_names = {"K", "K/s", "K/s^2"};
  for (int order = 0; order <= 2; ++order) {
    const std::string shape = power_names[static_cast<std::size_t>(order)];
    list.push_back(MakeScenario(
        "hess-row" + std::to_string(order + 1),
        "Table 1 row " + std::to_string(order + 1) +
            ": structural-model pilot with Y_c = " + shape + " (k = " + std::to_string(order) + ")",
        order + 1, {{"K", 1.0, "vehicle gain of Y_c = " + shape}},
        [&]() {
          std::vector<std::string> a = {"Y_c = " + shape +
                                        " with K = 1 unless set: the paper gives no vehicle "
                                        "gain (the loop gain, hence crossover, scales with K)"};
          if (order == 0) a.emplace_back(kEq4Assumption);
          return a;
        }(),
        [order, shape](const Parameters& v, std::string* what) {
          const double K = Value(v, "K");
          *what = "Y_c = " + shape + " with K = " + locus::Format(K);
          return PowerLawVehicle(order, K);
        }));
  }
  list.push_back(MakeScenario(
      "hess-row4",
      "Table 1 row 4: AP1 glide-slope rate tracking, Y_c = (d/delta_T)' of Eq. 5 (Figs. 5-6)", 4,
      {},
      {"Y_c = configuration AP1, (d/delta_T)' = (N_ddot)'/(s Delta') from Eq. 5 and Table 3",
       "k = 0 internal model for rate tracking (Table 1, footnote a); P1 = 1: error-rate control "
       "only; tau1 = 0: rate read directly from the IVSI",
       kEq4Assumption},
      [](const Parameters&, std::string* what) {
        *what = "Y_c = AP1 (d/delta_T)' = (N_ddot)'/(s Delta') (Eq. 5, Table 3)";
        return Ap1Vehicle();
      }));
  const std::vector<ScenarioParameter> fig7_parameters = {
      {"K_v", 1.0, "gain of the Fig. 7 effective vehicle K_v/s"},
      {"T_lag", 0.0, "extra first-order vehicle lag 1/(T_lag s + 1), s; 0 = none"}};
  const auto fig7 = [](const Parameters& v, std::string* what) {
    const double K_v = Value(v, "K_v");
    const double T_lag = Value(v, "T_lag");
    *what = "Y_c = K_v/s" + std::string(T_lag > 0.0 ? "/(T_lag s + 1)" : "") +
            " (Fig. 7 effective vehicle, K/s idealisation) with K_v = " + locus::Format(K_v) +
            (T_lag > 0.0 ? ", T_lag = " + locus::Format(T_lag) + " s" : ", no extra lag");
    return Fig7EffectiveVehicle(K_v, T_lag);
  };
  list.push_back(MakeScenario(
      "hess-row5",
      "Table 1 row 5: rate control of the Fig. 7 effective vehicle, idealised K_v/s (Fig. 9)", 5,
      fig7_parameters,
      {kFig7Assumption, kLagAssumption,
       "k = 0 internal model for rate tracking (Table 1, footnote a); P1 = 1: error-rate control "
       "only; tau1 = 0.2 s: rate derived from the display",
       kEq4Assumption},
      fig7));
  list.push_back(MakeScenario(
      "hess-row6",
      "Table 1 row 6: displacement control of the Fig. 7 effective vehicle, idealised K_v/s "
      "(Figs. 10-12)",
      6, fig7_parameters,
      {kFig7Assumption, kLagAssumption,
       "P1 = 0: displacement control only, no switching (the text: 'for the sake of simplicity')"},
      fig7));
  list.push_back(MakeScenario(
      "hess-fig13",
      "Fig. 13 modified director K/(s/omega_rolloff + 1) with the Table 1 row 1 pilot (k = 0)", 1,
      {{"K", 1.0, "gain of the modified director"},
       {"omega_rolloff", 5.0, "roll-off frequency of the director's first-order filter, rad/s"}},
      {"Y_c = Fig. 13 modified director: K-like with a first-order roll-off, K/(s/omega_rolloff "
       "+ 1), omega_rolloff = 5 rad/s (the text: 'rolloff at frequencies beyond 5 rad/s'); the "
       "paper gives no gain: K = 1 unless set",
       "pilot: the paper gives no pilot parameters for this configuration; Table 1 row 1 (its "
       "pilot for K dynamics, k = 0) is used, every parameter can be set",
       kEq4Assumption},
      [](const Parameters& v, std::string* what) {
        const double K = Value(v, "K");
        const double w = Value(v, "omega_rolloff");
        *what = "Y_c = K/(s/omega_rolloff + 1) (Fig. 13 modified director) with K = " +
                locus::Format(K) + ", omega_rolloff = " + locus::Format(w) + " rad/s";
        return Fig13ModifiedDirector(K, w);
      }));
  return list;
}

}  // namespace

// --- Vehicles ---------------------------------------------------------------------------------

TransferFunction PowerLawVehicle(int order, double K) {
  if (order < 0 || order > 2) {
    throw InputError({.input = "vehicle", .key = "order", .text = std::to_string(order)},
                     "the order of K/s^order must be 0, 1 or 2");
  }
  RequireFinitePositive("vehicle", "K", K, "vehicle gain");
  std::vector<double> den(static_cast<std::size_t>(order) + 1, 0.0);
  den.back() = 1.0;
  return TransferFunction(Polynomial::Constant(K), Polynomial::FromAscending(std::move(den)));
}

TransferFunction Ap1Vehicle() {
  const auto lin = [](double a) { return Polynomial::FromAscending({a, 1.0}); };
  const auto quad = [](double zeta, double omega) {
    return Polynomial::FromAscending({omega * omega, 2.0 * zeta * omega, 1.0});
  };
  const Polynomial delta = lin(0.25) * lin(0.36) * lin(0.67) * lin(8.32) * quad(0.5, 0.33);
  const Polynomial n_ddot = 0.167 * lin(0.475) * lin(1.75) * lin(8.3) * quad(0.99, 0.163);
  return TransferFunction(n_ddot, Polynomial::S() * delta);
}

TransferFunction Fig7EffectiveVehicle(double K_v, double T_lag) {
  RequireFinitePositive("vehicle", "K_v", K_v, "gain of the Fig. 7 effective vehicle");
  if (!(std::isfinite(T_lag) && T_lag >= 0.0)) {
    throw InputError({.input = "vehicle", .key = "T_lag", .text = locus::Format(T_lag)},
                     "T_lag (extra vehicle lag, s) must be finite and >= 0");
  }
  return TransferFunction(Polynomial::Constant(K_v), Polynomial::FromAscending({0.0, 1.0, T_lag}));
}

TransferFunction Fig13ModifiedDirector(double K, double omega_rolloff_rad_s) {
  RequireFinitePositive("vehicle", "K", K, "gain of the modified director");
  RequireFinitePositive("vehicle", "omega_rolloff", omega_rolloff_rad_s,
                        "roll-off frequency, rad/s");
  return TransferFunction(Polynomial::Constant(K),
                          Polynomial::FromAscending({1.0, 1.0 / omega_rolloff_rad_s}));
}

// --- Table 1 ----------------------------------------------------------------------------------

StructuralModel HessTable1Model(int row) {
  if (row < 1 || row > static_cast<int>(kTable1.size())) {
    throw InputError({.input = "Table 1", .key = "row", .text = std::to_string(row)},
                     "Table 1 has rows 1 to 6");
  }
  const Table1Entry& e = kTable1[static_cast<std::size_t>(row - 1)];
  StructuralModel m;
  m.k = e.k;
  m.K_e = e.K_e;
  m.K_edot = e.K_edot;
  m.K1 = e.K1;
  m.K2 = e.K2;
  m.P1 = e.P1;
  m.T1 = e.T1;
  m.T2 = e.T2;
  m.tau0 = e.tau0;
  m.tau1 = e.tau1;
  m.zeta_n = e.zeta_n;
  m.omega_n = e.omega_n;
  return m;
}

const std::vector<std::string>& StructuralModelParameterNames() {
  return kModelNames;
}

StructuralModel StructuralModelFromParameters(const Parameters& values,
                                              const std::string& input_name) {
  StructuralModel m;
  for (const auto& [key, value] : values) {
    if (key == "k") {
      if (!(value == 0.0 || value == 1.0 || value == 2.0)) {
        throw InputError({.input = input_name, .key = "k", .text = locus::Format(value)},
                         "k (order of the controlled element near crossover, Eq. 1) must be 0, "
                         "1 or 2");
      }
      m.k = static_cast<int>(value);
      continue;
    }
    double* field = Field(m, key);
    if (field == nullptr) {
      std::string valid;
      for (const auto& n : kModelNames) valid += (valid.empty() ? "" : ", ") + n;
      throw InputError({.input = input_name, .key = key},
                       "unknown structural-model parameter; valid: " + valid);
    }
    *field = value;
  }
  if (values.find("k") == values.end()) {
    throw InputError({.input = input_name, .key = "k"},
                     "k (order of the controlled element near crossover) is required");
  }
  m.Validate(input_name);
  return m;
}

// --- Built-in scenarios -----------------------------------------------------------------------

Parameters BuiltinScenario::Defaults() const {
  Parameters out;
  for (const auto& p : parameters) {
    if (p.default_value) out[p.name] = *p.default_value;
  }
  return out;
}

Parameters BuiltinScenario::Resolve(const Parameters& overrides,
                                    const std::string& input_name) const {
  Parameters out = Defaults();
  for (const auto& entry : overrides) {
    const std::string& key = entry.first;  // not a structured binding: clang 14 cannot capture one
    const double value = entry.second;
    const bool known = std::any_of(parameters.begin(), parameters.end(),
                                   [&](const ScenarioParameter& p) { return p.name == key; });
    if (!known) {
      throw InputError(
          {.input = input_name, .key = key},
          "unknown parameter for scenario '" + name + "'; valid: " + JoinNames(parameters));
    }
    if (!std::isfinite(value)) {
      throw InputError({.input = input_name, .key = key, .text = locus::Format(value)},
                       "a scenario parameter must be a finite number");
    }
    out[key] = value;
  }
  return out;
}

PilotVehicleModel BuiltinScenario::Build(const Parameters& overrides,
                                         const std::string& input_name) const {
  const Parameters values = Resolve(overrides, input_name);
  PilotVehicleModel model = build(values, input_name);
  model.assumptions = assumptions;
  std::string changed;
  for (const auto& p : parameters) {
    const auto it = overrides.find(p.name);
    if (it == overrides.end() || (p.default_value && *p.default_value == it->second)) continue;
    changed += (changed.empty() ? "" : ", ") + p.name + " = " + locus::Format(it->second) +
               " (default " + (p.default_value ? locus::Format(*p.default_value) : "—") + ")";
  }
  if (!changed.empty()) model.assumptions.push_back("parameters set by the user: " + changed);
  return model;
}

const std::vector<BuiltinScenario>& ListBuiltinScenarios() {
  static const std::vector<BuiltinScenario> list = MakeBuiltins();
  return list;
}

const BuiltinScenario* FindBuiltinScenario(std::string_view name) {
  for (const auto& s : ListBuiltinScenarios()) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

}  // namespace locus::pilot
