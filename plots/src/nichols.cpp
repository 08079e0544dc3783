// The Nichols figure: magnitude (dB) against unwrapped phase (deg), with the critical points and
// the closed-loop M contours where the curve is.
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "script.hpp"

namespace locus::plots::detail {
namespace {

constexpr double kPi = std::numbers::pi;

/// At most this many periods of 360 deg (each around a critical point -180 + 360 k) get M
/// contours and a critical-point marker; a curve that comes near more of them (a long delay
/// winds the phase through thousands of turns) gets neither, and a note says so: each period
/// would be a few pixels wide.
constexpr std::size_t kMaxPeriods = 16;

/// |L| on the closed-loop contour |L / (1 + L)| = M at phi' = phase - (-180 + 360 k) deg:
/// with cos phi = -cos phi', r^2 (1 - M^2) + 2 M^2 r cos phi' - M^2 = 0. M < 1: the positive
/// root; M = 1: r = 1 / (2 cos phi') for |phi'| < 90; M > 1: the larger (root 0) or smaller
/// (root 1) of the two positive roots, real for cos^2 phi' >= 1 - 1/M^2, cos phi' > 0.
/// NaN where there is none.
double ContourRadius(double m, double a_deg, int root) {
  const double ca = std::cos(a_deg * kPi / 180.0);
  const double m2 = m * m;
  if (m == 1.0) return ca > 0.0 ? 1.0 / (2.0 * ca) : std::nan("");
  if (m < 1.0) return (-m2 * ca + m * std::sqrt(m2 * ca * ca + 1.0 - m2)) / (1.0 - m2);
  const double disc = m2 * ca * ca - (m2 - 1.0);
  if (ca <= 0.0 || disc < -1e-12) return std::nan("");
  const double sq = m * std::sqrt(std::max(disc, 0.0));
  return (m2 * ca + (root == 0 ? sq : -sq)) / (m2 - 1.0);
}

/// The magnitudes (dB) the contour M spans: r from M / (1 + M) (phi' = 0) to M / (1 - M)
/// (phi' = 180 deg, M < 1) or M / (M - 1) (the far end of the oval, M > 1); M = 1 is unbounded.
void ContourExtentDb(double m, double* lo_db, double* hi_db) {
  *lo_db = 20.0 * std::log10(m / (1.0 + m));
  *hi_db = m == 1.0 ? HUGE_VAL : 20.0 * std::log10(m / std::abs(1.0 - m));
}

/// The part of the curve in one period [c - 180, c + 180) around the critical point c: its
/// bounding box, widened by the pads.
struct Period {
  double c = 0.0;
  double phase_lo = HUGE_VAL, phase_hi = -HUGE_VAL, db_lo = HUGE_VAL, db_hi = -HUGE_VAL;
  bool Holds(double phase, double db) const {
    return phase >= phase_lo && phase <= phase_hi && db >= db_lo && db <= db_hi;
  }
};

/// One contour's points (phase, dB) around the critical point c, in drawing order, NaN where the
/// contour does not exist.
std::vector<std::pair<double, double>> ContourPoints(double m, double c) {
  std::vector<std::pair<double, double>> out;
  const int n = 720;
  auto emit = [&](double a, int root) {
    const double r = ContourRadius(m, a, root);
    out.emplace_back(c + a, r > 0.0 ? 20.0 * std::log10(r) : std::nan(""));
  };
  if (m <= 1.0) {  // one curve over the period (M = 1: over |phi'| < 90 deg)
    const double a_max = m < 1.0 ? 180.0 : 89.5;
    for (int k = 0; k <= n; ++k) emit(-a_max + 2.0 * a_max * k / n, 0);
  } else {
    // An oval over |phi'| <= a_max, cos a_max = sqrt(1 - 1/M^2): its upper root left to right,
    // then the lower root back, sampled as a_max sin(t) (dense at the vertical ends).
    const double a_max = std::acos(std::sqrt(1.0 - 1.0 / (m * m))) * 180.0 / kPi;
    for (int root = 0; root < 2; ++root) {
      for (int k = 0; k <= n / 2; ++k) {
        const double t = -kPi / 2.0 + kPi * k / (n / 2);
        emit((root == 0 ? 1.0 : -1.0) * a_max * std::sin(t), root);
      }
    }
  }
  return out;
}

}  // namespace

Script BuildNichols(const NicholsPlot& p, const Canvas& canvas) {
  Script s;
  s.kind = "nichols";
  std::vector<std::vector<double>> rows;
  for (std::size_t i = 0; i < p.phase_deg.size(); ++i) {
    rows.push_back({p.omega_rad_s[i], p.phase_deg[i], p.magnitude_db[i]});
  }
  const std::string nic = s.AddData("nichols", std::move(rows));

  // Magnitude: the data's whole range, with 0 dB, out to the ticks; phase: the data's, with
  // -180 deg and at least -225..-135, out to the ticks.
  double m0 = 0.0, m1 = 0.0;
  if (p.magnitude_range_db) {
    m0 = p.magnitude_range_db->min;
    m1 = p.magnitude_range_db->max;
  } else {
    std::vector<double> seen = p.magnitude_db;
    seen.push_back(0.0);
    FiniteExtent(seen, &m0, &m1);
    const double step = std::max(NiceStep(m1 - m0, 10), 5.0);
    const double pad = 0.02 * (m1 - m0);
    m0 = step * std::floor((m0 - pad) / step);
    m1 = step * std::ceil((m1 + pad) / step);
  }
  double f0 = -180.0, f1 = -180.0;
  if (p.phase_range_deg) {
    f0 = p.phase_range_deg->min;
    f1 = p.phase_range_deg->max;
  } else {
    std::vector<double> seen = p.phase_deg;
    seen.push_back(-180.0);
    FiniteExtent(seen, &f0, &f1);
    f0 = std::min(f0, -225.0);
    f1 = std::max(f1, -135.0);
    const double step = PhaseStep(f1 - f0, 8);
    f0 = step * std::floor(f0 / step);
    f1 = step * std::ceil(f1 / step);
  }
  const double phase_span = f1 - f0, db_span = m1 - m0;

  if (!p.title.empty()) s << "set title " + QuoteLiteral(p.title);
  s << "set xlabel \"Open-loop phase (deg)\""
    << "set ylabel \"Open-loop magnitude (dB)\"";
  s << RangeCommand("x", f0, f1) << RangeCommand("y", m0, m1);
  s << "set xtics " + Num(PhaseStep(phase_span, 8)) << "set mxtics 3";
  s << "set ytics " + Num(std::max(NiceStep(db_span, 10), 5.0)) << "set mytics 2";

  // The periods the curve passes through inside the view, each with the curve's bounding box
  // there (widened by 15 deg or 3 % of the phase range, 3 dB or 5 % of the magnitude range).
  const double phase_pad = std::max(15.0, 0.03 * phase_span);
  const double db_pad = std::max(3.0, 0.05 * db_span);
  std::map<long long, Period> periods;
  for (std::size_t i = 0; i < p.phase_deg.size(); ++i) {
    const double f = p.phase_deg[i], m = p.magnitude_db[i];
    if (!std::isfinite(f) || !std::isfinite(m) || f < f0 || f > f1 || m < m0 || m > m1) continue;
    const double k = std::floor((f + 360.0) / 360.0);  // c = -180 + 360 k, f in [c-180, c+180)
    if (!(std::abs(k) < 1e15)) continue;
    Period& period = periods[static_cast<long long>(k)];
    period.c = -180.0 + 360.0 * k;
    period.phase_lo = std::min(period.phase_lo, f - phase_pad);
    period.phase_hi = std::max(period.phase_hi, f + phase_pad);
    period.db_lo = std::min(period.db_lo, m - db_pad);
    period.db_hi = std::max(period.db_hi, m + db_pad);
  }
  // Those whose box reaches the magnitudes of the contours (or of the critical point, 0 dB).
  double band_lo = 0.0, band_hi = 0.0;
  for (const double m_db : p.m_circles_db) {
    double lo = 0.0, hi = 0.0;
    ContourExtentDb(std::pow(10.0, m_db / 20.0), &lo, &hi);
    band_lo = std::min(band_lo, lo);
    band_hi = std::max(band_hi, hi);
  }
  std::vector<Period> near;
  for (const auto& [k, period] : periods) {
    if (period.db_hi >= band_lo && period.db_lo <= band_hi) near.push_back(period);
  }
  const bool too_many = near.size() > kMaxPeriods;
  std::vector<std::vector<double>> critical;
  if (!too_many) {
    for (const Period& period : near) {
      if (period.c >= f0 && period.c <= f1 && period.Holds(period.c, 0.0)) {
        critical.push_back({period.c, 0.0});
      }
    }
  }

  const std::string t_contours = "Closed-loop |T| = M (dB)", t_curve = "L(jω)",
                    t_critical = "Critical point (−180°, 0 dB)";
  std::vector<std::string> titles = {t_curve};
  if (!critical.empty()) titles.push_back(t_critical);
  const bool contours_drawn = !too_many && !p.m_circles_db.empty() && !near.empty();
  if (contours_drawn) titles.insert(titles.begin(), t_contours);
  const Layout layout = MakeLayout(canvas, !p.title.empty(), titles);
  ApplyLayout(s, layout);

  // Labels keep off the curve, the critical points and each other.
  LabelPlacer labels(layout, canvas, f0, f1, m0, m1);
  labels.AddCurve(p.phase_deg, p.magnitude_db, 2.0);
  for (const auto& c : critical) labels.AddMarker(c[0], c[1], 9.0);
  using P = LabelPlacer::Placement;
  const std::string guide_style = "tc rgb '#707070' front";

  std::string plot = "plot ";
  if (contours_drawn) {
    std::vector<std::vector<double>> contours;
    const auto nan = std::nan("");
    // The period nearest the middle of the view first: its contours carry the labels.
    std::vector<Period> order = near;
    const double mid = 0.5 * (f0 + f1);
    std::stable_sort(order.begin(), order.end(), [mid](const Period& a, const Period& b) {
      return std::abs(a.c - mid) < std::abs(b.c - mid);
    });
    for (const double m_db : p.m_circles_db) {
      const double m = std::pow(10.0, m_db / 20.0);
      bool labelled = false;
      for (const Period& period : order) {
        // The contour where the curve is: inside the period's box and the view.
        std::vector<std::pair<double, double>> visible;
        for (const auto& [f, db] : ContourPoints(m, period.c)) {
          const bool in = std::isfinite(db) && period.Holds(f, db) && f >= f0 && f <= f1 &&
                          db >= m0 && db <= m1;
          if (in) visible.emplace_back(f, db);
          if (in || (!contours.empty() && std::isfinite(contours.back()[1]))) {
            contours.push_back({f, in ? db : nan});
          }
        }
        contours.push_back({nan, nan});
        if (labelled || visible.size() < 4) continue;
        // The label on the contour, at the first of its points (from the middle outwards for
        // an oval's top, from the left for the open contours) where it is clear.
        std::vector<std::size_t> at(visible.size());
        for (std::size_t i = 0; i < at.size(); ++i) at[i] = i;
        if (m > 1.0) {
          // Nearest the top of the oval first, measured in pixels.
          const double top = 20.0 * std::log10(ContourRadius(m, 0.0, 0));
          const double sx = (layout.right - layout.left) * canvas.width_px / phase_span;
          const double sy = (layout.top - layout.bottom) * canvas.height_px / db_span;
          const auto distance = [&](std::size_t i) {
            return std::hypot(sx * (visible[i].first - period.c), sy * (visible[i].second - top));
          };
          std::stable_sort(at.begin(), at.end(),
                           [&](std::size_t a, std::size_t b) { return distance(a) < distance(b); });
        }
        const std::string text = Short(m_db, 2) + " dB";
        for (std::size_t j = 0; j < at.size() && !labelled; j += 12) {
          const auto& [f, db] = visible[at[j]];
          labelled = labels.Place(s, text, f, db, true,
                                  {P{"center", 0.0, 0.6}, P{"center", 0.0, -0.6},
                                   P{"left", 0.6, 0.0}, P{"right", -0.6, 0.0}},
                                  guide_style);
        }
      }
    }
    plot += s.AddData("m_contours", std::move(contours)) + " using 1:2 with lines ls 103 title " +
            Quote(t_contours) + ", ";
  }
  if (too_many) {
    labels.Place(s,
                 "The phase passes " + std::to_string(near.size()) +
                     " critical points (−180° − k·360°) near 0 dB: M contours and critical "
                     "points not drawn",
                 f0, m1, true, {P{"left", 1.0, -1.0}, P{"left", 1.0, -2.2}}, guide_style, true);
  }
  plot += nic + " using 2:3 with lines lt 1 title " + Quote(t_curve);
  if (!critical.empty()) {
    plot += ", " + s.AddData("critical", std::move(critical)) +
            " using 1:2 with points ls 109 title " + Quote(t_critical);
  }
  s << plot;
  return s;
}

}  // namespace locus::plots::detail
