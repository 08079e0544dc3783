// The Nyquist figure: the whole curve, and an inset around -1 when the curve is large.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "script.hpp"

namespace locus::plots::detail {
namespace {

constexpr double kPi = std::numbers::pi;

/// The curve gets an inset around -1 when its extent is more than this many times the
/// critical region's.
constexpr double kInsetRatio = 4.0;

/// |L| where the curve crosses the real axis (sign change of Im between samples, linear
/// interpolation), as points.
std::vector<std::complex<double>> RealAxisCrossings(const std::vector<std::complex<double>>& l) {
  std::vector<std::complex<double>> out;
  for (std::size_t i = 1; i < l.size(); ++i) {
    const auto a = l[i - 1];
    const auto b = l[i];
    if (!std::isfinite(std::abs(a)) || !std::isfinite(std::abs(b))) continue;
    if (a.imag() == 0.0) out.push_back(a);
    if ((a.imag() < 0.0 && b.imag() > 0.0) || (a.imag() > 0.0 && b.imag() < 0.0)) {
      const double t = a.imag() / (a.imag() - b.imag());
      out.push_back({a.real() + t * (b.real() - a.real()), 0.0});
    }
  }
  return out;
}

/// A view of the complex plane.
struct NyquistView {
  double x0, x1, y0, y1;
};

/// Arrow heads along the visible part of a curve (points inside the view), at 1/4, 1/2 and
/// 3/4 of its visible arc length, pointing along increasing index (or decreasing if reverse).
void DirectionArrows(Script& s, const std::vector<double>& x, const std::vector<double>& y,
                     const std::vector<bool>& resolved, const NyquistView& v, bool reverse,
                     const std::string& colour) {
  auto inside = [&](std::size_t i) {
    return std::isfinite(x[i]) && std::isfinite(y[i]) && x[i] >= v.x0 && x[i] <= v.x1 &&
           y[i] >= v.y0 && y[i] <= v.y1 && (i == 0 || resolved[i]);
  };
  const double sx = v.x1 - v.x0, sy = v.y1 - v.y0;
  std::vector<double> length(x.size(), 0.0);
  double total = 0.0;
  for (std::size_t i = 1; i < x.size(); ++i) {
    if (inside(i - 1) && inside(i))
      total += std::hypot((x[i] - x[i - 1]) / sx, (y[i] - y[i - 1]) / sy);
    length[i] = total;
  }
  if (!(total > 0.0)) return;
  for (const double f : {0.25, 0.5, 0.75}) {
    const double target = f * total;
    for (std::size_t i = 1; i < x.size(); ++i) {
      if (length[i] < target || !inside(i - 1) || !inside(i)) continue;
      double dx = x[i] - x[i - 1], dy = y[i] - y[i - 1];
      if (reverse) {
        dx = -dx;
        dy = -dy;
      }
      const double n = std::hypot(dx / sx, dy / sy);
      if (!(n > 0.0)) break;
      const double ex = 1e-3 * dx / n, ey = 1e-3 * dy / n;  // a tiny shaft: only the head shows
      const double cx = 0.5 * (x[i] + x[i - 1]), cy = 0.5 * (y[i] + y[i - 1]);
      s << "set arrow from " + At(cx - ex, cy - ey) + " to " + At(cx, cy) +
               " head filled size screen 0.017, 28 fixed lw 1 lc rgb " + colour + " front";
      break;
    }
  }
}

/// The curve's points and their mirror image (when drawn). resolved[i]: the segment from point
/// i - 1 to i turns by at most 45 deg about the origin, and by no more than 22.5 deg more or
/// less than the segments next to it, so the samples determine the path between them. A curve
/// that winds faster than it is sampled (a long delay: the phase turns by omega T between
/// samples, an aliased, random-looking angle) is not joined there; its samples are drawn as
/// dots. (Joined, such samples are thousands of chords across the disc, which cairo takes
/// minutes to stroke; by chance an aliased segment passes both tests once in about 250.)
struct Curve {
  std::vector<double> re, im, mirror_im;
  std::vector<bool> resolved;
  bool any_unresolved = false;
};

constexpr double kMaxTurnRad = kPi / 4.0;
constexpr double kMaxTurnChangeRad = kPi / 8.0;

/// resolved[i] as described at Curve, for the points z.
std::vector<bool> Resolved(const std::vector<std::complex<double>>& z) {
  const std::size_t n = z.size();
  std::vector<double> turn(n, std::nan(""));
  for (std::size_t i = 1; i < n; ++i) turn[i] = std::arg(z[i] / z[i - 1]);
  std::vector<bool> out(n, true);
  for (std::size_t i = 1; i < n; ++i) {
    bool ok = std::abs(turn[i]) <= kMaxTurnRad;
    if (ok && i >= 2) ok = std::abs(turn[i] - turn[i - 1]) <= kMaxTurnChangeRad;
    if (ok && i + 1 < n) ok = std::abs(turn[i + 1] - turn[i]) <= kMaxTurnChangeRad;
    out[i] = ok;
  }
  return out;
}

/// The box of the finite points of `c` (mirror included when `mirror`), grown to hold `box`.
NyquistView Extent(const Curve& c, bool mirror, NyquistView box) {
  for (std::size_t i = 0; i < c.re.size(); ++i) {
    if (!std::isfinite(c.re[i]) || !std::isfinite(c.im[i])) continue;
    box.x0 = std::min(box.x0, c.re[i]);
    box.x1 = std::max(box.x1, c.re[i]);
    box.y0 = std::min({box.y0, c.im[i], mirror ? c.mirror_im[i] : c.im[i]});
    box.y1 = std::max({box.y1, c.im[i], mirror ? c.mirror_im[i] : c.im[i]});
  }
  return box;
}

void Pad(double fraction, NyquistView* v) {
  const double pad = fraction * std::max(v->x1 - v->x0, v->y1 - v->y0);
  v->x0 -= pad, v->x1 += pad, v->y0 -= pad, v->y1 += pad;
}

/// The plot command of the curves (unit circle, mirror, curve, critical point), with or without
/// key entries.
std::string CurvePlot(const NyquistPlot& p, const Curve& c, const std::string& nyq,
                      const std::string& line, const std::string& circle,
                      const std::string& critical, bool titled) {
  const auto title = [titled](const std::string& t) {
    return titled ? " title " + Quote(t) : std::string(" notitle");
  };
  std::string plot = "plot ";
  if (p.unit_circle) plot += circle + " using 1:2 with lines ls 103" + title("|L| = 1") + ", ";
  if (p.mirror) plot += line + " using 1:(-$2) with lines ls 111" + title("L(jω), ω < 0") + ", ";
  plot += line + " using 1:2 with lines lt 1" + title("L(jω), ω > 0") + ", ";
  if (c.any_unresolved) {
    plot += nyq + " using 2:3 with dots lt 1" + title("L(jω), ω > 0, samples not joined") + ", ";
  }
  plot += critical + " using 1:2 with points ls 109" + title("Critical point −1");
  return plot;
}

}  // namespace

Script BuildNyquist(const NyquistPlot& p, const Canvas& canvas) {
  Script s;
  s.kind = "nyquist";
  std::vector<std::vector<double>> rows, line_rows;
  Curve curve;
  const auto nan = std::nan("");
  curve.resolved = Resolved(p.response);
  for (std::size_t i = 0; i < p.response.size(); ++i) {
    const std::complex<double> z = p.response[i];
    rows.push_back({p.omega_rad_s[i], z.real(), z.imag()});
    curve.re.push_back(z.real());
    curve.im.push_back(z.imag());
    curve.mirror_im.push_back(-z.imag());
    const bool resolved = curve.resolved[i];
    curve.any_unresolved = curve.any_unresolved || !resolved;
    if (!resolved) line_rows.push_back({nan, nan});  // a gap: gnuplot does not join across it
    line_rows.push_back({z.real(), z.imag()});
  }
  const std::string nyq = s.AddData("nyquist", std::move(rows));
  const std::string line = s.AddData("nyquist_line", std::move(line_rows));

  const std::string t_circle = "|L| = 1", t_mirror = "L(jω), ω < 0", t_curve = "L(jω), ω > 0",
                    t_critical = "Critical point −1";
  std::vector<std::string> titles;
  if (p.unit_circle) titles.push_back(t_circle);
  if (p.mirror) titles.push_back(t_mirror);
  titles.push_back(t_curve);
  if (curve.any_unresolved) titles.push_back("L(jω), ω > 0, samples not joined");
  titles.push_back(t_critical);
  const Layout layout = MakeLayout(canvas, !p.title.empty(), titles);
  const double aspect = layout.Aspect(canvas);

  // The critical region: -1, the unit circle, the real-axis crossings.
  NyquistView region{-1.0, 1.0, -1.0, 1.0};
  for (const auto& c : RealAxisCrossings(p.response)) {
    region.x0 = std::min(region.x0, c.real());
    region.x1 = std::max(region.x1, c.real());
  }
  const NyquistView whole = Extent(curve, p.mirror, region);
  const double region_size = std::max(region.x1 - region.x0, region.y1 - region.y0);
  const bool large = std::max(whole.x1 - whole.x0, whole.y1 - whole.y0) > kInsetRatio * region_size;
  // The main view: the whole curve (and the critical region), 12 % around, at equal scales.
  NyquistView v = whole;
  Pad(0.12, &v);
  FitAspect(aspect, &v.x0, &v.x1, &v.y0, &v.y1);
  if (p.real_range || p.imag_range) {
    // Given limits; an axis not given is centred as the default view and fitted to the other.
    const NyquistView fitted = v;
    if (p.real_range) v.x0 = p.real_range->min, v.x1 = p.real_range->max;
    if (p.imag_range) v.y0 = p.imag_range->min, v.y1 = p.imag_range->max;
    if (!p.imag_range) {
      const double mid = 0.5 * (fitted.y0 + fitted.y1), half = 0.5 * (v.x1 - v.x0) / aspect;
      v.y0 = mid - half, v.y1 = mid + half;
    }
    if (!p.real_range) {
      const double mid = 0.5 * (fitted.x0 + fitted.x1), half = 0.5 * (v.y1 - v.y0) * aspect;
      v.x0 = mid - half, v.x1 = mid + half;
    }
  }
  const bool inset = large && !p.real_range && !p.imag_range;

  // The inset: the critical region, 40 % of the plotting area's width and height, on a white
  // ground that holds its tick labels, in the corner the curve leaves most free. The equal-scale
  // fit leaves slack on one axis; the slack may go to either side, so the main view and the
  // corner are chosen together: the inset must hide neither -1 nor the dashed box that shows
  // its region, and as few curve samples as possible (the mirror curve included).
  const double area_w = (layout.right - layout.left) * canvas.width_px;
  const double area_h = (layout.top - layout.bottom) * canvas.height_px;
  const double w = 0.4 * area_w, h = 0.4 * area_h;
  const double gap = 10.0, tick_left = 44.0, tick_below = 22.0, edge = 6.0;
  struct Corner {
    double x0, y0;  ///< the inset's axes box, lower left, in px of the plotting area
  };
  const std::array<Corner, 4> corners = {
      Corner{area_w - gap - edge - w, area_h - gap - edge - h},  // top right
      Corner{gap + tick_left, area_h - gap - edge - h},          // top left
      Corner{area_w - gap - edge - w, gap + tick_below},         // bottom right
      Corner{gap + tick_left, gap + tick_below}};                // bottom left
  NyquistView iv = region;
  Pad(0.15, &iv);
  FitAspect(w / h, &iv.x0, &iv.x1, &iv.y0, &iv.y1);
  std::size_t best = 0;
  if (inset) {
    NyquistView needed = whole;
    Pad(0.12, &needed);
    const double slack_x = std::max(0.0, (v.x1 - v.x0) - (needed.x1 - needed.x0));
    const double slack_y = std::max(0.0, (v.y1 - v.y0) - (needed.y1 - needed.y0));
    const NyquistView centred = v;
    NyquistView best_view = v;
    double best_score = HUGE_VAL;
    // The centred view first: it wins ties.
    for (const double t : {0.5, 0.0, 1.0}) {
      NyquistView c = centred;
      const double dx = (t - 0.5) * slack_x, dy = (t - 0.5) * slack_y;
      c.x0 += dx, c.x1 += dx, c.y0 += dy, c.y1 += dy;
      const auto px = [&](double x) { return (x - c.x0) / (c.x1 - c.x0) * area_w; };
      const auto py = [&](double y) { return (y - c.y0) / (c.y1 - c.y0) * area_h; };
      for (std::size_t k = 0; k < corners.size(); ++k) {
        const double bx0 = corners[k].x0 - tick_left, bx1 = corners[k].x0 + w + edge;
        const double by0 = corners[k].y0 - tick_below, by1 = corners[k].y0 + h + edge;
        const auto covered = [&](double x, double y) {
          const double a = px(x), b = py(y);
          return a >= bx0 && a <= bx1 && b >= by0 && b <= by1;
        };
        const bool hides_box =
            px(iv.x0) <= bx1 && px(iv.x1) >= bx0 && py(iv.y0) <= by1 && py(iv.y1) >= by0;
        double score = (covered(-1.0, 0.0) ? 1e9 : 0.0) + (hides_box ? 1e8 : 0.0);
        for (std::size_t i = 0; i < curve.re.size(); ++i) {
          if (!std::isfinite(curve.re[i]) || !std::isfinite(curve.im[i])) continue;
          score += covered(curve.re[i], curve.im[i]) ? 1.0 : 0.0;
          if (p.mirror) score += covered(curve.re[i], curve.mirror_im[i]) ? 1.0 : 0.0;
        }
        if (score < best_score) best_score = score, best = k, best_view = c;
      }
    }
    v = best_view;
  }

  std::vector<std::vector<double>> circle_rows;
  if (p.unit_circle) {
    for (int k = 0; k <= 360; ++k) {
      circle_rows.push_back({std::cos(k * kPi / 180.0), std::sin(k * kPi / 180.0)});
    }
  }
  const std::string circle = p.unit_circle ? s.AddData("unit_circle", std::move(circle_rows)) : "";
  const std::string critical = s.AddData("critical", {{-1.0, 0.0}});

  if (inset) s << "set multiplot";
  if (!p.title.empty()) s << "set title " + QuoteLiteral(p.title);
  s << "set size ratio -1";
  s << "set xlabel \"Real part of L(jω)\""
    << "set ylabel \"Imaginary part of L(jω)\"";
  s << RangeCommand("x", v.x0, v.x1) << RangeCommand("y", v.y0, v.y1);
  s << "set xzeroaxis lt 1 lw 1 lc rgb locus_color_reference";
  s << "set yzeroaxis lt 1 lw 1 lc rgb locus_color_reference";
  ApplyLayout(s, layout);
  DirectionArrows(s, curve.re, curve.im, curve.resolved, v, false, "'#0072B2'");
  if (p.mirror) {
    DirectionArrows(s, curve.re, curve.mirror_im, curve.resolved, v, true, "locus_color_reference");
  }
  if (!inset) {
    s << CurvePlot(p, curve, nyq, line, circle, critical, true);
    return s;
  }

  const Corner& c = corners[best];
  const auto sx = [&](double x_px) { return layout.left + x_px / canvas.width_px; };
  const auto sy = [&](double y_px) { return layout.bottom + y_px / canvas.height_px; };
  // Where the inset's region lies in the main view (a dashed box), then the curves.
  s << "set object 1 rect from " + At(iv.x0, iv.y0) + " to " + At(iv.x1, iv.y1) +
           " fs empty border lc rgb locus_color_reference dt (4, 3) lw 1 front";
  s << CurvePlot(p, curve, nyq, line, circle, critical, true);
  s << "unset object 1"
    << "unset arrow"
    << "unset title"
    << "unset key"
    << "unset xlabel"
    << "unset ylabel";
  s << "set object 2 rect from screen " + Num(sx(c.x0 - tick_left)) + ", screen " +
           Num(sy(c.y0 - tick_below)) + " to screen " + Num(sx(c.x0 + w + edge)) + ", screen " +
           Num(sy(c.y0 + h + edge)) +
           " behind fc rgb 'white' fs solid 1.0 border lc rgb locus_color_reference lw 1";
  s << "set lmargin at screen " + Num(sx(c.x0)) << "set rmargin at screen " + Num(sx(c.x0 + w));
  s << "set bmargin at screen " + Num(sy(c.y0)) << "set tmargin at screen " + Num(sy(c.y0 + h));
  s << RangeCommand("x", iv.x0, iv.x1) << RangeCommand("y", iv.y0, iv.y1);
  s << "set tics font locus_font_small"
    << "set xtics autofreq"
    << "set ytics autofreq";
  DirectionArrows(s, curve.re, curve.im, curve.resolved, iv, false, "'#0072B2'");
  s << CurvePlot(p, curve, nyq, line, circle, critical, false);
  s << "unset object 2"
    << "unset multiplot";
  return s;
}

}  // namespace locus::plots::detail
