#include "figures.hpp"

#include <algorithm>
#include <cmath>

#include "locus/plots/root_locus_views.hpp"
#include "locus/rootlocus/tolerances.hpp"

namespace locus::cli {

#if LOCUS_HAVE_PLOTS

plots::BodePlot BodeFigure(const BodeData& bode, const MarginReport* margins, std::string title,
                           std::string curve_label, PhaseCrossoverMarks marks) {
  plots::BodePlot p;
  p.omega_rad_s = bode.omega_rad_s;
  p.magnitude_db = bode.magnitude_db;
  p.phase_deg = bode.phase_deg;
  if (margins != nullptr && !bode.omega_rad_s.empty()) {
    const double lo = bode.omega_rad_s.front();
    const double hi = bode.omega_rad_s.back();
    for (const GainCrossover& gc : margins->gain_crossovers) {
      if (gc.omega_rad_s < lo || gc.omega_rad_s > hi) continue;
      p.gain_crossovers.push_back(
          {gc.omega_rad_s, gc.phase_margin_deg, gc.phase_deg - gc.phase_margin_deg});
    }
    for (const PhaseCrossover& pc : margins->phase_crossovers) {
      if (pc.omega_rad_s < lo || pc.omega_rad_s > hi || !std::isfinite(pc.gain_margin_db)) continue;
      if (marks == PhaseCrossoverMarks::kHeadline &&
          pc.omega_rad_s != margins->gain_margin_omega_rad_s)
        continue;
      p.phase_crossovers.push_back({pc.omega_rad_s, pc.gain_margin_db, pc.phase_deg});
    }
  }
  p.title = std::move(title);
  p.curve_label = std::move(curve_label);
  return p;
}

plots::NyquistPlot NyquistFigure(const NyquistData& d, std::string title) {
  plots::NyquistPlot p;
  p.omega_rad_s = d.omega_rad_s;
  p.response.reserve(d.omega_rad_s.size());
  for (std::size_t i = 0; i < d.omega_rad_s.size(); ++i)
    p.response.emplace_back(d.real[i], d.imag[i]);
  p.title = std::move(title);
  return p;
}

plots::NicholsPlot NicholsFigure(const BodeData& d, std::string title) {
  plots::NicholsPlot p;
  p.omega_rad_s = d.omega_rad_s;
  p.phase_deg = d.phase_deg;
  p.magnitude_db = d.magnitude_db;
  p.m_circles_db = plots::DefaultMCirclesDb();
  p.title = std::move(title);
  return p;
}

plots::RootLocusPlot RootLocusFigure(const RootLocusResult& r, std::string title,
                                     const LocusFigureExtras& extras) {
  plots::RootLocusPlot p;
  for (std::size_t i = 0; i < r.branches.size(); ++i) {
    plots::RootLocusBranch b;
    for (const auto& pt : r.branches[i]) {
      b.s.push_back(pt.s);
      b.gain.push_back(std::abs(pt.gain));
    }
    if (i < r.gain_marks.size()) {
      for (const auto& pt : r.gain_marks[i]) {
        b.mark_s.push_back(pt.s);
        b.mark_gain.push_back(std::abs(pt.gain));
      }
    }
    if (b.s.size() >= 2) p.branches.push_back(std::move(b));
  }
  p.open_loop_poles = r.poles;
  p.open_loop_zeros = r.zeros;
  if (r.asymptotes.centroid && !r.asymptotes.angles_deg.empty()) {
    p.asymptotes = plots::RootLocusAsymptotes{*r.asymptotes.centroid, r.asymptotes.angles_deg};
  }
  for (const auto& b : r.breakaway) p.breakaway_points.push_back({b.s, std::abs(b.gain)});
  for (const auto& c : r.jw_crossings) p.axis_crossings.push_back({c.omega_rad_s, c.gain});
  if (r.at_gain) p.closed_loop_poles.push_back({r.at_gain->gain, r.at_gain->poles});
  p.damping_ratios = extras.damping_ratios;
  p.natural_frequencies_rad_s = extras.natural_frequencies_rad_s;
  p.gain_ticks = extras.gain_ticks;
  p.gain_name = extras.gain_name;
  p.title = std::move(title);
  return p;
}

plots::RootLocusPlot SmoothRootLocusFigure(const TransferFunction& g, RootLocusOptions options,
                                           const RootLocusResult& locus, std::string title,
                                           const LocusFigureExtras& extras) {
  plots::RootLocusPlot fig = RootLocusFigure(locus, title, extras);
  const double ratio = plots::PlanRootLocusViews(fig).scale_ratio;
  const double stretch = std::max(ratio, 1.0 / ratio);
  if (!(stretch > 1.05)) return fig;
  const double turn = options.max_turn_deg > 0.0 ? options.max_turn_deg : tol::kLocusTurnDeg;
  if (turn <= kMinFigureTurnDeg) return fig;
  options.max_turn_deg = std::max(kMinFigureTurnDeg, turn / stretch);
  const RootLocusResult fine = RootLocus(g, options);
  if (!fine.diagnostics.traced || !fine.diagnostics.complete) return fig;
  plots::RootLocusPlot out = RootLocusFigure(fine, std::move(title), extras);
  out.real_range_1_s = fig.real_range_1_s;
  out.imag_range_rad_s = fig.imag_range_rad_s;
  out.overview = fig.overview;
  return out;
}

#endif

}  // namespace locus::cli
