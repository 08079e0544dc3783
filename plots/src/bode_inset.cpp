// The detail inset of a Bode phase panel (bode_inset.hpp).
#include "bode_inset.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace locus::plots::detail {
namespace {

/// The inset's margins around its axes box, pixels: room for its tick labels (small font) on
/// the left and below, a thin edge elsewhere, and the gap to the panel's own axes.
constexpr double kGap = 10.0, kTickLeft = 50.0, kTickBelow = 22.0, kEdge = 6.0;
/// The inset's axes box as a fraction of the panel's plotting area.
constexpr double kInsetFraction = 0.4;
/// The band shown around the arrow, as a fraction of |PM| above and below it, and how much wider
/// than the curve's passage through that band the frequency range is.
constexpr double kBandPad = 0.6, kWidthFactor = 1.5;

}  // namespace

std::optional<PhaseInset> ChoosePhaseInset(const BodePlot& p, const BodeGainCrossover& gc,
                                           const Layout& area, const Canvas& canvas, double w0,
                                           double w1, double f0, double f1) {
  if (p.phase_range_deg || p.omega_rad_s.size() < 2) return std::nullopt;
  const double w = gc.omega_rad_s;
  if (!(w >= w0 && w <= w1) || !(f1 > f0)) return std::nullopt;
  const double pm = gc.phase_margin_deg;
  const double area_w = (area.right - area.left) * canvas.width_px;
  const double area_h = (area.top - area.bottom) * canvas.height_px;
  const double arrow_px = std::abs(pm) / (f1 - f0) * area_h;
  // No arrow is drawn for a zero margin (bode.cpp), and a long one needs no detail.
  if (!(std::abs(pm) > 1e-9 * (f1 - f0)) || arrow_px >= kPmInsetMinArrowPx) return std::nullopt;

  PhaseInset in;
  const double y0 = gc.reference_phase_deg, y1 = y0 + pm;
  in.y_lo = std::min(y0, y1) - kBandPad * std::abs(pm);
  in.y_hi = std::max(y0, y1) + kBandPad * std::abs(pm);
  // The curve's slope at the crossover (deg per rad/s, from the samples on either side).
  const auto& om = p.omega_rad_s;
  const auto& ph = p.phase_deg;
  std::size_t i = static_cast<std::size_t>(std::lower_bound(om.begin(), om.end(), w) - om.begin());
  i = std::clamp<std::size_t>(i, 1, om.size() - 1);
  const double slope = (ph[i] - ph[i - 1]) / (om[i] - om[i - 1]);
  double half = 0.25 * w;
  if (std::isfinite(slope) && slope != 0.0) {
    half = 0.5 * kWidthFactor * (in.y_hi - in.y_lo) / std::abs(slope);
  }
  half = std::clamp(half, 1e-6 * w, 0.5 * w);
  in.w_lo = w - half;
  in.w_hi = w + half;

  in.w_px = kInsetFraction * area_w;
  in.h_px = kInsetFraction * area_h;
  struct Corner {
    double x0, y0;
  };
  const std::array<Corner, 4> corners = {
      Corner{kGap + kTickLeft, kGap + kTickBelow},                               // bottom left
      Corner{area_w - kGap - kEdge - in.w_px, area_h - kGap - kEdge - in.h_px},  // top right
      Corner{area_w - kGap - kEdge - in.w_px, kGap + kTickBelow},                // bottom right
      Corner{kGap + kTickLeft, area_h - kGap - kEdge - in.h_px}};                // top left
  const double lw0 = std::log10(w0), lw1 = std::log10(w1);
  const auto px = [&](double x) { return (std::log10(x) - lw0) / (lw1 - lw0) * area_w; };
  const auto py = [&](double y) { return (y - f0) / (f1 - f0) * area_h; };
  double best_score = HUGE_VAL;
  for (const Corner& c : corners) {
    const double bx0 = c.x0 - kTickLeft, bx1 = c.x0 + in.w_px + kEdge;
    const double by0 = c.y0 - kTickBelow, by1 = c.y0 + in.h_px + kEdge;
    const auto covered = [&](double x, double y) {
      if (!std::isfinite(x) || !std::isfinite(y) || !(x > 0.0)) return false;
      const double a = px(x), b = py(y);
      return a >= bx0 && a <= bx1 && b >= by0 && b <= by1;
    };
    // The arrow and the place the inset magnifies must stay in view.
    const bool hides_arrow = px(w) >= bx0 - 8.0 && px(w) <= bx1 + 8.0 &&
                             std::max(py(y0), py(y1)) >= by0 - 8.0 &&
                             std::min(py(y0), py(y1)) <= by1 + 8.0;
    double score = hides_arrow ? 1e9 : 0.0;
    for (std::size_t k = 0; k < om.size(); ++k) score += covered(om[k], ph[k]) ? 1.0 : 0.0;
    for (const BodeCurve& e : p.extra_curves) {
      for (std::size_t k = 0; k < e.omega_rad_s.size(); ++k) {
        score += covered(e.omega_rad_s[k], e.phase_deg[k]) ? 1.0 : 0.0;
      }
    }
    for (const BodeGainCrossover& g : p.gain_crossovers) {
      score += covered(g.omega_rad_s, g.reference_phase_deg + g.phase_margin_deg) ? 100.0 : 0.0;
    }
    for (const BodePhaseCrossover& c2 : p.phase_crossovers) {
      score += covered(c2.omega_rad_s, c2.phase_deg) ? 100.0 : 0.0;
    }
    if (score < best_score) {
      best_score = score;
      in.x0_px = c.x0;
      in.y0_px = c.y0;
      in.ground_x0_px = bx0;
      in.ground_x1_px = bx1;
      in.ground_y0_px = by0;
      in.ground_y1_px = by1;
    }
  }
  return in;
}

std::vector<std::vector<double>> DetailRows(const BodePlot& p, const PhaseInset& in,
                                            const BodeGainCrossover& gc) {
  const auto& om = p.omega_rad_s;
  const auto& ph = p.phase_deg;
  std::vector<std::vector<double>> rows;
  std::size_t first = 0, last = om.size() - 1;
  while (first + 1 < om.size() && om[first + 1] < in.w_lo) ++first;
  while (last > 0 && om[last - 1] > in.w_hi) --last;
  bool inserted = false;
  const double w = gc.omega_rad_s, y = gc.reference_phase_deg + gc.phase_margin_deg;
  for (std::size_t k = first; k <= last; ++k) {
    if (!inserted && om[k] >= w) {
      if (om[k] != w) rows.push_back({w, y});
      inserted = true;
    }
    rows.push_back({om[k], ph[k]});
  }
  if (!inserted) rows.push_back({w, y});
  return rows;
}

void EmitPhaseInset(Script& s, const PhaseInset& in, const BodeGainCrossover& gc,
                    const Layout& area, const Canvas& canvas, const std::string& curve,
                    const std::string& point) {
  const auto sx = [&](double x_px) { return Num(area.left + x_px / canvas.width_px); };
  const auto sy = [&](double y_px) { return Num(area.bottom + y_px / canvas.height_px); };
  const double w = gc.omega_rad_s;
  const double y0 = gc.reference_phase_deg, y1 = y0 + gc.phase_margin_deg;
  s << "unset arrow"
    << "unset label"
    << "unset object 1"
    << "unset xlabel"
    << "unset ylabel"
    << "unset logscale x";
  s << "set object 2 rect from screen " + sx(in.ground_x0_px) + ", screen " + sy(in.ground_y0_px) +
           " to screen " + sx(in.ground_x1_px) + ", screen " + sy(in.ground_y1_px) +
           " behind fc rgb 'white' fs solid 1.0 border lc rgb locus_color_reference lw 1";
  s << "set lmargin at screen " + sx(in.x0_px) << "set rmargin at screen " + sx(in.x0_px + in.w_px);
  s << "set bmargin at screen " + sy(in.y0_px) << "set tmargin at screen " + sy(in.y0_px + in.h_px);
  s << RangeCommand("x", in.w_lo, in.w_hi) << RangeCommand("y", in.y_lo, in.y_hi);
  s << "set tics font locus_font_small"
    << "set format x \"%g\""
    << "set format y \"%g\""
    << "set xtics autofreq"
    << "set ytics autofreq"
    << "unset mxtics"
    << "unset mytics";
  s << "set arrow from graph 0, first " + Num(y0) + " to graph 1, first " + Num(y0) + " as 3";
  s << "set arrow from first " + Num(w) + ", graph 0 to first " + Num(w) +
           ", graph 1 nohead ls 103 back";
  s << "set arrow from " + At(w, y0) + " to " + At(w, y1) + " as 1 front";
  s << "plot " + curve + " using 1:2 with lines lt 1 notitle, " + point +
           " using 1:2 with points pt 7 ps 0.9 lc rgb locus_color_margin notitle";
  s << "unset object 2";
}

}  // namespace locus::plots::detail
