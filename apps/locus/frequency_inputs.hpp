// The inputs of the frequency-domain commands (bode, margins, nyquist, nichols, run): the model,
// the delay model, the range and the grid, each from the command line, else the scenario file's
// [analysis], else the default.
#pragma once

#include <optional>
#include <string>

#include "locus/frequency/frequency.hpp"
#include "locus/frequency/margins.hpp"
#include "model_input.hpp"

namespace locus::cli {

struct FrequencyInputs {
  ModelInput input;
  int pade_order = 0;            ///< 0: exact delay
  TransferFunction loop;         ///< the model's loop with the delay model applied
  BodeOptions bode;              ///< range and points
  MarginOptions margins;         ///< delay model and range
  std::string analysis_summary;  ///< AnalysisChoices::Summary(); empty for a non-scenario MODEL

  /// "exact" or "pade:N".
  std::string DelayModel() const;
  /// "<what> of <model> (<delay model>)" for figure titles; the scenario's description when
  /// there is one.
  std::string Title(const std::string& what) const;
  /// The key entry of the curve: "L(jω)", with ", exact delay" or ", delay as [N/N] Pade" for a
  /// loop with a delay.
  std::string CurveLabel() const;
};

/// Resolves the inputs; empty strings mean "option not given". `uses_points` is false for
/// margins (no grid). Throws InputError naming the option or the scenario file and key.
FrequencyInputs ResolveFrequencyInputs(const std::string& spec, const std::string& delay,
                                       const std::string& range, const std::string& points,
                                       bool uses_points, const Parameters& parameters = {},
                                       bool report = true);
/// The same for a MODEL already parsed (locus/scenario/resolve.hpp), after the caller has
/// checked the options (ResolveFrequencyModel does).
FrequencyInputs ResolveFrequencyInputs(const ModelSpec& spec, const std::string& delay,
                                       const std::string& range, const std::string& points,
                                       bool uses_points, const Parameters& parameters = {},
                                       bool report = true);

}  // namespace locus::cli
