// The root-locus figure.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "script.hpp"

namespace locus::plots::detail {
namespace {

constexpr double kPi = std::numbers::pi;
using C = std::complex<double>;

bool Finite(C z) {
  return std::isfinite(z.real()) && std::isfinite(z.imag());
}

struct View {
  double x0, x1, y0, y1;
  bool Contains(C z) const {
    return z.real() >= x0 && z.real() <= x1 && z.imag() >= y0 && z.imag() <= y1;
  }
  double Width() const { return x1 - x0; }
};

/// The default view (see RootLocusPlot): the dominant region around the lowest j omega
/// crossings, or every special point when there is none.
View DefaultView(const RootLocusPlot& p, double aspect) {
  // omega_c: the highest of the (at most 3) crossings with gain <= 3 x the lowest crossing gain.
  double radius = std::numeric_limits<double>::infinity();
  {
    std::vector<RootLocusAxisCrossing> cs = p.axis_crossings;
    std::sort(cs.begin(), cs.end(), [](const auto& a, const auto& b) { return a.gain < b.gain; });
    double omega_c = 0.0;
    for (std::size_t i = 0; i < cs.size() && i < 3; ++i) {
      if (cs[i].gain <= 3.0 * cs.front().gain) omega_c = std::max(omega_c, cs[i].omega_rad_s);
    }
    if (omega_c > 0.0) radius = 3.0 * omega_c;
  }
  const auto near = [radius](C z, double factor) {
    return std::abs(z.real()) <= factor * radius && std::abs(z.imag()) <= factor * radius;
  };
  std::vector<C> points;
  double gain_of_interest = -1.0;
  for (const auto& z : p.open_loop_poles)
    if (near(z, 1.0)) points.push_back(z);
  for (const auto& z : p.open_loop_zeros)
    if (near(z, 1.0)) points.push_back(z);
  for (const auto& b : p.breakaway_points) {
    if (!near(b.s, 1.0)) continue;
    points.push_back(b.s);
    gain_of_interest = std::max(gain_of_interest, b.gain);
  }
  for (const auto& c : p.axis_crossings) {
    if (!near({0.0, c.omega_rad_s}, 1.0)) continue;
    points.push_back({0.0, c.omega_rad_s});
    gain_of_interest = std::max(gain_of_interest, c.gain);
  }
  for (const auto& set : p.closed_loop_poles) {
    for (const auto& z : set.poles)
      if (near(z, 0.5)) points.push_back(z);
    gain_of_interest = std::max(gain_of_interest, set.gain);
  }
  if (p.asymptotes && near({p.asymptotes->centroid_1_s, 0.0}, 1.0)) {
    points.push_back({p.asymptotes->centroid_1_s, 0.0});
  }
  for (const auto& br : p.branches) {
    for (std::size_t i = 0; i < br.s.size(); ++i) {
      if ((i == 0 || br.gain[i] <= gain_of_interest) && near(br.s[i], 1.0)) {
        points.push_back(br.s[i]);
      }
    }
  }
  View v{0.0, 0.0, 0.0, 0.0};
  for (const auto& z : points) {
    if (!Finite(z)) continue;
    v.x0 = std::min(v.x0, z.real());
    v.x1 = std::max(v.x1, z.real());
    v.y1 = std::max(v.y1, std::abs(z.imag()));
  }
  v.y0 = -v.y1;
  double extent = std::max(v.x1 - v.x0, v.y1 - v.y0);
  if (!(extent > 0.0)) extent = 1.0;
  const double margin = 0.25 * extent;
  v.x0 -= margin;
  v.x1 += margin;
  v.y0 -= margin;
  v.y1 += margin;
  FitAspect(aspect, &v.x0, &v.x1, &v.y0, &v.y1);
  return v;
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

// "NAME = value": 4 significant digits, or 10^{n} for a power of ten outside 1e-3..1e5; the one
// format of every gain on the figure.
std::string GainText(const std::string& name, double k) {
  const double e = std::round(std::log10(std::abs(k)));
  const bool power = k > 0.0 && std::abs(k - std::pow(10.0, e)) <= 1e-12 * k;
  if (power && (k < 1e-3 || k >= 1e5)) return name + " = 10^{" + Short(e, 3) + "}";
  return name + " = " + Short(k, 4);
}

std::vector<std::vector<double>> Points(const std::vector<C>& zs) {
  std::vector<std::vector<double>> rows;
  for (const auto& z : zs) rows.push_back({z.real(), z.imag()});
  return rows;
}

}  // namespace

Script BuildRootLocus(const RootLocusPlot& p, const Canvas& canvas) {
  Script s;
  s.kind = "rlocus";
  // The key's entries, in plot order.
  const std::string t_damping = "Constant damping ζ", t_natural = "Constant ω_n (rad/s)",
                    t_zeros = "Open-loop zeros", t_poles = "Open-loop poles",
                    t_breakaway = "Breakaway points", t_crossings = "jω-axis crossings",
                    t_ticks = "Gain " + p.gain_name + " = 10^n";
  const std::string t_asymptotes =
      p.asymptotes ? "Asymptotes, σ_a = " + Short(p.asymptotes->centroid_1_s) : "";
  std::vector<std::string> titles;
  auto entry = [&titles](bool present, const std::string& t) {
    if (present) titles.push_back(t);
  };
  entry(!p.damping_ratios.empty(), t_damping);
  entry(!p.natural_frequencies_rad_s.empty(), t_natural);
  entry(p.asymptotes && !p.asymptotes->angles_deg.empty(), t_asymptotes);
  entry(!p.open_loop_zeros.empty(), t_zeros);
  entry(!p.open_loop_poles.empty(), t_poles);
  entry(!p.breakaway_points.empty(), t_breakaway);
  entry(!p.axis_crossings.empty(), t_crossings);
  const std::size_t first_closed_loop = titles.size();
  for (const auto& set : p.closed_loop_poles) {
    titles.push_back("Closed-loop poles, " + GainText(p.gain_name, set.gain));
  }
  entry(p.gain_ticks, t_ticks);
  const Layout layout = MakeLayout(canvas, !p.title.empty(), titles);

  View v{};
  if (p.real_range_1_s) {
    v = {p.real_range_1_s->min, p.real_range_1_s->max, p.imag_range_rad_s->min,
         p.imag_range_rad_s->max};
  } else {
    v = DefaultView(p, layout.Aspect(canvas));
  }
  const double far = 4.0 * std::max(v.x1 - v.x0, v.y1 - v.y0) +
                     std::max({std::abs(v.x0), std::abs(v.x1), std::abs(v.y0), std::abs(v.y1)});
  const double nan = std::nan("");

  if (!p.title.empty()) s << "set title " + QuoteLiteral(p.title);
  s << "set size ratio -1";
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
    std::vector<std::vector<double>> rays;
    for (const double angle : p.asymptotes->angles_deg) {
      const double a = angle * kPi / 180.0;
      rays.push_back({p.asymptotes->centroid_1_s, 0.0});
      rays.push_back({p.asymptotes->centroid_1_s + far * std::cos(a), far * std::sin(a)});
      rays.push_back({nan, nan});
    }
    plots.push_back(s.AddData("asymptotes", std::move(rays)) +
                    " using 1:2 with lines ls 102 title " + Quote(t_asymptotes));
  }

  // Branches, one colour each.
  for (std::size_t b = 0; b < p.branches.size(); ++b) {
    std::vector<std::vector<double>> rows;
    for (const auto& z : p.branches[b].s) rows.push_back({z.real(), z.imag()});
    plots.push_back(s.AddData("branch_" + std::to_string(b + 1), std::move(rows)) +
                    " using 1:2 with lines lt " + std::to_string(b % 8 + 1) + " notitle");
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
                    Quote(titles[first_closed_loop + k]));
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
  return s;
}

}  // namespace locus::plots::detail
