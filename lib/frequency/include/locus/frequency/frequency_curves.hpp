// Nyquist and Nichols data of a loop with an exact delay, on the Bode grid of frequency.hpp.
//
//   Nyquist:  L(j w) = N(j w) / D(j w) * exp(-j w T)  as  real + j imag  (dimensionless)
//   Nichols:  20 log10 |L(j w)| (dB) against the unwrapped phase of L(j w) (deg)
//
// Method. The frequencies are those of locus::Bode with the same options (log-spaced base
// points plus the adaptive resonance, crossover and step-refinement points), so the curve is
// dense where it bends. The Nyquist value at each frequency is FrequencyEvaluator::Response
// (coefficient-based, exact delay). Nichols data are the Bode data (magnitude and unwrapped
// phase) read as a curve in the (phase, magnitude) plane: NicholsCurve returns BodeData.
//
// Limits. Near a pole on the j omega axis |L| is huge and the Nyquist point is far away (the
// grid leaves the pole itself out, see frequency.hpp); where |L| overflows a double the real and
// imaginary parts are +-inf, written as null in JSON and "inf" in CSV.
#pragma once

#include <string>
#include <vector>

#include "locus/core/transfer_function.hpp"
#include "locus/frequency/frequency.hpp"
#include "locus/frequency/response_function.hpp"

namespace locus {

struct NyquistData {
  std::vector<double> omega_rad_s;  ///< ascending, > 0
  std::vector<double> real;         ///< Re L(j omega)
  std::vector<double> imag;         ///< Im L(j omega)
  FrequencyRange range;
  int base_points = 0;
  int added_points = 0;  ///< by the adaptive rules of the Bode grid
  std::vector<std::string> notes;
};

/// L(j omega) for omega > 0 on the Bode grid of `options`. Throws like locus::Bode.
NyquistData NyquistCurve(const TransferFunction& loop, const BodeOptions& options = {});

/// The Nichols curve: exactly locus::Bode(loop, options), read as magnitude against phase.
BodeData NicholsCurve(const TransferFunction& loop, const BodeOptions& options = {});

/// The same for a loop known by its response only (response_function.hpp): the response-based
/// Bode grid of frequency.hpp, L(j omega) evaluated at its points.
NyquistData NyquistCurve(const ResponseFunction& loop, const BodeOptions& options = {});
BodeData NicholsCurve(const ResponseFunction& loop, const BodeOptions& options = {});

}  // namespace locus
