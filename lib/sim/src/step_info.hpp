// stepinfo on the exact response (private to the time-response unit; time_response.hpp states
// the definitions).
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include "locus/sim/time_response.hpp"

namespace locus::sim::detail {

/// The response as samples plus its exact value and derivative at any instant of the run.
struct ResponseCurve {
  const std::vector<double>* time_s = nullptr;
  const std::vector<double>* value = nullptr;
  std::function<double(double)> value_at;
  std::function<double(double)> slope_at;
};

/// The instant t in [t_a, t_b] where sign * y is largest near the largest sample: a root of
/// y' with a sign change from + to - (sign * y'), else the sample itself (a kink, a jump or
/// an end). Returns (t, y(t)).
std::pair<double, double> Extremum(const ResponseCurve& curve, double sign);

/// Every field of StepInfo (`full`), or only peak, peak_time_s and steady_state.
StepInfo ComputeStepInfo(const ResponseCurve& curve, std::optional<double> steady_state, bool full);

}  // namespace locus::sim::detail
