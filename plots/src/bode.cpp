// The Bode figure: magnitude and phase panels sharing a logarithmic frequency axis.
#include <algorithm>
#include <cmath>
#include <optional>

#include "bode_inset.hpp"
#include "script.hpp"

namespace locus::plots::detail {
namespace {

/// [lo, hi] widened by `pad` of its span, then out to multiples of `step`.
void RoundOut(double step, double pad, double* lo, double* hi) {
  const double span = std::max(*hi - *lo, step);
  *lo = step * std::floor((*lo - pad * span) / step);
  *hi = step * std::ceil((*hi + pad * span) / step);
  if (*hi <= *lo) *hi = *lo + step;
}

/// The smallest of 1, 2, 5, 10, 20, 40, 60, 100, 200, ... dB giving at most `max_ticks`
/// intervals over `span_db` (multiples of 20 dB read as decades of gain).
double DbStep(double span_db, int max_ticks) {
  for (const double step : {1.0, 2.0, 5.0, 10.0, 20.0, 40.0, 60.0}) {
    if (span_db / step <= max_ticks) return step;
  }
  return std::max(NiceStep(span_db, max_ticks), 100.0);
}

// Indices 0..n-1 ordered by |margin(i)| ascending (ties: by index): the margin closest to
// instability first.
template <typename Margin>
std::vector<std::size_t> ByMagnitude(std::size_t n, Margin margin) {
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::abs(margin(a)) < std::abs(margin(b));
  });
  return order;
}

}  // namespace

Script BuildBode(const BodePlot& p, const Canvas& canvas) {
  Script s;
  s.kind = "bode";
  std::vector<std::vector<double>> rows;
  rows.reserve(p.omega_rad_s.size());
  for (std::size_t i = 0; i < p.omega_rad_s.size(); ++i) {
    rows.push_back({p.omega_rad_s[i], p.magnitude_db[i], p.phase_deg[i]});
  }
  const std::string bode = s.AddData("bode", std::move(rows));
  // Extra curves: their datablocks and "with lines" specifications.
  std::vector<std::string> extra_data, extra_style;
  int next_type = 2;
  for (std::size_t c = 0; c < p.extra_curves.size(); ++c) {
    const BodeCurve& e = p.extra_curves[c];
    std::vector<std::vector<double>> extra_rows;
    for (std::size_t i = 0; i < e.omega_rad_s.size(); ++i) {
      extra_rows.push_back({e.omega_rad_s[i], e.magnitude_db[i], e.phase_deg[i]});
    }
    extra_data.push_back(s.AddData("extra" + std::to_string(c), std::move(extra_rows)));
    const int type = e.line_type > 0 ? e.line_type : next_type;
    next_type = type % 8 + 1;
    extra_style.push_back(" with lines lt " + std::to_string(type) +
                          (e.dashed ? " dt (7, 4)" : ""));
  }
  const auto visit_extra = [&p](auto&& f) {
    for (const BodeCurve& e : p.extra_curves) {
      for (std::size_t i = 0; i < e.omega_rad_s.size(); ++i) f(e, i);
    }
  };

  // Frequency axis: the data's own range when it spans a decade or more (so at least one decade
  // is labelled), else the whole decades around it.
  double w0 = p.omega_rad_s.front();
  double w1 = p.omega_rad_s.back();
  if (p.omega_range_rad_s) {
    w0 = p.omega_range_rad_s->min;
    w1 = p.omega_range_rad_s->max;
  } else if (!(std::floor(std::log10(w1) + 1e-9) > std::ceil(std::log10(w0) - 1e-9) - 0.5)) {
    w0 = std::pow(10.0, std::floor(std::log10(w0) + 1e-9));
    w1 = std::pow(10.0, std::ceil(std::log10(w1) - 1e-9));
    if (w1 <= w0) w1 = 10.0 * w0;
  }
  // The headline margins (MATLAB's margin plot): the smallest |GM| in dB and the smallest |PM|
  // are marked with an arrow and a label; the other crossovers are dots only.
  const auto gm_order = ByMagnitude(p.phase_crossovers.size(), [&](std::size_t k) {
    return p.phase_crossovers[k].gain_margin_db;
  });
  const auto pm_order = ByMagnitude(p.gain_crossovers.size(), [&](std::size_t k) {
    return p.gain_crossovers[k].phase_margin_deg;
  });
  const BodePhaseCrossover* headline_pc =
      gm_order.empty() ? nullptr : &p.phase_crossovers[gm_order.front()];
  const BodeGainCrossover* headline_gc =
      pm_order.empty() ? nullptr : &p.gain_crossovers[pm_order.front()];

  // Magnitude axis: the data (inside the frequency range), 0 dB and the margin arrows.
  double m0 = 0.0, m1 = 0.0, m_step = 20.0;
  {
    std::vector<double> seen = {0.0};
    for (std::size_t i = 0; i < p.omega_rad_s.size(); ++i) {
      if (p.omega_rad_s[i] >= w0 && p.omega_rad_s[i] <= w1) seen.push_back(p.magnitude_db[i]);
    }
    visit_extra([&](const BodeCurve& e, std::size_t i) {
      if (e.omega_rad_s[i] >= w0 && e.omega_rad_s[i] <= w1) seen.push_back(e.magnitude_db[i]);
    });
    if (headline_pc != nullptr) seen.push_back(-headline_pc->gain_margin_db);
    FiniteExtent(seen, &m0, &m1);
    m_step = DbStep(m1 - m0, 9);
    RoundOut(m_step, 0.03, &m0, &m1);
    if (p.magnitude_range_db) {
      m0 = p.magnitude_range_db->min;
      m1 = p.magnitude_range_db->max;
      m_step = DbStep(m1 - m0, 9);
    }
  }
  // Phase axis: the data, the reference lines and the margin arrows, in multiples of 45 deg.
  double f0 = -180.0, f1 = -180.0, f_step = 45.0;
  {
    std::vector<double> seen;
    for (std::size_t i = 0; i < p.omega_rad_s.size(); ++i) {
      if (p.omega_rad_s[i] >= w0 && p.omega_rad_s[i] <= w1) seen.push_back(p.phase_deg[i]);
    }
    visit_extra([&](const BodeCurve& e, std::size_t i) {
      if (e.omega_rad_s[i] >= w0 && e.omega_rad_s[i] <= w1) seen.push_back(e.phase_deg[i]);
    });
    if (headline_gc != nullptr) {
      seen.push_back(headline_gc->reference_phase_deg);
      seen.push_back(headline_gc->reference_phase_deg + headline_gc->phase_margin_deg);
    }
    if (headline_pc != nullptr) seen.push_back(headline_pc->phase_deg);
    if (!FiniteExtent(seen, &f0, &f1)) f0 = f1 = -180.0;
    f_step = PhaseStep(std::max(f1 - f0, 45.0), 8);
    // Not rounded out to the ticks (phase curves approach multiples of 90 deg
    // asymptotically, and rounding would add a whole empty step): 4 % of the span around.
    const double pad = 0.04 * std::max(f1 - f0, 45.0);
    f0 -= pad;
    f1 += pad;
    if (p.phase_range_deg) {
      f0 = p.phase_range_deg->min;
      f1 = p.phase_range_deg->max;
      f_step = PhaseStep(f1 - f0, 8);
    }
  }

  const bool titled = !p.title.empty();
  const double top = titled ? 0.93 : 0.97;
  const double split_hi = 0.545;  // bottom of the magnitude panel
  const double split_lo = 0.505;  // top of the phase panel
  const double bottom = 0.085;

  s << (titled ? "set multiplot title " + QuoteLiteral(p.title) + " font locus_font_title"
               : std::string("set multiplot"));
  s << "set lmargin at screen 0.115"
    << "set rmargin at screen 0.965";
  s << "set logscale x 10"
    << "set mxtics 10";
  s << RangeCommand("x", w0, w1);
  s << "set format x \"10^{%T}\"";

  // Dashed verticals through both panels at the headline crossover frequencies.
  std::vector<double> crossover_omegas;
  if (headline_gc != nullptr) crossover_omegas.push_back(headline_gc->omega_rad_s);
  if (headline_pc != nullptr) crossover_omegas.push_back(headline_pc->omega_rad_s);
  auto verticals = [&s, &crossover_omegas, w0, w1]() {
    for (const double w : crossover_omegas) {
      if (w < w0 || w > w1) continue;
      s << "set arrow from first " + Num(w) + ", graph 0 to first " + Num(w) +
               ", graph 1 nohead ls 103 back";
    }
  };

  // Labels keep off the curves, the crossover dots and each other (or take their first place
  // when nothing is free: a margin is never left unlabelled).
  Layout magnitude_area, phase_area;
  magnitude_area.left = phase_area.left = 0.115;
  magnitude_area.right = phase_area.right = 0.965;
  magnitude_area.top = top;
  magnitude_area.bottom = split_hi;
  phase_area.top = split_lo;
  phase_area.bottom = bottom;
  LabelPlacer magnitude_labels(magnitude_area, canvas, w0, w1, m0, m1, true);
  LabelPlacer phase_labels(phase_area, canvas, w0, w1, f0, f1, true);
  magnitude_labels.AddCurve(p.omega_rad_s, p.magnitude_db, 2.0);
  phase_labels.AddCurve(p.omega_rad_s, p.phase_deg, 2.0);
  for (const BodeCurve& e : p.extra_curves) {
    magnitude_labels.AddCurve(e.omega_rad_s, e.magnitude_db, 2.0);
    phase_labels.AddCurve(e.omega_rad_s, e.phase_deg, 2.0);
  }
  for (const auto& gc : p.gain_crossovers) {
    magnitude_labels.AddMarker(gc.omega_rad_s, 0.0, 5.0);
    phase_labels.AddMarker(gc.omega_rad_s, gc.reference_phase_deg + gc.phase_margin_deg, 5.0);
  }
  for (const auto& pc : p.phase_crossovers) {
    magnitude_labels.AddMarker(pc.omega_rad_s, -pc.gain_margin_db, 5.0);
    phase_labels.AddMarker(pc.omega_rad_s, pc.phase_deg, 5.0);
  }
  using P = LabelPlacer::Placement;
  const std::vector<P> right_first = {P{"left", 1.0, 0.0},  P{"right", -1.0, 0.0},
                                      P{"left", 1.0, 1.2},  P{"right", -1.0, 1.2},
                                      P{"left", 1.0, -1.2}, P{"right", -1.0, -1.2}};
  const std::vector<P> left_first = {P{"right", -1.0, 0.0},  P{"left", 1.0, 0.0},
                                     P{"right", -1.0, 1.2},  P{"left", 1.0, 1.2},
                                     P{"right", -1.0, -1.2}, P{"left", 1.0, -1.2}};
  const std::string margin_style = "tc rgb locus_color_margin boxed front";

  // --- Magnitude panel ---
  s << "set tmargin at screen " + Num(top) << "set bmargin at screen " + Num(split_hi);
  s << "set format x \"\""
    << "unset xlabel";
  s << "set ylabel \"Magnitude (dB)\"";
  s << RangeCommand("y", m0, m1);
  s << "set ytics " + Num(m_step) << "set mytics 2";
  s << "set arrow from graph 0, first 0 to graph 1, first 0 as 3";
  verticals();
  std::vector<std::vector<double>> gc_points, pc_points;
  for (const auto& pc : p.phase_crossovers) {
    pc_points.push_back({pc.omega_rad_s, -pc.gain_margin_db, pc.phase_deg});
  }
  if (const BodePhaseCrossover* pc = headline_pc) {
    const double y = -pc->gain_margin_db;
    if (std::abs(pc->gain_margin_db) > 1e-9 * (m1 - m0)) {
      s << "set arrow from " + At(pc->omega_rad_s, y) + " to " + At(pc->omega_rad_s, 0.0) +
               " as 1 front";
    }
    // Right of the arrow first: a falling magnitude curve is below -GM there.
    const std::string text =
        "GM = " + Short(pc->gain_margin_db) + " dB at " + Short(pc->omega_rad_s) + " rad/s";
    magnitude_labels.Place(s, text, pc->omega_rad_s, y / 2.0, false, right_first, margin_style,
                           true);
  }
  for (const auto& gc : p.gain_crossovers) {
    gc_points.push_back({gc.omega_rad_s, 0.0, gc.reference_phase_deg + gc.phase_margin_deg});
  }
  const std::string gcd = gc_points.empty() ? "" : s.AddData("gain_crossovers", gc_points);
  const std::string pcd = pc_points.empty() ? "" : s.AddData("phase_crossovers", pc_points);
  bool keyed = !p.curve_label.empty();
  for (const BodeCurve& e : p.extra_curves) keyed = keyed || !e.label.empty();
  if (keyed) {
    s << "set key inside right top vertical Left reverse";
  } else {
    s << "unset key";
  }
  std::string plot = "plot " + bode + " using 1:2 with lines lt 1 " +
                     (p.curve_label.empty() ? std::string("notitle")
                                            : "title " + Quote(p.curve_label) + " noenhanced");
  for (std::size_t c = 0; c < extra_data.size(); ++c) {
    const std::string& label = p.extra_curves[c].label;
    plot += ", " + extra_data[c] + " using 1:2" + extra_style[c] + " " +
            (label.empty() ? std::string("notitle") : "title " + Quote(label) + " noenhanced");
  }
  if (!gcd.empty()) {
    plot += ", " + gcd + " using 1:2 with points pt 7 ps 0.9 lc rgb locus_color_margin notitle";
  }
  if (!pcd.empty()) {
    plot += ", " + pcd + " using 1:2 with points pt 7 ps 0.9 lc rgb locus_color_margin notitle";
  }
  s << plot;
  s << "unset arrow"
    << "unset label"
    << "unset key";

  // --- Phase panel ---
  s << "set tmargin at screen " + Num(split_lo) << "set bmargin at screen " + Num(bottom);
  s << "set format x \"10^{%T}\"";
  s << "set xlabel \"Frequency ω (rad/s)\"";
  s << "set ylabel \"Phase (deg)\"";
  s << RangeCommand("y", f0, f1);
  // Ticks on the reference lines -180 - 360 k (every step divides 360 or is a multiple of it).
  s << "set ytics " + Num(-180.0 + f_step * std::ceil((f0 + 180.0) / f_step)) + ", " + Num(f_step)
    << "set mytics 3";
  for (double ref = -180.0 + 360.0 * std::ceil((f0 + 180.0) / 360.0); ref <= f1; ref += 360.0) {
    s << "set arrow from graph 0, first " + Num(ref) + " to graph 1, first " + Num(ref) + " as 3";
  }
  verticals();
  // A phase margin too short to read on this axis (a delay's phase spans many turns) is also
  // shown magnified in an inset, the place it shows dashed in the panel (bode_inset.hpp).
  std::optional<PhaseInset> inset;
  if (headline_gc != nullptr) {
    inset = ChoosePhaseInset(p, *headline_gc, phase_area, canvas, w0, w1, f0, f1);
  }
  if (inset) {
    phase_labels.AddPixelBox(inset->ground_x0_px, inset->ground_x1_px, inset->ground_y0_px,
                             inset->ground_y1_px);
    s << "set object 1 rect from " + At(inset->w_lo, inset->y_lo) + " to " +
             At(inset->w_hi, inset->y_hi) +
             " fs empty border lc rgb locus_color_reference dt (4, 3) lw 1 front";
  }
  if (const BodeGainCrossover* gc = headline_gc) {
    const double y0 = gc->reference_phase_deg;
    const double y1 = gc->reference_phase_deg + gc->phase_margin_deg;
    if (std::abs(gc->phase_margin_deg) > 1e-9 * (f1 - f0)) {
      s << "set arrow from " + At(gc->omega_rad_s, y0) + " to " + At(gc->omega_rad_s, y1) +
               " as 1 front";
    }
    // Left of the arrow first: a falling phase curve is above the arrow's top there.
    const std::string text =
        "PM = " + Short(gc->phase_margin_deg) + "° at " + Short(gc->omega_rad_s) + " rad/s";
    phase_labels.Place(s, text, gc->omega_rad_s, (y0 + y1) / 2.0, false, left_first, margin_style,
                       true);
  }
  plot = "plot " + bode + " using 1:3 with lines lt 1 notitle";
  for (std::size_t c = 0; c < extra_data.size(); ++c) {
    plot += ", " + extra_data[c] + " using 1:3" + extra_style[c] + " notitle";
  }
  if (!gcd.empty()) {
    plot += ", " + gcd + " using 1:3 with points pt 7 ps 0.9 lc rgb locus_color_margin notitle";
  }
  if (!pcd.empty()) {
    plot += ", " + pcd + " using 1:3 with points pt 7 ps 0.9 lc rgb locus_color_margin notitle";
  }
  s << plot;
  if (inset) {
    const double y1 = headline_gc->reference_phase_deg + headline_gc->phase_margin_deg;
    const std::string curve = s.AddData("phase_detail", DetailRows(p, *inset, *headline_gc));
    const std::string point = s.AddData("phase_detail_crossover", {{headline_gc->omega_rad_s, y1}});
    EmitPhaseInset(s, *inset, *headline_gc, phase_area, canvas, curve, point);
  }
  s << "unset multiplot";
  return s;
}

}  // namespace locus::plots::detail
