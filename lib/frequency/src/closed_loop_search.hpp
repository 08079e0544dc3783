// The search behind closed_loop.hpp and disk_margins.hpp: samples of L(jw) and dL/ds on a grid
// refined for 1 + L, the peak of |F| = |1/(1 + L) + c| over frequency (c = 0: |S|, c = -1: |T|,
// c = (skew - 1)/2: the disk margin's 1/alpha), and the -3 dB frequency of T.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "locus/core/transfer_function.hpp"
#include "locus/frequency/closed_loop.hpp"
#include "locus/frequency/frequency.hpp"
#include "locus/frequency/response_function.hpp"

namespace locus::detail {

/// L(jw) and dL/ds at s = jw.
struct LoopPoint {
  double w = 0.0;
  Complex l;
  Complex dl_ds;
};

/// A loop the search can sample.
class LoopSampler {
 public:
  virtual ~LoopSampler() = default;
  virtual std::vector<LoopPoint> At(const std::vector<double>& omega_rad_s) const = 0;
  /// L(0) when known (+-inf for a pole at s = 0); empty when unknown.
  virtual std::optional<double> AtZero() const = 0;
  /// lim L(jw) as w -> inf when it exists; empty when unknown or oscillating (biproper with a
  /// delay).
  virtual std::optional<Complex> AtInfinity() const = 0;
  /// The base grid over the range (ascending) and the range itself.
  virtual std::vector<double> BaseGrid(const FrequencyRange& range) const = 0;
  virtual FrequencyRange DefaultRange() const = 0;
  /// How dL/ds is known, for notes ("" exact).
  virtual std::string DerivativeNote() const { return ""; }
};

std::unique_ptr<LoopSampler> MakeSampler(const TransferFunction& loop);
/// `loop` must outlive the sampler.
std::unique_ptr<LoopSampler> MakeSampler(const ResponseFunction& loop);

/// The range of the options (both <= 0: the sampler's default).
FrequencyRange SearchRange(const LoopSampler& sampler, double lo, double hi);

/// The base grid bisected in ln w while the phase step of 1 + L exceeds
/// tol::kClosedLoopMaxPhaseStepDeg or its magnitude step tol::kClosedLoopMaxMagnitudeStepDb;
/// `capped` is set when tol::kClosedLoopMaxPoints stopped it.
std::vector<LoopPoint> RefinedSamples(const LoopSampler& sampler, const FrequencyRange& range,
                                      bool* capped);

/// F = 1/(1 + L) + c at one sample, and d ln|F| / d ln w.
Complex ShiftedSensitivity(const Complex& l, double c);
double LogSlope(const LoopPoint& p, double c);

/// The peak of |1/(1 + L(jw)) + c| over the samples (see closed_loop.hpp for the rule).
FrequencyPeak PeakOf(const LoopSampler& sampler, const std::vector<LoopPoint>& samples, double c);

/// The first frequency at which |T| drops below |T(0)| 10^(-3/20) (closed_loop.hpp); NaN with
/// *why set when undefined.
double Bandwidth(const LoopSampler& sampler, const std::vector<LoopPoint>& samples,
                 double dc_closed_loop, bool* converged, std::string* why);

}  // namespace locus::detail
