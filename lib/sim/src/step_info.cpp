// stepinfo on the exact response: crossings, settling and the peak refined between samples.
#include "step_info.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>

#include "locus/core/detail/brent.hpp"
#include "locus/sim/tolerances.hpp"

namespace locus::sim::detail {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Root(const std::function<double(double)>& f, double a, double b, double fa, double fb) {
  const locus::detail::BrentResult r =
      locus::detail::BrentZero(f, a, b, fa, fb, tol::kSimInstantAbs);
  return r.x;
}

}  // namespace

std::pair<double, double> Extremum(const ResponseCurve& curve, double sign) {
  const std::vector<double>& t = *curve.time_s;
  const std::vector<double>& y = *curve.value;
  std::size_t best = 0;
  for (std::size_t i = 1; i < y.size(); ++i) {
    if (sign * y[i] > sign * y[best]) best = i;
  }
  std::pair<double, double> result{t[best], y[best]};
  if (!curve.slope_at) {  // no derivative: Brent's minimiser of -sign * y around the sample
    const double a = t[best == 0 ? 0 : best - 1];
    const double b = t[std::min(best + 1, t.size() - 1)];
    if (b > a) {
      const locus::detail::BrentResult r = locus::detail::BrentMinimize(
          [&](double x) { return -sign * curve.value_at(x); }, a, b, 1.5e-8, tol::kSimInstantAbs);
      if (-r.fx > sign * result.second) result = {r.x, -sign * r.fx};
    }
    return result;
  }
  auto g = [&](double x) { return sign * curve.slope_at(x); };
  // A local maximum of sign * y in (t[best-1], t[best]) or (t[best], t[best+1]): y' from + to -.
  for (int side = -1; side <= 1; side += 2) {
    if ((side < 0 && best == 0) || (side > 0 && best + 1 >= t.size())) continue;
    const std::size_t other = side < 0 ? best - 1 : best + 1;
    const double a = std::min(t[best], t[other]);
    const double b = std::max(t[best], t[other]);
    const double ga = g(a);
    const double gb = g(b);
    if (!(ga > 0.0 && gb < 0.0)) continue;
    const double x = Root(g, a, b, ga, gb);
    const double v = curve.value_at(x);
    if (sign * v > sign * result.second) result = {x, v};
  }
  return result;
}

StepInfo ComputeStepInfo(const ResponseCurve& curve, std::optional<double> steady_state,
                         bool full) {
  const std::vector<double>& t = *curve.time_s;
  const std::vector<double>& y = *curve.value;
  StepInfo info;
  // Peak: max |y|, on whichever side is larger.
  const std::pair<double, double> hi = Extremum(curve, 1.0);
  const std::pair<double, double> lo = Extremum(curve, -1.0);
  const std::pair<double, double> peak = std::abs(hi.second) >= std::abs(lo.second) ? hi : lo;
  info.peak = std::abs(peak.second);
  info.peak_time_s = peak.first;
  if (!steady_state) return info;
  const double yf = *steady_state;
  info.steady_state = yf;
  if (!full || yf == 0.0 || !std::isfinite(yf)) return info;
  const double s = yf > 0.0 ? 1.0 : -1.0;
  const double ayf = std::abs(yf);

  // The first instant s*y reaches level*|yf|.
  auto first_reach = [&](double level) {
    auto f = [&](double x) { return s * curve.value_at(x) - level * ayf; };
    for (std::size_t i = 0; i < y.size(); ++i) {
      const double fi = s * y[i] - level * ayf;
      if (fi < 0.0) continue;
      if (i == 0) return t[0];
      return Root(f, t[i - 1], t[i], s * y[i - 1] - level * ayf, fi);
    }
    return kNaN;
  };
  info.rise_time_s = first_reach(0.9) - first_reach(0.1);

  // Settling: the last sample outside the 2 % band, then the band's edge after it.
  const double band = 0.02 * ayf;
  std::ptrdiff_t last_out = -1;
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (std::abs(y[i] - yf) > band) last_out = static_cast<std::ptrdiff_t>(i);
  }
  if (last_out < 0) {
    info.settling_time_s = t[0];
  } else if (static_cast<std::size_t>(last_out) + 1 < y.size()) {
    const auto i = static_cast<std::size_t>(last_out);
    auto g = [&](double x) { return std::abs(curve.value_at(x) - yf) - band; };
    info.settling_time_s =
        Root(g, t[i], t[i + 1], std::abs(y[i] - yf) - band, std::abs(y[i + 1] - yf) - band);
  }
  info.overshoot_pct = std::max(0.0, 100.0 * (s * (s > 0 ? hi : lo).second - ayf) / ayf);
  info.undershoot_pct = std::max(0.0, -100.0 * s * (s > 0 ? lo : hi).second / ayf);
  return info;
}

}  // namespace locus::sim::detail
