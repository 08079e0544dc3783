// The figures of `locus paper`, converted from the study's result structs (paper_figures.hpp).
#include "paper_figures.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "delay_locus.hpp"
#include "figures.hpp"
#include "locus/core/format.hpp"

namespace locus::cli {

#if LOCUS_HAVE_PLOTS
namespace {

LocusFigureExtras Named(const std::string& gain_name) {
  LocusFigureExtras extras;
  extras.gain_name = gain_name;
  return extras;
}

plots::RootLocusPlot LocusPlot(const RootLocusResult& r, std::string title,
                               const std::string& gain_name) {
  return RootLocusFigure(r, std::move(title), Named(gain_name));
}

plots::BodePlot BodeFigure(const pilot::LoopStudy& l, std::string title) {
  // The headline gain margin only: a delay loop has a phase crossover every 360 deg.
  return cli::BodeFigure(l.bode, &l.margins, std::move(title),
                         "L = Y_p Y_c (" + l.scenario + ", exact delay)",
                         PhaseCrossoverMarks::kHeadline);
}

plots::BodePlot Table2Figure(const std::vector<pilot::Table2Row>& rows) {
  plots::BodePlot p;
  int type = 1;
  for (const auto& r : rows) {
    const auto& f = r.fit;
    const std::string k = "k = " + std::to_string(r.k) + ": ";
    if (type == 1) {
      p.omega_rad_s = f.model_curve.omega_rad_s;
      p.magnitude_db = f.model_curve.magnitude_db;
      p.phase_deg = f.model_curve.phase_deg;
      p.curve_label = k + "Y_p, Table 1 row " + std::to_string(r.row);
    } else {
      p.extra_curves.push_back({k + "Y_p, Table 1 row " + std::to_string(r.row),
                                f.model_curve.omega_rad_s, f.model_curve.magnitude_db,
                                f.model_curve.phase_deg, type, false});
    }
    p.extra_curves.push_back({k + f.form + " (fit)", f.form_curve.omega_rad_s,
                              f.form_curve.magnitude_db, f.form_curve.phase_deg, type, true});
    ++type;
  }
  // Room above the curves for the six-line key.
  double lo = 1e300, hi = -1e300;
  const auto extent = [&lo, &hi](const std::vector<double>& v) {
    for (double x : v) {
      if (std::isfinite(x)) {
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
    }
  };
  extent(p.magnitude_db);
  for (const auto& e : p.extra_curves) extent(e.magnitude_db);
  if (lo < hi) {
    p.magnitude_range_db =
        plots::AxisRange{10.0 * std::floor(lo / 10.0) - 10.0, 10.0 * std::ceil(hi / 10.0) + 40.0};
  }
  p.title = "Table 2: Y_p (solid) and the simplified forms fitted over " +
            locus::Format(rows.front().fit.omega_min_rad_s) + "-" +
            locus::Format(rows.front().fit.omega_max_rad_s) + " rad/s (dashed)";
  return p;
}

}  // namespace

std::vector<PaperFigure> PaperFigures(const pilot::PaperStudy& s) {
  std::vector<PaperFigure> out;
  out.push_back({"fig11_inner_locus",
                 "Fig. 11: inner-loop root locus of Table 1 row 6 in K2 (0 to " +
                     locus::Format(s.fig11.gain_max) +
                     "), closed-loop poles at K2 = " + locus::Format(s.fig11.gain_max) + " marked",
                 SmoothRootLocusFigure(
                     s.fig11.gain_function, s.fig11.options, s.fig11.locus,
                     "Fig. 11: inner loop, row 6, 0 <= K2 <= " + locus::Format(s.fig11.gain_max),
                     Named("K_2"))});
  {
    plots::RootLocusPlot detail =
        LocusPlot(s.fig11.locus, "Fig. 11: inner loop, row 6 (detail: the real branch)", "K_2");
    // From left of the real pole to right of the zero, at the 4:3 aspect of the PNG.
    const double lo = 1.2 * s.fig11.real_branch_start;
    const double hi = s.fig11.real_branch_zero - 0.2 * s.fig11.real_branch_start;
    detail.real_range_1_s = plots::AxisRange{lo, hi};
    detail.imag_range_rad_s = plots::AxisRange{-0.375 * (hi - lo), 0.375 * (hi - lo)};
    out.push_back({"fig11_inner_locus_detail",
                   "Fig. 11, detail: the real branch from " +
                       locus::Format(s.fig11.real_branch_start) + " toward the zero at " +
                       locus::Format(s.fig11.real_branch_zero) + ", at " +
                       locus::Format(s.fig11.real_branch_end, 4) +
                       " for K2 = " + locus::Format(s.fig11.gain_max),
                   std::move(detail)});
  }
  const std::string outer_title = "Fig. 12: outer loop, row 6, Y_c = K_v/s, " +
                                  s.fig12.delay_model + ", gain " + s.fig12.gain_name;
  {
    // The view of the open-loop constellation: every pole and zero (the inner-loop pair, the
    // Pade poles and zeros) with a margin, at the 4:3 aspect of the PNG; the branches run on.
    plots::RootLocusPlot whole = LocusPlot(s.fig12.locus, outer_title, s.fig12.gain_name);
    double reach = 1.0;
    for (Complex p : s.fig12.locus.poles) reach = std::max(reach, std::abs(p));
    for (Complex z : s.fig12.locus.zeros) reach = std::max(reach, std::abs(z));
    const double half_height = 1.1 * reach;
    whole.imag_range_rad_s = plots::AxisRange{-half_height, half_height};
    whole.real_range_1_s = plots::AxisRange{-5.0 / 3.0 * half_height, 1.0 * half_height};
    out.push_back({"fig12_outer_locus",
                   "Fig. 12: outer-loop root locus of row 6 in " + s.fig12.gain_name + " (" +
                       s.fig12.delay_model +
                       " for the delay), j omega crossings labelled with "
                       "their gains, closed-loop poles at the nominal K_e = " +
                       locus::Format(s.fig12.nominal_gain) + " marked",
                   std::move(whole)});
  }
  {
    plots::RootLocusPlot detail =
        LocusPlot(s.fig12.locus, outer_title + " (detail)", s.fig12.gain_name);
    // The dominant region around the first crossing, at the 4:3 aspect of the PNG.
    const double w = s.instability.ks_crossing_omega_rad_s;
    const double half_height = 1.3 * w;
    detail.imag_range_rad_s = plots::AxisRange{-half_height, half_height};
    detail.real_range_1_s = plots::AxisRange{-2.0 * half_height, 2.0 / 3.0 * half_height};
    out.push_back({"fig12_outer_locus_detail",
                   "Fig. 12, detail: the dominant branches and the first j omega crossing",
                   std::move(detail)});
  }
  {
    // Fig. 12 with the exact delay: the branches of the quasi-polynomial in the default window
    // (the dominant region), the traced Pade locus dashed over them.
    RootLocusOptions options;
    options.at_gain = s.fig12.nominal_gain;
    const DelayRootLocusResult exact = TraceExactDelayLocus(
        s.fig12.gain_function, options, std::nullopt, {.input = "Fig. 12 exact-delay window"});
    LocusFigureExtras extras;
    extras.gain_name = s.fig12.gain_name;
    const std::string pade = "Padé(" + std::to_string(s.fig12.pade_order) + ")";
    std::string caption = "Fig. 12 with the exact delay: the branches of the quasi-polynomial in " +
                          exact.window.ToString() + " (Re s, Im s), " + pade + " dashed";
    if (!exact.locus.jw_crossings.empty()) {
      const JwCrossing& c = exact.locus.jw_crossings.front();
      caption += "; first j omega crossing " + locus::Format(c.omega_rad_s, 6) + " rad/s at " +
                 s.fig12.gain_name + " = " + locus::Format(c.gain, 6);
    }
    out.push_back({"fig12_outer_locus_exact", caption,
                   ExactLocusFigure(exact,
                                    "Fig. 12: outer loop, row 6, Y_c = K_v/s, exact delay (" +
                                        pade + " dashed), gain " + s.fig12.gain_name,
                                    extras, &s.fig12.locus, s.fig12.pade_order)});
  }
  out.push_back({"fig6_bode_ap1",
                 "Fig. 6: Bode plot of Y_p Y_c, Table 1 row 4 with AP1 (margins marked)",
                 BodeFigure(s.fig6, "Fig. 6: AP1, rate tracking (row 4)")});
  out.push_back({"fig9_bode_rate_control",
                 "Fig. 9: Bode plot of Y_p Y_c, row 5, rate control of the Fig. 7 vehicle",
                 BodeFigure(s.fig9, "Fig. 9: rate control (row 5), K_v = " +
                                        locus::Format(s.options.fig7_vehicle_gain))});
  out.push_back({"fig10_bode_displacement",
                 "Fig. 10: Bode plot of Y_p Y_c, row 6, displacement control of the Fig. 7 "
                 "vehicle",
                 BodeFigure(s.fig10, "Fig. 10: displacement control (row 6), K_v = " +
                                         locus::Format(s.options.fig7_vehicle_gain))});
  out.push_back({"table2_pilot_forms",
                 "Table 2: Y_p of rows 1-3 against the fitted simplified forms, k = 0, 1, 2",
                 Table2Figure(s.table2)});
  return out;
}

#else

std::vector<PaperFigure> PaperFigures(const pilot::PaperStudy&) {
  return {};
}

#endif

}  // namespace locus::cli
