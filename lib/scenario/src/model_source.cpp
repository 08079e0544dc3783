#include "locus/scenario/model_source.hpp"

#include <cctype>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/delay/pade.hpp"
#include "locus/pilot/scenarios.hpp"
#include "locus/pilot/tolerances.hpp"
#include "locus/scenario/scenario.hpp"
#include "model_source_detail.hpp"

namespace locus::detail {

// A built-in scenario (locus/pilot/scenarios.hpp) as the outer loop L = Y_de Y_p Y_c at its
// nominal visual gain. One delay (P1 = 0 or 1, tau1 = 0, or a zero visual term): L with its
// exact delay. Two delays (0 < P1 < 1 and tau1 > 0): the common delay tau0 stays exact and the
// relative delay tau1 is replaced by its [N/N] Pade approximant, N =
// tol::kScenarioRelativeDelayPadeOrder, which the assumptions state with its accurate band.
ModelSource BuiltinModel(const pilot::BuiltinScenario& scenario, const std::string& input_name,
                         const Parameters& parameters) {
  const pilot::PilotVehicleModel model = scenario.Build(parameters, input_name);
  const pilot::StructuralModel& p = model.pilot;
  ModelSource out;
  out.kind = "builtin";
  out.name = scenario.name;
  out.description = scenario.description;
  out.gain_name = p.OuterGainName();
  out.nominal_gain = p.OuterGain();
  if (out.nominal_gain == 0.0) {
    throw InputError({.input = input_name, .key = out.gain_name, .text = "0"},
                     "the outer-loop gain " + out.gain_name + " is 0 in scenario '" +
                         scenario.name + "': the loop is identically zero; set " + out.gain_name +
                         " > 0");
  }
  int cancelled = 0;
  const DelaySum loop = model.OuterLoop(&cancelled);
  if (loop.IsZero()) {
    throw InputError({.input = input_name, .text = scenario.name},
                     "the loop of scenario '" + scenario.name +
                         "' is identically zero (both visual gains K_e and K_edot are 0)");
  }
  out.assumptions = model.assumptions;
  out.assumptions.push_back(model.vehicle_description);
  out.assumptions.push_back(
      "loop L = Y_de Y_p Y_c, outer loop closed with unity feedback; "
      "root-locus gain " +
      out.gain_name + " (nominal " + locus::Format(out.nominal_gain) + ")" +
      (out.gain_name == "visual_gain_scale"
           ? ": a common factor multiplying K_e and K_edot (0 < P1 < 1)"
           : ""));
  if (loop.HasSingleDelay()) {
    out.loop = loop.ToTransferFunction();
    out.assumptions.push_back("delay exact: exp(-" + locus::Format(out.loop.Delay()) + " s)");
  } else {
    const int order = tol::kScenarioRelativeDelayPadeOrder;
    const double relative = loop.Delays().back() - loop.CommonDelay();
    const PadeApproximant approximant = Pade(relative, order);
    out.loop = loop.ToPadeKeepingCommonDelay(order);
    out.assumptions.push_back(
        "two delays in parallel (0 < P1 < 1): the common delay exp(-" +
        locus::Format(loop.CommonDelay()) +
        " s) is exact, the error-rate path's relative delay "
        "exp(-" +
        locus::Format(relative) + " s) (tau1) is replaced by its [" + std::to_string(order) + "/" +
        std::to_string(order) +
        "] Pade approximant (phase error <= " + locus::Format(approximant.phase_error_deg) +
        " deg up to " + locus::Format(approximant.band_rad_s, 4) + " rad/s)");
  }
  if (cancelled > 0) {
    out.assumptions.push_back(
        "common factor s^" + std::to_string(cancelled) +
        " of numerator and denominator cancelled exactly (the error-rate path's s against the "
        "vehicle's integrator; the cancelled pole at 0 does not move with the gain)");
  }
  return out;
}

// An expression as the loop; a name-like text that is no built-in scenario says both readings.
ModelSource ExpressionModel(const std::string& spec, const std::string& input_name,
                            const Parameters& parameters) {
  ModelSource out;
  try {
    out.loop = ParseTransferFunction(spec, parameters, input_name);
  } catch (const InputError& e) {
    // "hess-row99": a mistyped scenario name reads as the expression hess - row99; say both.
    const bool name_like =
        spec.find('-') != std::string::npos && std::isalpha(static_cast<unsigned char>(spec[0])) &&
        spec.find_first_not_of(
            "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_") ==
            std::string::npos;
    if (!name_like) throw;
    throw InputError(e.where(),
                     "not a built-in scenario (`locus scenarios` lists them), and as an "
                     "expression: " +
                         e.message());
  }
  out.kind = "expression";
  out.name = spec;
  out.description = "transfer function " + spec;
  return out;
}

}  // namespace locus::detail
