// The limits of the quantities a user gives (delays, frequencies, gains), chosen so that every
// quantity derived from them stays a normal, finite double: a delay T sets frequencies of
// order (2k+1) pi / T (the top of the default frequency range, the crossing search's grid), a
// frequency range sets a logarithmic grid with decades of headroom either side, a gain range
// sets a logarithmic gain grid. Inputs beyond the limits are refused (InputError naming the
// input), never carried into an overflow, a subnormal or a NaN.
#pragma once

#include <cmath>
#include <string>

namespace locus::limits {

/// Smallest positive delay, s: pi/T stays below 1e291 rad/s and (2k+1) pi/T, the top of the
/// default range, below kMaxFrequency_rad_s.
inline constexpr double kMinDelay_s = 1e-290;
/// Largest delay, s: its phase turns are counted in double precision at 1/kMaxDelay_s rad/s.
inline constexpr double kMaxDelay_s = 1e100;

/// Frequencies given by the user or derived, rad/s: both ends of every range lie in here.
inline constexpr double kMinFrequency_rad_s = 1e-280;
inline constexpr double kMaxFrequency_rad_s = 1e280;

/// Loop gains of a gain range or gain grid.
inline constexpr double kMinGain = 1e-280;
inline constexpr double kMaxGain = 1e280;

/// 0, or a delay from kMinDelay_s to kMaxDelay_s.
inline bool DelayInLimits(double delay_s) {
  return delay_s == 0.0 || (delay_s >= kMinDelay_s && delay_s <= kMaxDelay_s);
}
/// Why a delay outside the limits is refused.
inline std::string DelayLimitMessage() {
  return "a delay must be 0 or from 1e-290 s to 1e100 s: below, the frequencies it sets "
         "((2k+1) pi/T, the top of the frequency range) overflow double precision; above, its "
         "phase cannot be resolved";
}
inline bool FrequencyInLimits(double w_rad_s) {
  return w_rad_s >= kMinFrequency_rad_s && w_rad_s <= kMaxFrequency_rad_s;
}
inline bool GainInLimits(double k) {
  return std::abs(k) == 0.0 || (std::abs(k) >= kMinGain && std::abs(k) <= kMaxGain);
}

}  // namespace locus::limits
