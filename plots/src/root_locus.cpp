// The root-locus figure.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "root_locus_views_detail.hpp"
#include "script.hpp"

namespace locus::plots::detail {
namespace {

constexpr double kPi = std::numbers::pi;
using C = std::complex<double>;

bool Finite(C z) {
  return std::isfinite(z.real()) && std::isfinite(z.imag());
}

/// s on the branch at gain k (interpolated between samples, linearly in log K where both
/// gains are positive), or nullopt when k is outside the branch's gains.
// The branch at gain k: its mark when one is at k (exact), else interpolated in log K between
// the points around k; *tangent is the direction of the segment around k.
std::optional<C> AtGain(const RootLocusBranch& br, double k, C* tangent) {
  std::optional<C> mark;
  for (std::size_t i = 0; i < br.mark_gain.size() && i < br.mark_s.size(); ++i)
    if (std::abs(br.mark_gain[i] - k) <= 1e-12 * k && Finite(br.mark_s[i])) mark = br.mark_s[i];
  for (std::size_t i = 1; i < br.gain.size(); ++i) {
    const double g0 = br.gain[i - 1], g1 = br.gain[i];
    if (!(g0 <= k && k <= g1) || !(g1 > g0)) continue;
    const double t = g0 > 0.0 ? std::log(k / g0) / std::log(g1 / g0) : (k - g0) / (g1 - g0);
    const C a = br.s[i - 1], b = br.s[i];
    if (!Finite(a) || !Finite(b)) return std::nullopt;
    *tangent = b - a;
    return mark ? *mark : a + t * (b - a);
  }
  return std::nullopt;
}

std::vector<std::vector<double>> Points(const std::vector<C>& zs) {
  std::vector<std::vector<double>> rows;
  for (const auto& z : zs) rows.push_back({z.real(), z.imag()});
  return rows;
}

/// The second panel: the full view, with the main view outlined, the branches and markers, no
/// labels and no key (the main panel's key names everything). `comparison` is the comparison
/// datablock ("" for none).
// The asymptotes as rays from the centroid out to `far` (1/s), NaN rows between them.
std::vector<std::vector<double>> AsymptoteRays(const RootLocusAsymptotes& a, double far) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::vector<double>> rays;
  for (const double angle : a.angles_deg) {
    const double r = angle * kPi / 180.0;
    rays.push_back({a.centroid_1_s, 0.0});
    rays.push_back({a.centroid_1_s + far * std::cos(r), far * std::sin(r)});
    rays.push_back({nan, nan});
  }
  return rays;
}

/// A tick step of 1, 2 or 5 times a power of ten, at least a fifth of `range` (so 3 to 6 ticks).
double OverviewTickStep(double range) {
  const double raw = range / 5.0;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * decade >= raw) return m * decade;
  }
  return 10.0 * decade;
}

void DrawOverview(Script& s, const RootLocusPlot& p, const RootLocusPanels& panels,
                  const std::string& comparison, const std::string& comparison_style) {
  const View& o = panels.overview_view;
  const View& m = panels.main_view;
  s << "unset label"
    << "unset arrow"
    << "unset object"
    << "unset key"
    << "unset xlabel"
    << "unset ylabel"
    << "set title \"Full view\" font locus_font_small offset 0, -0.6";
  s << "set lmargin at screen " + Num(panels.overview_area.left)
    << "set rmargin at screen " + Num(panels.overview_area.right)
    << "set bmargin at screen " + Num(panels.overview_area.bottom)
    << "set tmargin at screen " + Num(panels.overview_area.top);
  s << (panels.overview_equal_scale ? "set size ratio -1" : "set size noratio");
  s << RangeCommand("x", o.x0, o.x1) << RangeCommand("y", o.y0, o.y1);
  // At most 6 ticks per axis: the panel is about a quarter of the image wide, and gnuplot's
  // automatic ticks for -48..48 (every 10) run into each other there.
  s << "set xtics " + Num(OverviewTickStep(o.x1 - o.x0)) + " font locus_font_small"
    << "set ytics " + Num(OverviewTickStep(o.y1 - o.y0)) + " font locus_font_small";
  s << "set object 1 rect from " + At(m.x0, m.y0) + " to " + At(m.x1, m.y1) +
           " fs empty border lc rgb locus_color_reference lw 1 dt (3, 2) back";
  std::vector<std::string> plots;
  if (p.asymptotes && !p.asymptotes->angles_deg.empty()) {
    const double far = 4.0 * std::max(o.x1 - o.x0, o.y1 - o.y0) +
                       std::max({std::abs(o.x0), std::abs(o.x1), std::abs(o.y0), std::abs(o.y1)});
    plots.push_back(s.AddData("overview_asymptotes", AsymptoteRays(*p.asymptotes, far)) +
                    " using 1:2 with lines ls 102 notitle");
  }
  for (std::size_t b = 0; b < p.branches.size(); ++b) {
    plots.push_back("$branch_" + std::to_string(b + 1) + " using 1:2 with lines lt " +
                    std::to_string(b % 8 + 1) + " notitle");
  }
  if (!comparison.empty()) {
    plots.push_back(comparison + " using 1:2 with lines " + comparison_style + " notitle");
  }
  const auto markers = [&](const std::string& block, const std::string& style) {
    plots.push_back("$" + block + " using 1:2 with points " + style + " ps 1.1 notitle");
  };
  if (!p.open_loop_zeros.empty()) markers("zeros", "ls 106");
  if (!p.open_loop_poles.empty()) markers("poles", "ls 105");
  if (!p.breakaway_points.empty()) markers("breakaway", "ls 107");
  if (!p.axis_crossings.empty()) markers("axis_crossings", "ls 108");
  for (std::size_t k = 0; k < p.closed_loop_poles.size(); ++k) {
    markers("closed_loop_" + std::to_string(k + 1), "ls " + std::to_string(121 + k));
  }
  std::string plot = "plot ";
  for (std::size_t i = 0; i < plots.size(); ++i) plot += (i ? ", " : "") + plots[i];
  s << plot;
}

}  // namespace

Script BuildRootLocus(const RootLocusPlot& given, const Canvas& canvas) {
  const RootLocusPanels panels = PlanRootLocusPanels(given, canvas);
  // A single panel draws (and its key lists) only the markers in its view.
  const RootLocusPlot& p = panels.shown ? *panels.shown : given;
  Script s;
  s.kind = "rlocus";
  // The key's entries, in plot order.
  const RootLocusKey key = RootLocusKeyTitles(p);
  const std::string t_damping = "Constant damping ζ", t_natural = "Constant ω_n (rad/s)",
                    t_zeros = "Open-loop zeros", t_poles = "Open-loop poles",
                    t_breakaway = "Breakaway points", t_crossings = "jω-axis crossings",
                    t_ticks = "Gain " + p.gain_name + " = 10^n";
  const std::string t_asymptotes =
      p.asymptotes ? "Asymptotes, σ_a = " + Short(p.asymptotes->centroid_1_s) : "";
  const Layout& layout = panels.main;
  const View v = panels.main_view;
  const double far = 4.0 * std::max(v.x1 - v.x0, v.y1 - v.y0) +
                     std::max({std::abs(v.x0), std::abs(v.x1), std::abs(v.y0), std::abs(v.y1)});
  const double nan = std::nan("");

  if (panels.overview) s << "set multiplot";
  if (!p.title.empty()) s << "set title " + QuoteLiteral(p.title);
  s << (panels.main_equal_scale ? "set size ratio -1" : "set size noratio");
  s << "set xlabel \"Real axis σ (1/s)\""
    << "set ylabel \"Imaginary axis jω (rad/s)\"";
  s << RangeCommand("x", v.x0, v.x1) << RangeCommand("y", v.y0, v.y1);
  s << "set xzeroaxis lt 1 lw 1 lc rgb locus_color_reference";
  s << "set yzeroaxis lt 1 lw 1 lc rgb locus_color_reference";
  ApplyLayout(s, layout);

  // Labels keep off the markers and each other.
  LabelPlacer labels(layout, canvas, v.x0, v.x1, v.y0, v.y1);
  for (const auto& z : p.open_loop_poles) labels.AddMarker(z.real(), z.imag());
  for (const auto& z : p.open_loop_zeros) labels.AddMarker(z.real(), z.imag());
  for (const auto& b : p.breakaway_points) labels.AddMarker(b.s.real(), b.s.imag());
  for (const auto& c : p.axis_crossings) {
    labels.AddMarker(0.0, c.omega_rad_s);
    labels.AddMarker(0.0, -c.omega_rad_s);
  }
  for (const auto& set : p.closed_loop_poles) {
    for (const auto& z : set.poles) labels.AddMarker(z.real(), z.imag());
  }
  // And off the branches (the compared ones too).
  for (const auto* branches : {&p.branches, &p.comparison_branches}) {
    for (const RootLocusBranch& b : *branches) {
      std::vector<double> x(b.s.size()), y(b.s.size());
      for (std::size_t i = 0; i < b.s.size(); ++i) {
        x[i] = b.s[i].real();
        y[i] = b.s[i].imag();
      }
      labels.AddCurve(x, y, 2.0);
    }
  }
  const std::string guide_text = "tc rgb '#707070' front";
  using P = LabelPlacer::Placement;

  // The gains at the imaginary-axis crossings first: they matter most.
  for (const auto& c : p.axis_crossings) {
    const bool in_view = v.Contains({0.0, c.omega_rad_s});
    labels.Place(s, GainText(p.gain_name, c.gain), 0.0, c.omega_rad_s, false,
                 {P{"left", 1.0, 0.0}, P{"right", -1.0, 0.0}, P{"left", 0.8, 0.8},
                  P{"right", -0.8, 0.8}, P{"left", 0.8, -0.8}, P{"right", -0.8, -0.8}},
                 "tc rgb locus_color_crossing front", in_view);
  }

  std::vector<std::string> plots;
  // A comparison: one key entry for each locus, none per branch.
  const bool compared = !p.comparison_branches.empty();
  const std::string comparison_style = "lc rgb '#000000' lw 1 dt (3, 4)";
  if (compared) {
    plots.push_back("keyentry with lines lt 1 title " + Quote(p.branches_label));
    plots.push_back("keyentry with lines " + comparison_style + " title " +
                    Quote(p.comparison_label));
  }

  // Guides: constant damping rays and constant natural-frequency arcs, behind everything.
  if (!p.damping_ratios.empty()) {
    std::vector<std::vector<double>> rays;
    for (const double zeta : p.damping_ratios) {
      const double c = -zeta, d = std::sqrt(1.0 - zeta * zeta);
      rays.push_back({0.0, 0.0});
      rays.push_back({far * c, far * d});
      rays.push_back({nan, nan});
      rays.push_back({0.0, 0.0});
      rays.push_back({far * c, -far * d});
      rays.push_back({nan, nan});
      // Label near where the upper ray leaves the view (or further in).
      double t = far;
      if (v.x0 < 0.0) t = std::min(t, v.x0 / c);
      if (v.y1 > 0.0) t = std::min(t, v.y1 / d);
      for (const double f : {0.92, 0.8, 0.65, 0.5}) {
        if (labels.Place(s, "ζ = " + Short(zeta, 3), f * t * c, f * t * d, true,
                         {P{"center", 0.0, 0.0}}, "boxed " + guide_text)) {
          break;
        }
      }
    }
    plots.push_back(s.AddData("damping", std::move(rays)) + " using 1:2 with lines ls 103 title " +
                    Quote(t_damping));
  }
  if (!p.natural_frequencies_rad_s.empty()) {
    std::vector<std::vector<double>> arcs;
    for (const double wn : p.natural_frequencies_rad_s) {
      for (int k = 0; k <= 180; ++k) {
        const double a = (90.0 + k) * kPi / 180.0;
        arcs.push_back({wn * std::cos(a), wn * std::sin(a)});
      }
      arcs.push_back({nan, nan});
      // Label on the arc in the lower half plane (the upper half has the gain labels).
      for (const double deg : {200.0, 215.0, 235.0, 255.0, 190.0}) {
        const double a = deg * kPi / 180.0;
        if (labels.Place(s, "ω_n = " + Short(wn, 3), wn * std::cos(a), wn * std::sin(a), true,
                         {P{"center", 0.0, 0.0}}, "boxed " + guide_text)) {
          break;
        }
      }
    }
    plots.push_back(s.AddData("natural_frequency", std::move(arcs)) +
                    " using 1:2 with lines ls 103 dt (6, 3) title " + Quote(t_natural));
  }
  if (p.asymptotes && !p.asymptotes->angles_deg.empty()) {
    plots.push_back(s.AddData("asymptotes", AsymptoteRays(*p.asymptotes, far)) +
                    " using 1:2 with lines ls 102 title " + Quote(t_asymptotes));
  }

  // Branches, one colour each.
  for (std::size_t b = 0; b < p.branches.size(); ++b) {
    std::vector<std::vector<double>> rows;
    for (const auto& z : p.branches[b].s) rows.push_back({z.real(), z.imag()});
    plots.push_back(s.AddData("branch_" + std::to_string(b + 1), std::move(rows)) +
                    " using 1:2 with lines lt " + std::to_string(b % 8 + 1) + " notitle");
  }
  // The comparison's branches over them, in one datablock (NaN rows between branches).
  std::string comparison_data;
  if (compared) {
    std::vector<std::vector<double>> rows;
    for (const auto& br : p.comparison_branches) {
      for (const auto& z : br.s) rows.push_back({z.real(), z.imag()});
      rows.push_back({nan, nan});
    }
    comparison_data = s.AddData("comparison", std::move(rows));
    plots.push_back(comparison_data + " using 1:2 with lines " + comparison_style + " notitle");
  }

  // Markers.
  if (!p.open_loop_zeros.empty()) {
    plots.push_back(s.AddData("zeros", Points(p.open_loop_zeros)) +
                    " using 1:2 with points ls 106 title " + Quote(t_zeros));
  }
  if (!p.open_loop_poles.empty()) {
    plots.push_back(s.AddData("poles", Points(p.open_loop_poles)) +
                    " using 1:2 with points ls 105 title " + Quote(t_poles));
  }
  if (!p.breakaway_points.empty()) {
    std::vector<C> zs;
    for (const auto& b : p.breakaway_points) zs.push_back(b.s);
    plots.push_back(s.AddData("breakaway", Points(zs)) + " using 1:2 with points ls 107 title " +
                    Quote(t_breakaway));
  }
  if (!p.axis_crossings.empty()) {
    std::vector<C> zs;
    for (const auto& c : p.axis_crossings) {
      zs.push_back({0.0, c.omega_rad_s});
      if (c.omega_rad_s > 0.0) zs.push_back({0.0, -c.omega_rad_s});
    }
    plots.push_back(s.AddData("axis_crossings", Points(zs)) +
                    " using 1:2 with points ls 108 title " + Quote(t_crossings));
  }
  for (std::size_t k = 0; k < p.closed_loop_poles.size(); ++k) {
    const auto& set = p.closed_loop_poles[k];
    plots.push_back(s.AddData("closed_loop_" + std::to_string(k + 1), Points(set.poles)) +
                    " using 1:2 with points ls " + std::to_string(121 + k) + " title " +
                    Quote(key.titles[key.first_closed_loop + k]));
  }

  // Gain ticks at K = 10^n along every branch; labels in the upper half plane where free,
  // on either side of the branch.
  if (p.gain_ticks) {
    std::vector<std::vector<double>> ticks;
    std::vector<C> ticked;
    for (const auto& br : p.branches) {
      double g_min = 0.0, g_max = 0.0;
      for (const auto* gains : {&br.gain, &br.mark_gain}) {
        for (const double g : *gains) {
          if (g > 0.0 && (g_min == 0.0 || g < g_min)) g_min = g;
          g_max = std::max(g_max, g);
        }
      }
      if (!(g_min > 0.0)) continue;
      for (int e = static_cast<int>(std::ceil(std::log10(g_min) - 1e-12));
           e <= static_cast<int>(std::floor(std::log10(g_max) + 1e-12)); ++e) {
        const double k = std::pow(10.0, e);
        C tangent;
        const auto z = AtGain(br, k, &tangent);
        // No tick on or right next to a marker (an open-loop pole at small gains, a
        // closed-loop pole at its own gain): it could not be told apart.
        if (!z || !v.Contains(*z) || !labels.Free(z->real(), z->imag(), 5.0)) continue;
        // One tick where branches meet (a breakaway at this very gain).
        if (std::any_of(ticked.begin(), ticked.end(),
                        [&](C o) { return std::abs(o - *z) < 1e-3 * v.Width(); })) {
          continue;
        }
        ticked.push_back(*z);
        ticks.push_back({z->real(), z->imag()});
        if (z->imag() < -1e-9 * v.Width()) continue;
        C normal = std::abs(tangent) > 0.0 ? C(-tangent.imag(), tangent.real()) / std::abs(tangent)
                                           : C(0.0, 1.0);
        if (normal.imag() < 0.0 || (std::abs(normal.imag()) < 1e-9 && normal.real() < 0.0)) {
          normal = -normal;
        }
        auto side = [](C n) {
          const std::string align = n.real() > 0.35    ? "left"
                                    : n.real() < -0.35 ? "right"
                                                       : "center";
          return P{align, 0.9 * n.real(), 0.95 * n.imag()};
        };
        labels.Place(s, GainText(p.gain_name, k), z->real(), z->imag(), true,
                     {side(normal), side(-normal)}, "front");
        labels.AddMarker(z->real(), z->imag(), 3.0);
      }
    }
    if (!ticks.empty()) {
      plots.push_back(s.AddData("gain_ticks", std::move(ticks)) +
                      " using 1:2 with points ls 110 title " + Quote(t_ticks));
    }
  }

  std::string plot = "plot ";
  for (std::size_t i = 0; i < plots.size(); ++i) plot += (i ? ", " : "") + plots[i];
  s << plot;
  if (panels.overview) {
    DrawOverview(s, p, panels, comparison_data, comparison_style);
    s << "unset multiplot";
  }
  return s;
}

}  // namespace locus::plots::detail
