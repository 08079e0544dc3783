// report.md, summary.json and the stdout summary of `locus paper` (paper_report.hpp).
#include "paper_report.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "locus/io/io.hpp"
#include "locus/io/paper_io.hpp"
#include "locus/paper/tolerances.hpp"

namespace locus::cli {
namespace {

std::string F(double x, int digits = 6) {
  return locus::Format(x, digits);
}
std::string Z(Complex z, int digits = 6) {
  return locus::Format(z, digits);
}

std::string Escape(std::string s) {
  // Table cells: a '|' would end the cell.
  std::string out;
  for (char c : s) {
    if (c == '|')
      out += "\\|";
    else
      out += c;
  }
  return out;
}

const PaperFigure* FindFigure(const std::vector<PaperFigure>& figures, const std::string& stem) {
  for (const auto& f : figures) {
    if (f.stem == stem) return &f;
  }
  return nullptr;
}

void Embed(std::ostream& md, const std::vector<PaperFigure>& figures, const std::string& stem) {
  if (const PaperFigure* f = FindFigure(figures, stem)) {
    md << "![" << f->caption << "](" << f->stem << ".png)\n\n*" << f->caption << "* ("
       << "[SVG](" << f->stem << ".svg))\n\n";
  }
}

}  // namespace

std::string PaperReportMarkdown(const pilot::PaperStudy& s,
                                const std::vector<PaperFigure>& figures) {
  std::ostringstream md;
  const auto& o = s.options;
  const auto& in = s.instability;
  md << "# Hess (1983) reproduced by locus\n\n"
     << "R. A. Hess, \"A Model-Based Investigation of Manipulator Characteristics and "
        "Pilot/Vehicle Performance\", J. Guidance, Control, and Dynamics, 1983. The structural "
        "model and Table 1 as read in `shared/paper/NOTES.md`; every number below is computed "
        "by `locus paper` (nothing is copied from the paper except the claims it is compared "
        "with). Verdicts: **agree** (within the stated tolerance), **disagree**, **gap** (the "
        "paper does not give what a comparison needs; the number is what the model implies).\n\n"
     << "Inputs the paper does not give, and their values here: the Fig. 7 effective-vehicle "
        "gain K_v = "
     << F(o.fig7_vehicle_gain)
     << " (rows 5 and 6, vehicle K_v/s); the flight-test frequency of Fig. 8 read as "
     << F(o.flight_test_cycles) << " cycles in " << F(o.flight_test_duration_s)
     << " s = " << F(o.FlightTestOmega()) << " rad/s.\n\n";

  md << "## Claims\n\n| id | paper | locus | verdict |\n|---|---|---|---|\n";
  for (const auto& c : s.claims) {
    md << "| `" << c.id << "` | " << Escape(c.paper_value) << " | " << Escape(c.headline) << " | **"
       << pilot::VerdictName(c.verdict) << "** |\n";
  }
  md << "\n";
  for (const auto& c : s.claims) {
    md << "### `" << c.id << "` (" << c.source << ")\n\n"
       << "- Paper: \"" << c.claim << "\" (" << c.paper_value << ")\n"
       << "- locus: " << c.computed << "\n"
       << "- Assumption: " << c.assumption << "\n"
       << "- Tolerance: " << c.tolerance << "\n"
       << "- Verdict: **" << pilot::VerdictName(c.verdict) << "**"
       << (c.figure.empty() ? "" : " (figure: `" + c.figure + "`)") << "\n\n";
  }
  if (figures.empty()) {
    md << "*No figures: this locus was built without the plots library (LOCUS_BUILD_PLOTS=OFF "
          "or gnuplot-iostream missing).*\n\n";
  }

  // Fig. 11.
  const auto& f11 = s.fig11;
  md << "## Fig. 11: inner-loop closure (row 6)\n\n"
     << "1 + K2 G_inner(s) = 0, G_inner = Y_pn Y_f Y_m / K2 = " << f11.gain_function.ToString()
     << ". Closed-loop poles at K2 = " << F(f11.gain_max) << ":";
  for (Complex p : f11.closed_loop_poles) md << " " << Z(p);
  md << ". The real branch leaves the pole " << F(f11.real_branch_start) << " and moves "
     << (f11.real_branch_monotone ? "monotonically" : "NOT monotonically") << " toward the zero "
     << F(f11.real_branch_zero) << ", reaching " << F(f11.real_branch_end)
     << " at K2 = " << F(f11.gain_max) << " (" << f11.locus.diagnostics.points
     << " traced points).\n\n";
  Embed(md, figures, "fig11_inner_locus");
  Embed(md, figures, "fig11_inner_locus_detail");

  // Fig. 12.
  const auto& f12 = s.fig12;
  md << "## Fig. 12: outer-loop closure (row 6)\n\n"
     << "1 + " << f12.gain_name << " G_outer(s) = 0, G_outer = L/" << f12.gain_name << " = "
     << f12.gain_function.ToString() << "; vehicle: " << f12.vehicle << ". The traced locus uses "
     << f12.delay_model
     << " for exp(-0.5 s): the smallest order whose first crossing matches "
        "the exact-delay one to "
     << F(o.PadeCrossingRelTol(), 2) << " relative.\n\n"
     << "Exact-delay j omega crossings (phase condition on the quasi-polynomial, no Pade):";
  for (const auto& c : f12.exact_crossings) {
    md << " " << F(c.omega_rad_s, 9) << " rad/s at " << f12.gain_name << " = " << F(c.gain, 9)
       << ";";
  }
  md << "\n\n| Pade order N | first crossing (rad/s) | gain " << f12.gain_name
     << " | rel. error omega | rel. error gain |\n|---|---|---|---|---|\n";
  for (const auto& c : f12.convergence) {
    md << "| " << c.order << " | " << F(c.omega_rad_s, 12) << " | " << F(c.gain, 12) << " | "
       << F(c.omega_rel_error, 3) << " | " << F(c.gain_rel_error, 3) << " |\n";
  }
  md << "\nCrossings of the traced " << f12.delay_model << " locus (the higher ones are the "
     << "Pade approximant's picture of the delay's infinitely many branches):";
  for (const auto& c : f12.pade_crossings) {
    md << " " << F(c.omega_rad_s, 6) << " rad/s at " << F(c.gain, 6) << ";";
  }
  md << "\n\n";
  Embed(md, figures, "fig12_outer_locus");
  Embed(md, figures, "fig12_outer_locus_detail");
  md << "The same locus with the exact delay exp(-0.5 s): the branches of the quasi-polynomial "
        "inside a window of the s-plane, traced without any approximant, with the "
     << f12.delay_model
     << " branches dashed over them, so that one sees where the approximant is faithful (near "
        "the dominant branches and the first crossing) and where it is not (its extra poles and "
        "zeros stand for the delay's infinitely many branches).\n\n";
  Embed(md, figures, "fig12_outer_locus_exact");

  // Bode figures.
  const auto loop_section = [&](const pilot::LoopStudy& l, const std::string& stem) {
    const MarginReport& m = l.margins;
    md << "## " << l.figure << ": " << l.description << "\n\n"
       << "L = " << l.loop.ToString() << " (exact delay). Gain crossover "
       << F(m.phase_margin_omega_rad_s) << " rad/s, phase margin " << F(m.phase_margin_deg, 5)
       << " deg; gain margin " << F(m.gain_margin, 5) << " (" << F(m.gain_margin_db, 4)
       << " dB) at " << F(m.gain_margin_omega_rad_s) << " rad/s; delay margin "
       << F(m.delay_margin_s, 4) << " s; closed loop "
       << (m.closed_loop_stable ? (*m.closed_loop_stable ? "stable" : "unstable") : "undecided")
       << ".\n\nAssumptions:\n";
    for (const auto& a : l.assumptions) md << "- " << a << "\n";
    md << "\n";
    Embed(md, figures, stem);
  };
  loop_section(s.fig6, "fig6_bode_ap1");
  md << "AP1: the loop-gain factor that would put the crossover at 0.3 rad/s is "
     << F(s.ap1.gain_factor_for_low, 4) << ", at 0.4 rad/s " << F(s.ap1.gain_factor_for_high, 4)
     << ". Lead-lag fit of the model's Y_p (" << s.ap1.lead_lag.form << ", "
     << F(s.ap1.lead_lag.omega_min_rad_s) << " to " << F(s.ap1.lead_lag.omega_max_rad_s)
     << " rad/s): K_p = " << F(s.ap1.lead_lag.gain_K_p, 4)
     << ", T_L = " << F(s.ap1.lead_lag.lead_T_L_s, 4)
     << " s, T_I = " << F(s.ap1.lead_lag.lag_T_I_s, 4)
     << " s, tau_e = " << F(s.ap1.lead_lag.tau_e_s, 4) << " s.\n\n";
  loop_section(s.fig9, "fig9_bode_rate_control");
  loop_section(s.fig10, "fig10_bode_displacement");

  // Table 2.
  md << "## Table 2: the adaptive pilot\n\n"
     << "Method: each simplified form is fitted to Y_p(j omega) of Table 1 rows 1-3 at "
     << s.table2.front().fit.omega_rad_s.size() << " log-spaced frequencies over "
     << F(o.table2_omega_min_rad_s) << " to " << F(o.table2_omega_max_rad_s)
     << " rad/s by separable least squares on ln Y_p (the log-magnitude and the unwrapped phase "
        "in radians weigh alike): for given time constants, ln K_p and tau_e are linear "
        "least-squares solutions; the time constants are searched on a log grid and refined by "
        "golden-section/parabolic minimisation. Slopes are d ln|Y| / d ln omega (central "
        "difference for the model, closed form for the fitted form).\n\n"
     << "| k | row | form | K_p | tau_e (s) | T (s) | max error (dB) | max error (deg) | "
        "max slope diff. | slope of form above break "
        "|\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : s.table2) {
    const auto& f = r.fit;
    md << "| " << r.k << " | " << r.row << " | " << f.form << " | " << F(f.gain_K_p, 5) << " | "
       << F(f.tau_e_s, 4) << " | "
       << (f.lag    ? "T_I = " + F(f.lag_T_I_s, 4)
           : f.lead ? "T_L = " + F(f.lead_T_L_s, 4)
                    : "-")
       << " | " << F(f.max_magnitude_error_db, 3) << " | " << F(f.max_phase_error_deg, 3) << " | "
       << F(f.max_slope_difference, 3) << " | " << F(f.asymptotic_slope) << " |\n";
  }
  md << "\n";
  Embed(md, figures, "table2_pilot_forms");

  // The 0.8 rad/s question.
  md << "## The 0.8 rad/s question\n\n"
     << "**(a) K/s idealisation.** The first exact-delay crossing of the row-6 outer locus is at "
     << F(in.ks_crossing_omega_rad_s, 9)
     << " rad/s with loop gain K_e K_v = " << F(in.ks_crossing_loop_gain, 9)
     << " (K_v = " << F(in.ks_crossing_K_v, 6) << " at Table 1's K_e = " << F(s.fig12.nominal_gain)
     << "). At 0.8 rad/s the phase of L is " << F(in.ks_phase_at_paper_omega_deg, 6)
     << " deg and |L| = " << F(in.ks_magnitude_at_paper_omega, 5)
     << " (K_v = " << F(o.fig7_vehicle_gain) << ").\n\n"
     << "**(b) Extra vehicle lag.** The flight test (Fig. 8) oscillates at 2 pi "
     << F(o.flight_test_cycles) << "/" << F(o.flight_test_duration_s) << " = "
     << F(in.flight_test_omega_rad_s, 6)
     << " rad/s. A vehicle K_v/(s (T_lag s + 1)) with T_lag = " << F(in.lag_T_s, 9)
     << " s puts the crossing there (Brent on T_lag over [" << F(in.lag_bracket_lo_s) << ", "
     << F(in.lag_bracket_hi_s) << "] s, tolerance " << F(in.lag_tolerance_s, 2) << " s, "
     << in.lag_evaluations << " crossing evaluations; re-evaluated crossing "
     << F(in.lag_crossing_omega_rad_s, 12) << " rad/s, loop gain "
     << F(in.lag_crossing_loop_gain, 6) << ").\n\n"
     << "**(c) Vehicle gain.** With K/s and no lag, the dominant closed-loop poles oscillate at "
     << F(in.flight_test_omega_rad_s, 6) << " rad/s when K_v = " << F(in.oscillation_K_v, 9)
     << " (loop gain " << F(in.oscillation_loop_gain, 9) << "): s = " << Z(in.oscillation_pole, 9)
     << ", damping zeta = " << F(in.oscillation_damping, 6)
     << ", omega_n = " << F(in.oscillation_omega_n_rad_s, 6) << " rad/s. Method: Pade("
     << in.oscillation_pade_order << ") estimate (loop gain " << F(in.oscillation_pade_loop_gain, 9)
     << "; order " << in.oscillation_pade_order + 1 << " moves the pole by "
     << F(in.oscillation_pade_next_order_change, 3)
     << " relative), refined by Newton on the exact quasi-polynomial D(s) + K N(s) e^(-0.5 s) = 0 "
        "in (Re s, K) with Im s fixed ("
     << in.oscillation_newton_iterations << " iterations, relative residual "
     << F(in.oscillation_residual, 3)
     << "). The next pole has Re s = " << F(in.oscillation_next_pole_real, 5)
     << ": the pair is dominant.\n\n"
     << "**(d) Crossover model.** Y_p Y_c = omega_c e^(-tau_e s)/s is neutrally stable at omega "
        "when omega_c = omega and -90 deg - omega tau_e = -180 deg, i.e. tau_e = (pi/2)/omega. "
        "Each value but the last is found by Brent on the exact-delay crossing and checked "
        "against that closed form; the last, `fig10_equivalent`, is a direct formula.\n\n"
     << "| variant | omega (rad/s) | tau_e (s) | closed form (s) | assumption |\n"
     << "|---|---|---|---|---|\n";
  for (const auto& d : in.crossover_model) {
    md << "| `" << d.name << "` | " << F(d.omega_rad_s, 6) << " | " << F(d.tau_e_s, 9) << " | "
       << F(d.closed_form_s, 9) << " | " << Escape(d.assumption) << " |\n";
  }
  md << "\n## Tolerances and methods\n\n"
     << "- Pade order for Fig. 12: smallest N with first-crossing error <= "
     << F(o.PadeCrossingRelTol(), 2) << " (tol::kPaperPadeCrossingRel).\n"
     << "- Brent searches (T_lag, tau_e): bracket below " << F(o.RootTol(), 2)
     << " s (tol::kPaperStudyRootTol).\n"
     << "- Newton on the quasi-polynomial: steps below " << F(tol::kPaperNewtonStepRel, 2)
     << " relative, residual below " << F(tol::kPaperQuasiPolynomialResidual, 2) << ".\n"
     << "- Exact-delay j omega crossings: locus::JwCrossings (phase condition refined by "
        "bisection to the last bit). Margins: locus::Margins on the exact delay.\n"
     << "- Fig. 13: " << s.fig13.vehicle << ".\n";
  return md.str();
}

std::string PaperSummaryJson(const pilot::PaperStudy& s, const std::vector<std::string>& files) {
  nlohmann::ordered_json j = io::PaperSummaryToJson(s);
  j["files"] = files;
  return j.dump(2) + "\n";
}

std::string PaperStdoutSummary(const pilot::PaperStudy& s) {
  std::ostringstream out;
  std::size_t width = 0;
  for (const auto& c : s.claims) width = std::max(width, c.id.size());
  for (const auto& c : s.claims) {
    const std::string verdict = pilot::VerdictName(c.verdict);
    out << "  " << verdict << std::string(9 - verdict.size(), ' ') << c.id
        << std::string(width + 2 - c.id.size(), ' ') << c.headline << "  (paper: " << c.paper_value
        << ")\n";
  }
  return out.str();
}

}  // namespace locus::cli
