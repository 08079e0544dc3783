#include "frequency_inputs.hpp"

#include <iostream>

#include "delay_option.hpp"
#include "frequency_options.hpp"
#include "locus/delay/pade.hpp"
#include "locus/frequency/tolerances.hpp"

namespace locus::cli {

std::string FrequencyInputs::DelayModel() const {
  return DelayModelName(pade_order);
}

namespace {
std::string DelayWords(const FrequencyInputs& in) {
  if (!in.input.model.loop.HasDelay()) return "";
  const std::string n = std::to_string(in.pade_order);
  return in.pade_order > 0 ? ", delay as [" + n + "/" + n + "] Pade" : ", exact delay";
}
}  // namespace

std::string FrequencyInputs::Title(const std::string& what) const {
  const std::string name = input.scenario && !input.scenario->description.empty()
                               ? input.scenario->description
                               : input.model.name;
  return what + ": " + name + DelayWords(*this);
}

std::string FrequencyInputs::CurveLabel() const {
  return "L(jω)" + DelayWords(*this);
}

namespace {
// Options first: a bad option is reported before the model is loaded.
void CheckOptions(const std::string& delay, const std::string& range, const std::string& points,
                  bool uses_points) {
  if (!delay.empty()) (void)ParseDelayModel(delay);
  if (!range.empty()) (void)ParseRange(range);
  if (uses_points && !points.empty()) (void)ParseCount(points, "--points", 2, tol::kBodeMaxPoints);
}
}  // namespace

FrequencyInputs ResolveFrequencyInputs(const std::string& spec, const std::string& delay,
                                       const std::string& range, const std::string& points,
                                       bool uses_points, const Parameters& parameters,
                                       bool report) {
  CheckOptions(delay, range, points, uses_points);
  return ResolveFrequencyInputs(ParseDenseModelSpec(spec), delay, range, points, uses_points,
                                parameters, report);
}

FrequencyInputs ResolveFrequencyInputs(const ModelSpec& spec, const std::string& delay,
                                       const std::string& range, const std::string& points,
                                       bool uses_points, const Parameters& parameters,
                                       bool report) {
  FrequencyInputs in;
  // The options were checked before MODEL was parsed; now the model, then the scenario's
  // [analysis] for the options not given.
  in.input = LoadModelInput(spec, parameters);
  AnalysisChoices choices(in.input.scenario);
  in.pade_order = choices.Delay(delay);
  if (const auto r = choices.Range(range)) {
    in.bode.omega_min_rad_s = in.margins.omega_min_rad_s = r->first;
    in.bode.omega_max_rad_s = in.margins.omega_max_rad_s = r->second;
  }
  if (uses_points) {
    if (const auto n = choices.Points(points, tol::kBodeMaxPoints)) in.bode.points = *n;
  }
  in.margins.pade_order = in.pade_order;
  in.loop =
      in.pade_order > 0 ? SubstitutePade(in.input.model.loop, in.pade_order) : in.input.model.loop;
  in.analysis_summary = choices.Summary();
  if (report) choices.Report();
  return in;
}

}  // namespace locus::cli
