// The root-locus figure's views: the dominant-region default view, the overview and the panel
// layout (root_locus_views.hpp, root_locus_views_detail.hpp).
#include "locus/plots/root_locus_views.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "locus/core/error.hpp"
#include "root_locus_views_detail.hpp"

namespace locus::plots {
namespace detail {
namespace {

using C = std::complex<double>;

bool Finite(C z) {
  return std::isfinite(z.real()) && std::isfinite(z.imag());
}

/// `box` with a margin of `fraction` of its larger extent, widened to `aspect` when that keeps
/// within kMaxEqualScaleStretch (*equal_scale true); else with a margin of `fraction` of each
/// range's own span, the axes scaled separately (*equal_scale false).
View Frame(const View& box, double fraction, double aspect, bool* equal_scale) {
  double extent = std::max(box.x1 - box.x0, box.y1 - box.y0);
  if (!(extent > 0.0)) extent = 1.0;
  const double margin = fraction * extent;
  View equal{box.x0 - margin, box.x1 + margin, box.y0 - margin, box.y1 + margin};
  const bool fits = FitEqualScale(aspect, kMaxEqualScaleStretch, &equal);
  if (equal_scale != nullptr) *equal_scale = fits;
  if (fits) return equal;
  const double mx = fraction * (box.x1 - box.x0 > 0.0 ? box.x1 - box.x0 : extent);
  const double my = fraction * (box.y1 - box.y0 > 0.0 ? box.y1 - box.y0 : extent);
  return {box.x0 - mx, box.x1 + mx, box.y0 - my, box.y1 + my};
}

/// The default view (see RootLocusPlot): the dominant region around the lowest j omega
/// crossings, or every special point when there is none; `equal_scale` says whether its axes are
/// equally scaled (kMaxEqualScaleStretch).
View DefaultView(const RootLocusPlot& p, double aspect, bool* equal_scale = nullptr) {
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
      if (near(z, 1.0)) points.push_back(z);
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
  View v;
  for (const auto& z : points) {
    if (!Finite(z)) continue;
    v.x0 = std::min(v.x0, z.real());
    v.x1 = std::max(v.x1, z.real());
    v.y1 = std::max(v.y1, std::abs(z.imag()));
  }
  v.y0 = -v.y1;
  return Frame(v, 0.25, aspect, equal_scale);
}

/// The points the full view shows, each with what it is (RootLocusViews::outside's words).
std::vector<std::pair<C, const char*>> FullViewPoints(const RootLocusPlot& p) {
  std::vector<std::pair<C, const char*>> out;
  double gain_of_interest = -1.0;
  for (const auto& z : p.open_loop_poles) out.emplace_back(z, "open-loop poles");
  for (const auto& z : p.open_loop_zeros) out.emplace_back(z, "open-loop zeros");
  for (const auto& b : p.breakaway_points) {
    out.emplace_back(b.s, "breakaway points");
    gain_of_interest = std::max(gain_of_interest, b.gain);
  }
  for (const auto& c : p.axis_crossings) {
    out.emplace_back(C(0.0, c.omega_rad_s), "jω-axis crossings");
    out.emplace_back(C(0.0, -c.omega_rad_s), "jω-axis crossings");
    gain_of_interest = std::max(gain_of_interest, c.gain);
  }
  for (const auto& set : p.closed_loop_poles) {
    for (const auto& z : set.poles) out.emplace_back(z, "closed-loop poles");
    gain_of_interest = std::max(gain_of_interest, set.gain);
  }
  if (p.asymptotes && !p.asymptotes->angles_deg.empty()) {
    out.emplace_back(C(p.asymptotes->centroid_1_s, 0.0), "asymptote centroid");
  }
  for (const auto& br : p.branches) {
    for (std::size_t i = 0; i < br.s.size(); ++i) {
      if (i == 0 || br.gain[i] <= gain_of_interest) out.emplace_back(br.s[i], "branches");
    }
  }
  return out;
}

/// What of the full view lies outside `v`, each kind once, in FullViewPoints' order.
std::vector<std::string> Outside(const RootLocusPlot& p, const View& v) {
  const double slack = 1e-9 * std::max(v.x1 - v.x0, v.y1 - v.y0);
  const View grown{v.x0 - slack, v.x1 + slack, v.y0 - slack, v.y1 + slack};
  std::vector<std::string> out;
  for (const auto& [z, what] : FullViewPoints(p)) {
    if (!Finite(z) || grown.Contains(z)) continue;
    if (std::find(out.begin(), out.end(), what) == out.end()) out.emplace_back(what);
  }
  return out;
}

bool Automatic(const RootLocusPlot& p) {
  return !p.real_range_1_s && !p.imag_range_rad_s;
}

View GivenView(const RootLocusPlot& p) {
  // Both or neither (RootLocusPlot::IsValid); axis_limits.cpp fills the other when one is set.
  if (!p.real_range_1_s || !p.imag_range_rad_s) return {-1.0, 1.0, -1.0, 1.0};
  return {p.real_range_1_s->min, p.real_range_1_s->max, p.imag_range_rad_s->min,
          p.imag_range_rad_s->max};
}

/// Whether the ray from (x, 0) at angle_deg meets the view (slab method).
bool RayMeets(double x, double angle_deg, const View& v) {
  const double a = angle_deg * 3.14159265358979323846 / 180.0;
  const double dx = std::cos(a), dy = std::sin(a);
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  const auto slab = [&](double origin, double d, double lo, double hi) {
    if (std::abs(d) < 1e-15) return origin >= lo && origin <= hi;
    double ta = (lo - origin) / d, tb = (hi - origin) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    return t0 <= t1;
  };
  return slab(x, dx, v.x0, v.x1) && slab(0.0, dy, v.y0, v.y1);
}

/// `p` with only the markers a single panel `v` shows (the key lists nothing that is not drawn):
/// open-loop poles and zeros, breakaway points, j omega crossings and closed-loop poles inside
/// `v`, the asymptotes when a ray meets it. Branches, rays and arcs stay.
RootLocusPlot ShownIn(const RootLocusPlot& p, const View& v) {
  RootLocusPlot q = p;
  const auto keep = [&v](std::vector<C>* zs) {
    zs->erase(std::remove_if(zs->begin(), zs->end(), [&v](C z) { return !v.Contains(z); }),
              zs->end());
  };
  keep(&q.open_loop_poles);
  keep(&q.open_loop_zeros);
  q.breakaway_points.erase(std::remove_if(q.breakaway_points.begin(), q.breakaway_points.end(),
                                          [&v](const auto& b) { return !v.Contains(b.s); }),
                           q.breakaway_points.end());
  q.axis_crossings.erase(std::remove_if(q.axis_crossings.begin(), q.axis_crossings.end(),
                                        [&v](const auto& c) {
                                          return !v.Contains(C(0.0, c.omega_rad_s)) &&
                                                 !v.Contains(C(0.0, -c.omega_rad_s));
                                        }),
                         q.axis_crossings.end());
  for (auto& set : q.closed_loop_poles) keep(&set.poles);
  q.closed_loop_poles.erase(std::remove_if(q.closed_loop_poles.begin(), q.closed_loop_poles.end(),
                                           [](const auto& set) { return set.poles.empty(); }),
                            q.closed_loop_poles.end());
  if (q.asymptotes) {
    const auto& a = *q.asymptotes;
    const bool seen = std::any_of(a.angles_deg.begin(), a.angles_deg.end(),
                                  [&](double deg) { return RayMeets(a.centroid_1_s, deg, v); });
    if (!seen) q.asymptotes.reset();
  }
  return q;
}

}  // namespace

bool FitEqualScale(double aspect, double max_stretch, View* v) {
  const double xs = v->x1 - v->x0, ys = v->y1 - v->y0;
  if (!(xs > 0.0 && ys > 0.0 && aspect > 0.0)) return false;
  const double stretch = xs / ys < aspect ? aspect * ys / xs : xs / (aspect * ys);
  if (stretch > max_stretch) return false;
  FitAspect(aspect, &v->x0, &v->x1, &v->y0, &v->y1);
  return true;
}

std::string GainText(const std::string& name, double k) {
  const double a = std::abs(k);
  if (!(a > 0.0) || !std::isfinite(a) || (a >= 1e-3 && a < 1e4)) return name + " = " + Short(k, 4);
  // m x 10^e with m in [1, 10) to 4 significant digits, trailing zeros dropped; "10^e" for m = 1.
  int e = static_cast<int>(std::floor(std::log10(a)));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", a / std::pow(10.0, e));
  std::string m = buf;
  if (m == "10.000") {  // rounded up to the next decade
    m = "1.000";
    ++e;
  }
  while (m.back() == '0') m.pop_back();
  if (m.back() == '.') m.pop_back();
  const std::string power = "10^{" + Short(e, 3) + "}";
  return name + " = " + (k < 0.0 ? "−" : "") + (m == "1" ? power : m + "·" + power);
}

RootLocusKey RootLocusKeyTitles(const RootLocusPlot& p) {
  RootLocusKey key;
  auto entry = [&key](bool present, const std::string& t) {
    if (present) key.titles.push_back(t);
  };
  const bool compared = !p.comparison_branches.empty();
  entry(compared, p.branches_label);
  entry(compared, p.comparison_label);
  entry(!p.damping_ratios.empty(), "Constant damping ζ");
  entry(!p.natural_frequencies_rad_s.empty(), "Constant ω_n (rad/s)");
  entry(p.asymptotes && !p.asymptotes->angles_deg.empty(),
        p.asymptotes ? "Asymptotes, σ_a = " + Short(p.asymptotes->centroid_1_s) : "");
  entry(!p.open_loop_zeros.empty(), "Open-loop zeros");
  entry(!p.open_loop_poles.empty(), "Open-loop poles");
  entry(!p.breakaway_points.empty(), "Breakaway points");
  entry(!p.axis_crossings.empty(), "jω-axis crossings");
  key.first_closed_loop = key.titles.size();
  for (const auto& set : p.closed_loop_poles) {
    key.titles.push_back("Closed-loop poles, " + GainText(p.gain_name, set.gain));
  }
  entry(p.gain_ticks, "Gain " + p.gain_name + " = 10^n");
  return key;
}

bool RootLocusWantsOverview(const RootLocusPlot& p, const Canvas& canvas) {
  if (!p.overview || !Automatic(p)) return false;
  const Layout single = MakeLayout(canvas, !p.title.empty(), RootLocusKeyTitles(p).titles);
  return !Outside(p, DefaultView(p, single.Aspect(canvas))).empty();
}

RootLocusPanels PlanRootLocusPanels(const RootLocusPlot& p, const Canvas& canvas) {
  RootLocusPanels out;
  const std::vector<std::string> titles = RootLocusKeyTitles(p).titles;
  out.main = MakeLayout(canvas, !p.title.empty(), titles);
  out.automatic = Automatic(p);
  out.overview = canvas.root_locus_overview && out.automatic;
  if (out.overview) {
    // The overview column on the right: its plotting area 0.24 of the width, square when the
    // height allows, under a one-line panel title; 60 px left of it for its tick labels.
    const double w = canvas.width_px, h = canvas.height_px;
    Layout& o = out.overview_area;
    o.right = out.main.right;
    o.left = o.right - 0.24;
    out.main.right = o.left - 60.0 / w;
    // The key is centred under both panels but gnuplot fits its columns to the main panel's
    // width: refit it there (more rows, a higher bottom edge).
    RefitKey(canvas, titles, &out.main);
    o.top = out.main.top - 24.0 / h;
    const double side_px = std::min((o.right - o.left) * w, (o.top - out.main.bottom) * h);
    o.bottom = o.top - side_px / h;
    o.key_columns = 0;
  }
  const auto main_view = [&] {
    if (out.automatic) {
      out.main_view = DefaultView(p, out.main.Aspect(canvas), &out.main_equal_scale);
    } else {
      // The given view, widened about its centre to the plotting area's aspect ratio when that
      // takes at most kMaxEqualScaleStretch (equal scales); else exactly as given.
      out.main_view = GivenView(p);
      out.main_equal_scale =
          FitEqualScale(out.main.Aspect(canvas), kMaxEqualScaleStretch, &out.main_view);
    }
  };
  main_view();
  if (!out.overview) {
    // One panel: the key lists only what it shows (with fewer entries the key may take fewer
    // rows: the plotting area and so the view are fitted again).
    RootLocusPlot shown = ShownIn(p, out.main_view);
    const std::vector<std::string> shown_titles = RootLocusKeyTitles(shown).titles;
    if (shown_titles != titles) {
      out.main = MakeLayout(canvas, !p.title.empty(), shown_titles);
      main_view();
      shown = ShownIn(p, out.main_view);
    }
    out.shown = std::move(shown);
    return out;
  }
  out.outside = Outside(p, out.main_view);
  View v = out.main_view;
  for (const auto& [z, what] : FullViewPoints(p)) {
    if (!Finite(z)) continue;
    v.x0 = std::min(v.x0, z.real());
    v.x1 = std::max(v.x1, z.real());
    v.y1 = std::max({v.y1, z.imag(), -z.imag()});
  }
  v.y1 = std::max(v.y1, -v.y0);
  v.y0 = -v.y1;
  out.overview_view = Frame(v, 0.1, out.overview_area.Aspect(canvas), &out.overview_equal_scale);
  return out;
}

}  // namespace detail

RootLocusViews PlanRootLocusViews(const RootLocusPlot& plot, ImageFormat format,
                                  const RenderOptions& options) {
  std::string why;
  if (!plot.IsValid(&why)) throw InputError({.input = "figure"}, "figure: " + why);
  const detail::Canvas canvas =
      detail::CanvasFor(plot, format == ImageFormat::kPng ? "png" : "svg", options);
  const detail::RootLocusPanels panels = detail::PlanRootLocusPanels(plot, canvas);
  const auto view = [](const detail::View& v) {
    return RootLocusView{AxisRange{v.x0, v.x1}, AxisRange{v.y0, v.y1}};
  };
  RootLocusViews out;
  out.main = view(panels.main_view);
  out.main_automatic = panels.automatic;
  out.main_equal_scale = panels.main_equal_scale;
  out.overview_equal_scale = panels.overview_equal_scale;
  out.scale_ratio = panels.main_equal_scale
                        ? 1.0
                        : panels.main.Aspect(canvas) * (panels.main_view.y1 - panels.main_view.y0) /
                              (panels.main_view.x1 - panels.main_view.x0);
  if (panels.overview) out.overview = view(panels.overview_view);
  out.outside = panels.outside;
  out.width_px = static_cast<int>(std::lround(canvas.width_px));
  out.height_px = static_cast<int>(std::lround(canvas.height_px));
  return out;
}

}  // namespace locus::plots
