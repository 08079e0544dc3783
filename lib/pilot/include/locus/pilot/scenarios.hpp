// The vehicles and built-in scenarios of Hess (1983): the six rows of Table 1 with their
// controlled elements, and the modified flight director of Fig. 13.
//
// Built-in scenarios (`locus scenarios` lists them; every MODEL argument accepts the name):
//
//   hess-row1   Table 1 row 1, Y_c = K                  (k = 0)
//   hess-row2   Table 1 row 2, Y_c = K/s                (k = 1)
//   hess-row3   Table 1 row 3, Y_c = K/s^2              (k = 2)
//   hess-row4   Table 1 row 4, Y_c = AP1 (d/delta_T)'   (k = 0, rate tracking, Figs. 5-6)
//   hess-row5   Table 1 row 5, Y_c = Fig. 7 vehicle     (k = 0, rate control, Fig. 9)
//   hess-row6   Table 1 row 6, Y_c = Fig. 7 vehicle     (k = 1, displacement control, Figs. 10-12)
//   hess-fig13  Table 1 row 1 pilot, Y_c = Fig. 13 modified director K/(s/omega_rolloff + 1)
//
// Vehicle gains the paper does not give are named parameters with default 1 (never tuned to
// the paper's results): K for rows 1-3 and Fig. 13, K_v for the Fig. 7 effective vehicle
// (rows 5-6), which is the K/s idealisation the text states ("K/s-like for 0.1 <= omega <= 1
// rad/s", "no additional and deleterious phase lags" beyond), optionally with an extra lag
// 1/(T_lag s + 1) (T_lag = 0, the default, means none).
//
// Parameter names (scenario keys) follow the paper: k, K_e, K_edot, K1, K2, P1, T1, T2, tau0,
// tau1, zeta_n, omega_n, then the vehicle's (K, K_v, T_lag, omega_rolloff). A Table 1 entry "—"
// (not used by that row) has no default; it may be given, and must be when an override makes the
// model use it (for example k = 2 in row 2 needs T2).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "locus/core/transfer_function.hpp"
#include "locus/delay/delay_sum.hpp"
#include "locus/model/expression.hpp"
#include "locus/pilot/structural_model.hpp"

namespace locus::pilot {

// --- Vehicles (controlled elements Y_c) ------------------------------------------------------

/// K / s^order (order 0, 1, 2: the K, K/s, K/s^2 elements of Table 1). Throws InputError for
/// order outside 0..2 or K not finite and > 0 (vehicle gains are > 0 throughout: the loop sign
/// is fixed by the negative unity feedback of the outer loop).
TransferFunction PowerLawVehicle(int order, double K);

/// Configuration AP1 (Eq. 5, Table 3): (d/delta_T)' = (N_ddot)' / (s Delta') with
///   Delta'    = (s+0.25)(s+0.36)(s+0.67)(s+8.32)[s^2 + 2(0.5)(0.33) s + 0.33^2]
///   (N_ddot)' = 0.167 (s+0.475)(s+1.75)(s+8.3)[s^2 + 2(0.99)(0.163) s + 0.163^2].
/// Formed as products of the real factors (coefficients to rounding).
TransferFunction Ap1Vehicle();

/// The Fig. 7 effective vehicle (director plus aircraft, delta_TFD/delta_T) idealised as
/// K_v / s, times 1/(T_lag s + 1) when T_lag > 0. Throws InputError unless K_v is finite and
/// > 0 and T_lag finite and >= 0.
TransferFunction Fig7EffectiveVehicle(double K_v, double T_lag = 0.0);

/// The Fig. 13 modified director: K / (s/omega_rolloff + 1) (K-like, first-order roll-off;
/// the paper: beyond 5 rad/s). Throws InputError unless K finite > 0 and omega_rolloff finite
/// > 0.
TransferFunction Fig13ModifiedDirector(double K, double omega_rolloff_rad_s = 5.0);

// --- Table 1 --------------------------------------------------------------------------------

/// Structural-model parameters of Table 1 row `row` (1..6, as NOTES.md reads the scan), with
/// kNotSet for "—" and Y_de = 1. Throws InputError for another row.
StructuralModel HessTable1Model(int row);

/// The twelve model parameter names, in Table 1's order: k, K_e, K_edot, K2, P1, T1, T2, K1,
/// tau0, tau1, zeta_n, omega_n.
const std::vector<std::string>& StructuralModelParameterNames();

/// A model from named values (keys as above; a missing key is kNotSet). "k" must be exactly
/// 0, 1 or 2. Validates (StructuralModel::Validate with input_name); throws InputError.
StructuralModel StructuralModelFromParameters(const Parameters& values,
                                              const std::string& input_name = "scenario");

// --- Built-in scenarios ---------------------------------------------------------------------

/// One named parameter of a scenario.
struct ScenarioParameter {
  std::string name;
  std::optional<double> default_value;  ///< nullopt: "—", not used with the defaults
  std::string description;              ///< meaning and unit
};

/// A pilot/vehicle model built from a scenario.
struct PilotVehicleModel {
  StructuralModel pilot;
  TransferFunction vehicle;              ///< Y_c
  std::string vehicle_description;       ///< "Y_c = K_v/s (Fig. 7, K/s idealisation)"
  std::vector<std::string> assumptions;  ///< the scenario's, then the changed parameters
  /// pilot.OuterLoop(vehicle): L = Y_de Y_p Y_c with exact delays.
  DelaySum OuterLoop(int* cancelled_powers_of_s = nullptr) const {
    return pilot.OuterLoop(vehicle, cancelled_powers_of_s);
  }
};

struct BuiltinScenario {
  std::string name;                           ///< "hess-row6"
  std::string description;                    ///< one line
  std::vector<ScenarioParameter> parameters;  ///< every valid key, display order
  std::vector<std::string> assumptions;       ///< what the scenario rests on
  /// Builds the model from a complete value set (Resolve's output); validates; InputError.
  std::function<PilotVehicleModel(const Parameters& values, const std::string& input_name)> build;

  /// Every parameter with a default, at its default.
  Parameters Defaults() const;
  /// Defaults with `overrides` applied. An unknown key throws InputError naming it and listing
  /// the valid keys.
  Parameters Resolve(const Parameters& overrides, const std::string& input_name = "scenario") const;
  /// Resolve, then build; the assumptions end with a line naming the overridden values.
  PilotVehicleModel Build(const Parameters& overrides = {},
                          const std::string& input_name = "scenario") const;
};

/// The built-in scenarios, in the order of the list above.
const std::vector<BuiltinScenario>& ListBuiltinScenarios();
/// The scenario called `name` (exact match), or nullptr.
const BuiltinScenario* FindBuiltinScenario(std::string_view name);

}  // namespace locus::pilot
