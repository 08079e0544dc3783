// User axis limits on a figure (axis_limits.hpp).
#include "locus/plots/axis_limits.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

namespace locus::plots {
namespace {

/// The root locus's axis not given, fitted to what lies inside the given one: the other
/// coordinates of the open-loop poles and zeros, the branch points and the closed-loop poles
/// whose given coordinate is inside `given` (with 0: the imaginary axis and the real axis stay
/// in view), widened by a quarter of their extent. For y it is symmetric about 0.
AxisRange FitRootLocusAxis(const RootLocusPlot& p, const AxisRange& given, bool given_is_x) {
  double lo = 0.0, hi = 0.0;
  const auto take = [&](std::complex<double> z) {
    if (!std::isfinite(z.real()) || !std::isfinite(z.imag())) return;
    const double g = given_is_x ? z.real() : z.imag();
    const double o = given_is_x ? z.imag() : z.real();
    if (g < given.min || g > given.max) return;
    lo = std::min(lo, given_is_x ? -std::abs(o) : o);
    hi = std::max(hi, given_is_x ? std::abs(o) : o);
  };
  for (const auto& z : p.open_loop_poles) take(z);
  for (const auto& z : p.open_loop_zeros) take(z);
  for (const auto& set : p.closed_loop_poles) {
    for (const auto& z : set.poles) take(z);
  }
  for (const auto& b : p.branches) {
    for (const auto& z : b.s) take(z);
  }
  const double span = given.max - given.min;
  if (!(hi - lo > 1e-3 * span)) {  // nothing but the axis: as wide as the given range
    lo = std::min(lo, -0.5 * span);
    hi = std::max(hi, 0.5 * span);
  }
  const double pad = 0.25 * (hi - lo);
  return {lo - pad, hi + pad};
}

struct Setter {
  const std::optional<AxisRange>& x;
  const std::optional<AxisRange>& y;
  void operator()(BodePlot& p) const {
    if (x) p.omega_range_rad_s = x;
    if (y) p.magnitude_range_db = y;
  }
  void operator()(NyquistPlot& p) const {
    if (x) p.real_range = x;
    if (y) p.imag_range = y;
  }
  void operator()(NicholsPlot& p) const {
    if (x) p.phase_range_deg = x;
    if (y) p.magnitude_range_db = y;
  }
  void operator()(RootLocusPlot& p) const {
    if (x) p.real_range_1_s = x;
    if (y) p.imag_range_rad_s = y;
    // The root-locus view takes both axes or neither.
    if (x && !y) p.imag_range_rad_s = FitRootLocusAxis(p, *x, true);
    if (y && !x) p.real_range_1_s = FitRootLocusAxis(p, *y, false);
  }
  void operator()(TimePlot& p) const {
    if (x) p.time_range_s = x;
    if (y) p.value_range = y;
  }
};

}  // namespace

std::string XLimitMeaning(const Figure& figure) {
  switch (figure.index()) {
    case 0:
      return "frequency (rad/s)";
    case 1:
      return "real part of L(jω)";
    case 2:
      return "open-loop phase (deg)";
    case 3:
      return "real axis σ (1/s)";
    default:
      return "time (s)";
  }
}

std::string YLimitMeaning(const Figure& figure) {
  switch (figure.index()) {
    case 0:
      return "magnitude (dB)";
    case 1:
      return "imaginary part of L(jω)";
    case 2:
      return "open-loop magnitude (dB)";
    case 3:
      return "imaginary axis jω (rad/s)";
    default:
      return "the left axis";
  }
}

bool XAxisIsLogarithmic(const Figure& figure) {
  return std::holds_alternative<BodePlot>(figure);
}

void SetAxisLimits(Figure* figure, const std::optional<AxisRange>& x,
                   const std::optional<AxisRange>& y) {
  std::visit(Setter{x, y}, *figure);
}

void SetAxisLimits(LinePlot* plot, const std::optional<AxisRange>& x,
                   const std::optional<AxisRange>& y) {
  if (x) plot->x_range = x;
  if (y) plot->top_y_range = y;
}

}  // namespace locus::plots
