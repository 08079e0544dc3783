#include "locus/frequency/disk_margins.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "closed_loop_search.hpp"
#include "locus/core/error.hpp"
#include "locus/core/format.hpp"

namespace locus {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Db(double x) {
  return 20.0 * std::log10(x);
}

DiskMarginReport Analyse(const detail::LoopSampler& sampler, const DiskMarginOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError({.input = "DiskMarginOptions"}, why);
  DiskMarginReport rep;
  rep.skew = options.skew;
  rep.closed_loop_stable = options.closed_loop_stable;
  rep.range = detail::SearchRange(sampler, options.omega_min_rad_s, options.omega_max_rad_s);
  bool capped = false;
  const std::vector<detail::LoopPoint> s = detail::RefinedSamples(sampler, rep.range, &capped);
  if (capped) {
    rep.notes.push_back("the search grid stopped at " + std::to_string(tol::kClosedLoopMaxPoints) +
                        " points: a dip of alpha(w) narrower than its spacing may be missed");
  }
  const double c = 0.5 * (options.skew - 1.0);
  rep.curve_omega_rad_s.reserve(s.size());
  rep.curve.reserve(s.size());
  for (const detail::LoopPoint& p : s) {
    rep.curve_omega_rad_s.push_back(p.w);
    rep.curve.push_back(
        DiskMarginFromAlpha(1.0 / std::abs(detail::ShiftedSensitivity(p.l, c)), options.skew));
  }
  const FrequencyPeak peak = detail::PeakOf(sampler, s, c);
  const double alpha_axis = 1.0 / peak.value;
  if (rep.closed_loop_stable == std::optional<bool>(false)) {
    rep.margin = DiskMarginFromAlpha(0.0, options.skew);
    rep.omega_rad_s = kNaN;
    rep.notes.push_back(
        "the closed loop is unstable: disk margin 0, gain margin [1, 1], phase margin 0 (as "
        "MATLAB's diskmargin); the smallest alpha(w) on the axis, " +
        locus::Format(alpha_axis) + ", means nothing then");
    return rep;
  }
  rep.margin = DiskMarginFromAlpha(alpha_axis, options.skew);
  rep.omega_rad_s = peak.omega_rad_s;
  rep.where = peak.where;
  rep.converged = peak.converged;
  if (!peak.converged) {
    rep.notes.push_back("the smallest alpha(w) did not converge to " +
                        locus::Format(tol::kPeakLogFrequencyTol) + " in ln w");
  }
  if (peak.where == "range_low" || peak.where == "range_high") {
    rep.notes.push_back(std::string("alpha(w) is smallest at the ") +
                        (peak.where == "range_low" ? "bottom" : "top") +
                        " of the range and the limit beyond is unknown: the disk margin may be "
                        "smaller outside the range");
  }
  const std::string d = sampler.DerivativeNote();
  if (!d.empty()) rep.notes.push_back(d);
  if (!rep.closed_loop_stable.has_value()) {
    rep.notes.push_back(
        "closed-loop stability is undecided: the disk margin holds only if the closed loop is "
        "stable");
  }
  return rep;
}

}  // namespace

// The disk D = { f(delta) = (1 + a delta)/(1 - b delta) : |delta| < alpha }, a + b = 1. Its
// inverse is delta(x) = (x - 1)/(a + b x).
//  * Gains x > 0: |delta(x)| grows away from x = 1 on each side, to 1/a as x -> 0 (a > 0) and
//    to 1/b as x -> inf (b > 0); so the interval is bounded by the solutions of
//    1 - x = alpha (a + b x) and x - 1 = alpha (a + b x) when a alpha < 1 and b alpha < 1.
//  * Phases x = e^(j theta): |delta|^2 = (2 - 2 cos theta)/(a^2 + b^2 + 2 a b cos theta), whose
//    derivative in cos theta is -2 (a + b)^2 / (...)^2 < 0: |delta| grows with theta on
//    [0, pi], to 2/|a - b| = 2/|sigma| at theta = pi; |delta| = alpha is linear in cos theta.
DiskMarginValues DiskMarginFromAlpha(double alpha, double skew) {
  DiskMarginValues v;
  v.alpha = alpha;
  const double a = 0.5 * (1.0 - skew);
  const double b = 0.5 * (1.0 + skew);
  v.gain_lo = a * alpha < 1.0 ? (1.0 - a * alpha) / (1.0 + b * alpha) : 0.0;
  v.gain_hi = b * alpha < 1.0 ? (1.0 + a * alpha) / (1.0 - b * alpha) : kInf;
  v.gain_lo_db = Db(v.gain_lo);
  v.gain_hi_db = Db(v.gain_hi);
  if (alpha * std::abs(skew) >= 2.0 || std::isinf(alpha)) {
    v.phase_deg = 180.0;
  } else {
    const double cos_theta =
        (2.0 - alpha * alpha * (a * a + b * b)) / (2.0 + 2.0 * alpha * alpha * a * b);
    v.phase_deg = std::acos(std::clamp(cos_theta, -1.0, 1.0)) * 180.0 / std::numbers::pi;
  }
  return v;
}

bool DiskMarginOptions::IsValid(std::string* why) const {
  if (!std::isfinite(skew)) {
    *why = "skew must be finite (got " + locus::Format(skew) + ")";
    return false;
  }
  const bool lo_given = omega_min_rad_s > 0.0;
  const bool hi_given = omega_max_rad_s > 0.0;
  if (!lo_given && !hi_given) return true;
  if (!(std::isfinite(omega_min_rad_s) && std::isfinite(omega_max_rad_s) && lo_given && hi_given &&
        omega_min_rad_s < omega_max_rad_s)) {
    *why = "omega_min_rad_s and omega_max_rad_s must be finite with 0 < min < max (got " +
           locus::Format(omega_min_rad_s) + ", " + locus::Format(omega_max_rad_s) + ")";
    return false;
  }
  return true;
}

DiskMarginReport DiskMargins(const TransferFunction& loop, const DiskMarginOptions& options) {
  return Analyse(*detail::MakeSampler(loop), options);
}

DiskMarginReport DiskMargins(const ResponseFunction& loop, const DiskMarginOptions& options) {
  return Analyse(*detail::MakeSampler(loop), options);
}

}  // namespace locus
