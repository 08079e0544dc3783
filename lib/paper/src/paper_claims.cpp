// The claims of Hess (1983) that NOTES.md lists, each beside the number the study computes, the
// assumption it rests on, the tolerance and the verdict (paper_study.hpp, CheckClaims).
#include <cmath>

#include "locus/core/format.hpp"
#include "locus/paper/paper_study.hpp"
#include "locus/paper/tolerances.hpp"

namespace locus::pilot {
namespace {

std::string F(double x, int digits = 6) {
  return locus::Format(x, digits);
}
std::string Pair(Complex z, int digits = 6) {
  return F(z.real(), digits) + " ± " + F(std::abs(z.imag()), digits) + "j";
}

}  // namespace

const char* VerdictName(Verdict v) {
  switch (v) {
    case Verdict::kAgree:
      return "agree";
    case Verdict::kDisagree:
      return "disagree";
    case Verdict::kGap:
      return "gap";
  }
  return "gap";
}

std::vector<ClaimCheck> CheckClaims(const PaperStudy& s) {
  std::vector<ClaimCheck> out;
  const auto& o = s.options;
  const std::string kv = "K_v = " + F(o.fig7_vehicle_gain);
  const std::string ks_vehicle =
      "Fig. 7 effective vehicle idealised as K_v/s with no extra lag (the paper gives only its "
      "Bode plot: K/s-like for 0.1 <= omega <= 1 rad/s)";

  // --- Fig. 11 ---
  {
    const auto& f = s.fig11;
    std::string poles;
    for (Complex p : f.closed_loop_poles) {
      if (p.imag() < 0.0) continue;
      poles += (poles.empty() ? "" : ", ") + (p.imag() > 0.0 ? Pair(p) : F(p.real()));
    }
    out.push_back({
        .id = "fig11.real_root",
        .source = "Fig. 11",
        .claim = "the closure of the inner loops causes a real root to migrate to a position "
                 "s = -0.4",
        .paper_value = "s = -0.4",
        .computed = "s = " + F(f.real_root) + " at K2 = " + F(f.gain_max) + " (closed-loop poles " +
                    poles + ")",
        .headline = "s = " + F(f.real_root) + " at K2 = " + F(f.gain_max),
        .assumption = "Table 1 row 6 inner loop: Y_pn (zeta_n = 0.707, omega_n = 10 rad/s), "
                      "Y_f Y_m = K1 K2 s/(s + 1/T1) with k = 1, T1 = 0.2 s, K1 = 1",
        .tolerance =
            "|computed - (-0.4)| <= " + F(tol::kPaperOneDigit) + " (the paper's one digit)",
        .verdict = std::abs(f.real_root - paper_claims::kFig11RealRoot) <= tol::kPaperOneDigit
                       ? Verdict::kAgree
                       : Verdict::kDisagree,
        .figure = "fig11",
    });
    const std::size_t points = f.locus.branches[static_cast<std::size_t>(f.real_branch)].size();
    out.push_back({
        .id = "fig11.real_branch",
        .source = "Fig. 11",
        .claim = "a real root moves from -5 toward the zero at the origin",
        .paper_value = "from s = -5 toward s = 0",
        .computed = "the real branch starts at " + F(f.real_branch_start) +
                    " (K2 = 0) and ends at " + F(f.real_branch_end) + " (K2 = " + F(f.gain_max) +
                    "), zero at " + F(f.real_branch_zero) + "; every one of its " +
                    std::to_string(points) +
                    " traced points is real and nearer the zero than the one before: " +
                    (f.real_branch_monotone ? "yes" : "no"),
        .headline = "from " + F(f.real_branch_start) + " to " + F(f.real_branch_end) +
                    (f.real_branch_monotone ? ", monotone toward 0" : ", NOT monotone"),
        .assumption = "as fig11.real_root; the locus in K2 with K1 fixed",
        .tolerance = "start within 1e-9 of -5, monotone approach to the zero at 0",
        .verdict = (std::abs(f.real_branch_start + 5.0) <= 1e-9 && f.real_branch_monotone &&
                    f.real_branch_zero == 0.0)
                       ? Verdict::kAgree
                       : Verdict::kDisagree,
        .figure = "fig11",
    });
  }

  // --- Figs. 10, 12 and 8: the 0.8 rad/s instability ---
  const auto& in = s.instability;
  {
    const double d = in.ks_crossing_omega_rad_s - paper_claims::kInstabilityOmega;
    out.push_back({
        .id = "fig12.instability_omega",
        .source = "Figs. 10, 12",
        .claim = "a closed-loop instability is possible at omega = 0.8 rad/s (0.13 cycles/s)",
        .paper_value = "0.8 rad/s",
        .computed =
            "first j omega crossing of the outer locus at " + F(in.ks_crossing_omega_rad_s) +
            " rad/s (exact delay; Pade(" + std::to_string(s.fig12.pade_order) + ") agrees within " +
            F(o.PadeCrossingRelTol(), 2) + "), loop gain K_e K_v = " + F(in.ks_crossing_loop_gain) +
            " (K_v = " + F(in.ks_crossing_K_v) + " at K_e = " + F(s.fig12.nominal_gain) +
            "); arg L(j0.8) = " + F(in.ks_phase_at_paper_omega_deg, 5) + " deg, " +
            F(in.ks_phase_at_paper_omega_deg + 180.0, 4) + " deg short of -180",
        .headline = "crossing " + F(in.ks_crossing_omega_rad_s) +
                    " rad/s at K_e K_v = " + F(in.ks_crossing_loop_gain) +
                    "; arg L(j0.8) = " + F(in.ks_phase_at_paper_omega_deg, 5) + " deg",
        .assumption = ks_vehicle + "; Table 1 row 6",
        .tolerance = "|omega - 0.8| <= " + F(tol::kPaperOneDigit) + " rad/s",
        .verdict = std::abs(d) <= tol::kPaperOneDigit ? Verdict::kAgree : Verdict::kDisagree,
        .figure = "fig12",
    });
    out.push_back({
        .id = "fig8.lag_for_flight_test",
        .source = "Fig. 8",
        .claim = "five cycles occur in approximately 38 s (compares very favorably with 0.8 rad/s)",
        .paper_value = F(in.flight_test_omega_rad_s) + " rad/s (2 pi 5/38); no vehicle lag given",
        .computed = "an extra vehicle lag 1/(T_lag s + 1) with T_lag = " + F(in.lag_T_s) +
                    " s moves the exact-delay crossing to " + F(in.lag_crossing_omega_rad_s, 9) +
                    " rad/s (loop gain " + F(in.lag_crossing_loop_gain) + ", K_v = " +
                    F(in.lag_crossing_K_v) + " at K_e = " + F(s.fig12.nominal_gain) + ")",
        .headline = "T_lag = " + F(in.lag_T_s) + " s",
        .assumption = "Fig. 7 vehicle K_v/(s (T_lag s + 1)); Brent on T_lag in [" +
                      F(in.lag_bracket_lo_s) + ", " + F(in.lag_bracket_hi_s) + "] s to " +
                      F(in.lag_tolerance_s, 2) + " s",
        .tolerance = "none: the paper gives no lag; this is what the K/s idealisation lacks",
        .verdict = Verdict::kGap,
        .figure = "fig12",
    });
    out.push_back({
        .id = "fig8.gain_for_flight_test",
        .source = "Fig. 8",
        .claim = "Figure 8 shows undesirable oscillatory glide slope tracking characteristics "
                 "revealed in flight tests for this configuration",
        .paper_value = F(in.flight_test_omega_rad_s) + " rad/s; no vehicle gain given",
        .computed = "with K/s and no lag, K_v = " + F(in.oscillation_K_v) + " (loop gain " +
                    F(in.oscillation_loop_gain) + ") puts the dominant closed-loop poles at " +
                    Pair(in.oscillation_pole) + ", damping zeta = " + F(in.oscillation_damping, 4) +
                    " (next pole Re = " + F(in.oscillation_next_pole_real, 4) + ")",
        .headline = "K_v = " + F(in.oscillation_K_v) + ", poles " + Pair(in.oscillation_pole, 5) +
                    ", zeta = " + F(in.oscillation_damping, 3),
        .assumption = ks_vehicle + "; Pade(" + std::to_string(in.oscillation_pade_order) +
                      ") estimate refined by Newton on the exact quasi-polynomial (" +
                      std::to_string(in.oscillation_newton_iterations) + " iterations)",
        .tolerance = "none: the paper gives no gain; a lightly damped mode is consistent with "
                     "the flight test",
        .verdict = Verdict::kGap,
        .figure = "fig12",
    });
  }
  {
    const CrossoverModelDelay& d = in.crossover_model.front();
    std::string variants;
    for (std::size_t i = 1; i < in.crossover_model.size(); ++i) {
      const auto& v = in.crossover_model[i];
      variants += (variants.empty() ? "" : "; ") + v.name + ": " + F(v.tau_e_s, 4) + " s at " +
                  F(v.omega_rad_s, 4) + " rad/s";
    }
    const double ratio = d.tau_e_s / paper_claims::kCrossoverModelDelay;
    out.push_back({
        .id = "crossover_model.delay",
        .source = "Case 2 text",
        .claim = "to produce an unstable frequency at 0.8 rad/s using a crossover model of the "
                 "pilot, an effective time delay on the order of 1.5 s would have to be "
                 "hypothesized",
        .paper_value = "about 1.5 s",
        .computed = "tau_e = " + F(d.tau_e_s, 9) +
                    " s (closed form (pi/2)/0.8 = " + F(d.closed_form_s, 9) + " s), " +
                    F(100.0 * (ratio - 1.0), 3) + "% above 1.5 s; variants: " + variants,
        .headline = "tau_e = " + F(d.tau_e_s, 5) + " s",
        .assumption = d.assumption,
        .tolerance =
            "\"on the order of\": within a factor " + F(tol::kPaperOrderOfFactor) + " of 1.5 s",
        .verdict = (ratio <= tol::kPaperOrderOfFactor && ratio >= 1.0 / tol::kPaperOrderOfFactor)
                       ? Verdict::kAgree
                       : Verdict::kDisagree,
        .figure = "",
    });
  }

  // --- AP1 ---
  {
    const auto& a = s.ap1;
    const bool inside = a.crossover_rad_s >= paper_claims::kAp1CrossoverLow &&
                        a.crossover_rad_s <= paper_claims::kAp1CrossoverHigh;
    out.push_back({
        .id = "ap1.crossover",
        .source = "Figs. 5, 6",
        .claim = "the crossover frequency appears to be somewhere between 0.3 and 0.4 rad/s",
        .paper_value = "0.3 to 0.4 rad/s",
        .computed = "gain crossover " + F(a.crossover_rad_s) + " rad/s, phase margin " +
                    F(a.phase_margin_deg, 4) + " deg; a loop-gain factor between " +
                    F(a.gain_factor_for_low, 3) + " and " + F(a.gain_factor_for_high, 3) +
                    " would put it in the paper's band",
        .headline = "crossover " + F(a.crossover_rad_s, 4) + " rad/s, PM " +
                    F(a.phase_margin_deg, 4) + " deg",
        .assumption = "Table 1 row 4 with AP1 of Eq. 5 and Table 3 as printed (gain 0.167, "
                      "the scan's units)",
        .tolerance = "inside [0.3, 0.4] rad/s",
        .verdict = inside ? Verdict::kAgree : Verdict::kDisagree,
        .figure = "fig6",
    });
    out.push_back({
        .id = "ap1.no_large_delay",
        .source = "Fig. 6",
        .claim = "no large time delays have to be hypothesized to match the phase lag data",
        .paper_value = "tau0 = 0.2 s, tau1 = 0 (Table 1 row 4)",
        .computed = "the model's pure delay is " + F(a.model_delay_s) +
                    " s; its phase at the "
                    "crossover is " +
                    F(a.phase_margin_deg - 180.0, 4) + " deg",
        .headline = "pure delay " + F(a.model_delay_s) + " s",
        .assumption = "Table 1 row 4; the measured phase of Fig. 5 is not in the scan",
        .tolerance = "pure delay below 0.5 s",
        .verdict = a.model_delay_s < 0.5 ? Verdict::kAgree : Verdict::kDisagree,
        .figure = "fig6",
    });
    out.push_back({
        .id = "ap1.lead_lag_delay",
        .source = "Fig. 5",
        .claim = "fitting this data with a simple lead-lag model would require an effective "
                 "time delay of 0.8 s",
        .paper_value = "0.8 s",
        .computed = "the model's own Y_p fitted with " + a.lead_lag.form + " over " +
                    F(a.lead_lag.omega_min_rad_s) + " to " + F(a.lead_lag.omega_max_rad_s) +
                    " rad/s: tau_e = " + F(a.lead_lag.tau_e_s, 4) + " s (T_L = " +
                    F(a.lead_lag.lead_T_L_s, 4) + " s, T_I = " + F(a.lead_lag.lag_T_I_s, 4) +
                    " s, max error " + F(a.lead_lag.max_magnitude_error_db, 2) + " dB, " +
                    F(a.lead_lag.max_phase_error_deg, 2) + " deg)",
        .headline = "lead-lag fit of the model: tau_e = " + F(a.lead_lag.tau_e_s, 3) + " s",
        .assumption = "the fit is to the model-generated Y_p (row 4), not to the measured data, "
                      "which the scan does not contain",
        .tolerance = "none: the measured data are missing",
        .verdict = Verdict::kGap,
        .figure = "fig6",
    });
  }

  // --- Rate control ---
  {
    const auto& r = s.rate_control;
    const bool adequate = r.gain_margin_db >= tol::kPaperAdequateGainMarginDb &&
                          r.phase_margin_deg >= tol::kPaperAdequatePhaseMarginDeg &&
                          r.closed_loop_stable.value_or(false);
    // The paper gives no K_v: when the margins are adequate for a smaller K_v only, the verdict
    // rests on the unknown gain (gap), not on the model.
    const bool adequate_below = r.K_v_for_adequate_gain_margin < r.K_v &&
                                r.phase_margin_at_that_K_v_deg >= tol::kPaperAdequatePhaseMarginDeg;
    out.push_back({
        .id = "rate_control.margins",
        .source = "Fig. 9",
        .claim = "stability margins are more than adequate",
        .paper_value = "no numbers",
        .computed =
            "gain margin " + F(r.gain_margin, 4) + " (" + F(r.gain_margin_db, 4) + " dB) at " +
            F(r.gain_margin_omega_rad_s, 4) + " rad/s, phase margin " + F(r.phase_margin_deg, 4) +
            " deg at " + F(r.phase_margin_omega_rad_s, 4) + " rad/s, closed loop " +
            (r.closed_loop_stable ? (*r.closed_loop_stable ? "stable" : "unstable") : "undecided") +
            "; the gain margin reaches 6 dB at K_v = " + F(r.K_v_for_adequate_gain_margin, 4) +
            " (phase margin there " + F(r.phase_margin_at_that_K_v_deg, 4) + " deg)",
        .headline = "GM " + F(r.gain_margin_db, 3) + " dB, PM " + F(r.phase_margin_deg, 3) + " deg",
        .assumption = "Table 1 row 5, " + ks_vehicle + ", " + kv,
        .tolerance = "adequate: gain margin >= 6 dB and phase margin >= 45 deg (the classical "
                     "guideline, e.g. MIL-F-9490D); gap when only a smaller K_v meets it",
        .verdict = adequate         ? Verdict::kAgree
                   : adequate_below ? Verdict::kGap
                                    : Verdict::kDisagree,
        .figure = "fig9",
    });
  }

  // --- Table 2 ---
  for (const auto& t : s.table2) {
    const auto& f = t.fit;
    std::string params = "K_p = " + F(f.gain_K_p, 4) + ", tau_e = " + F(f.tau_e_s, 4) + " s";
    if (f.lag) params += ", T_I = " + F(f.lag_T_I_s, 4) + " s";
    if (f.lead) params += ", T_L = " + F(f.lead_T_L_s, 4) + " s";
    const bool ok = f.max_magnitude_error_db <= tol::kPaperFormMagnitudeDb &&
                    f.max_phase_error_deg <= tol::kPaperFormPhaseDeg &&
                    f.max_slope_difference <= tol::kPaperFormSlope;
    out.push_back({
        .id = "table2.k" + std::to_string(t.k),
        .source = "Table 2",
        .claim = "for k = " + std::to_string(t.k) + " the pilot is " + f.form +
                 " (proprioceptive feedback " + t.proprioceptive_feedback + ")",
        .paper_value = f.form,
        .computed = params + "; over " + F(f.omega_min_rad_s) + " to " + F(f.omega_max_rad_s) +
                    " rad/s max error " + F(f.max_magnitude_error_db, 3) + " dB, " +
                    F(f.max_phase_error_deg, 3) + " deg, max slope difference " +
                    F(f.max_slope_difference, 3) + " (form's asymptotic slope " +
                    F(f.asymptotic_slope) + ")",
        .headline = "max error " + F(f.max_magnitude_error_db, 2) + " dB, " +
                    F(f.max_phase_error_deg, 2) + " deg",
        .assumption = "Table 1 row " + std::to_string(t.row) +
                      " Y_p; separable least-squares fit on ln Y_p (magnitude and phase)",
        .tolerance = "max error <= " + F(tol::kPaperFormMagnitudeDb) + " dB and " +
                     F(tol::kPaperFormPhaseDeg) + " deg, slope difference <= " +
                     F(tol::kPaperFormSlope) + " (the scatter of measured describing functions)",
        .verdict = ok ? Verdict::kAgree : Verdict::kDisagree,
        .figure = "table2",
    });
  }

  // --- Fig. 13 ---
  {
    const auto& f = s.fig13;
    out.push_back({
        .id = "fig13.modified_director",
        .source = "Fig. 13",
        .claim = "the modified director makes the effective vehicle K-like, with a first-order "
                 "roll-off beyond 5 rad/s",
        .paper_value = "K, roll-off beyond 5 rad/s",
        .computed = "magnitude slope " + F(f.slope_low, 3) + " at 0.1 rad/s, " +
                    F(f.magnitude_at_rolloff_db, 4) + " dB at 5 rad/s, slope " +
                    F(f.slope_high, 4) + " at 100 rad/s",
        .headline = F(f.magnitude_at_rolloff_db, 3) + " dB at 5 rad/s",
        .assumption = f.vehicle + " (the scenario is the text's description)",
        .tolerance = "none: by construction; the paper's Fig. 13 plot is not in the scan",
        .verdict = Verdict::kGap,
        .figure = "",
    });
  }
  return out;
}

}  // namespace locus::pilot
