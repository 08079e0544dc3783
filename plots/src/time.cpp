// The time-history figure.
#include <algorithm>
#include <cmath>

#include "script.hpp"

namespace locus::plots::detail {
namespace {

std::string AxisLabel(const std::string& quantity, const std::string& unit) {
  return unit.empty() ? quantity : quantity + " (" + unit + ")";
}

}  // namespace

Script BuildTime(const TimePlot& p, const Canvas& canvas) {
  Script s;
  s.kind = "time";
  const std::string unit1 = p.signals.front().unit;
  std::string unit2;
  bool two_axes = false;
  for (const auto& sig : p.signals) {
    if (sig.unit != unit1) {
      unit2 = sig.unit;
      two_axes = true;
    }
  }

  double t0 = 0.0, t1 = 0.0;
  if (p.time_range_s) {
    t0 = p.time_range_s->min;
    t1 = p.time_range_s->max;
  } else {
    bool first = true;
    for (const auto& sig : p.signals) {
      double a = 0.0, b = 0.0;
      if (!FiniteExtent(sig.time_s, &a, &b)) continue;
      t0 = first ? a : std::min(t0, a);
      t1 = first ? b : std::max(t1, b);
      first = false;
    }
    if (!(t1 > t0)) t1 = t0 + 1.0;
  }

  if (!p.title.empty()) s << "set title " + QuoteLiteral(p.title);
  s << "set xlabel \"Time (s)\"";
  s << "set ylabel " + QuoteLiteral(AxisLabel(p.y_label.empty() ? "Response" : p.y_label, unit1));
  s << RangeCommand("x", t0, t1);
  // Value axes: the data inside the time range, 5 % of its span added above and below.
  for (int axis = 0; axis < (two_axes ? 2 : 1); ++axis) {
    std::vector<double> seen;
    for (const auto& sig : p.signals) {
      if ((sig.unit == unit1) != (axis == 0)) continue;
      for (std::size_t i = 0; i < sig.time_s.size(); ++i) {
        if (sig.time_s[i] >= t0 && sig.time_s[i] <= t1) seen.push_back(sig.value[i]);
      }
    }
    if (axis == 0 && p.value_range) {
      s << RangeCommand("y", p.value_range->min, p.value_range->max);
      continue;
    }
    double y0 = 0.0, y1 = 0.0;
    if (!FiniteExtent(seen, &y0, &y1)) continue;  // gnuplot reports the undefined curve
    const double span = y1 - y0 > 0.0 ? y1 - y0 : std::max(std::abs(y0), 1.0);
    s << RangeCommand(axis == 0 ? "y" : "y2", y0 - 0.05 * span, y1 + 0.05 * span);
  }
  if (two_axes) {
    s << "set y2label " +
             QuoteLiteral(AxisLabel(p.y2_label.empty() ? "Response" : p.y2_label, unit2));
    s << "set y2tics nomirror out"
      << "set border 11";
  }
  std::vector<std::string> titles;
  for (std::size_t k = 0; k < p.signals.size(); ++k) {
    const auto& sig = p.signals[k];
    const bool right = two_axes && sig.unit != unit1;
    titles.push_back((sig.label.empty() ? "Signal " + std::to_string(k + 1) : sig.label) +
                     (two_axes ? (right ? " (right axis)" : " (left axis)") : ""));
  }
  ApplyLayout(s, MakeLayout(canvas, !p.title.empty(), titles, two_axes));

  std::string plot = "plot ";
  for (std::size_t k = 0; k < p.signals.size(); ++k) {
    const auto& sig = p.signals[k];
    std::vector<std::vector<double>> rows;
    for (std::size_t i = 0; i < sig.time_s.size(); ++i)
      rows.push_back({sig.time_s[i], sig.value[i]});
    const bool right = two_axes && sig.unit != unit1;
    plot += std::string(k ? ", " : "") +
            s.AddData("signal_" + std::to_string(k + 1), std::move(rows)) + " using 1:2 " +
            (right ? "axes x1y2 " : "") + "with lines lt " + std::to_string(k % 8 + 1) +
            (right ? " dt (8, 4)" : "") + " title " + QuoteLiteral(titles[k]);
  }
  s << plot;
  return s;
}

}  // namespace locus::plots::detail
