// The reproduction of Hess (1983) as one study: every number `locus paper` reports, as plain
// result structs. No file, no terminal, no gnuplot: the command turns these into figures,
// report.md and summary.json.
//
// What is computed (NOTES.md fixes the model; scenarios.hpp the vehicles):
//
//  * Fig. 11 (StudyFig11). Inner loop of Table 1 row 6: the root locus of
//    1 + K2 G_inner(s) = 0, G_inner = Y_pn Y_f Y_m / K2 = 100 s / ((s^2 + 14.14 s + 100)(s + 5)),
//    for 0 <= K2 <= fig11_gain_max (10), with the closed-loop poles at K2 = 10 (the roots of
//    s^3 + 19.14 s^2 + 1170.7 s + 500), the real one (-0.430), and the real branch from the pole
//    -5 toward the zero at the origin (monotone: checked on every traced point).
//  * Fig. 12 (StudyFig12). Outer loop of row 6, 1 + K_e G_outer(s) = 0 with
//    G_outer = L / K_e = exp(-0.5 s) 100 (s + 5) K_v / ((s^3 + 19.14 s^2 + 1170.7 s + 500) s)
//    (Fig. 7 vehicle as K_v/s). Its j omega crossings from the exact delay (phase condition,
//    locus::JwCrossings) and through Pade(N), N = 1..max_pade_order, with the relative error of
//    the first crossing; the traced locus uses the smallest N whose first crossing matches the
//    exact one to pade_crossing_rel_tol in frequency and gain (that N is reported).
//  * Figs. 6, 9, 10 (StudyLoop). Bode data and margins (locus::Bode, locus::Margins, exact
//    delay) of L = Y_p Y_c for rows 4 (AP1), 5 and 6 (Fig. 7 vehicle, K_v as given).
//  * AP1 (StudyAp1): the crossover and phase margin of Fig. 6; the loop-gain factors that would
//    put the crossover at the paper's 0.3 and 0.4 rad/s; a lead-lag fit of the model's Y_p.
//  * Rate control (StudyRateControl): the margins of Fig. 9 and the largest K_v whose gain
//    margin is still tol::kPaperAdequateGainMarginDb.
//  * Table 2 (StudyTable2). For rows 1-3 (k = 0, 1, 2) the simplified form
//    K_p exp(-tau_e s)/(T_I s + 1), K_p exp(-tau_e s), K_p (T_L s + 1) exp(-tau_e s) fitted to
//    Y_p(j omega) over [table2_omega_min, table2_omega_max] (FitPilotForm), with the magnitude
//    slopes d ln|Y| / d ln omega of the model and of the fitted form across the band.
//  * The 0.8 rad/s question (StudyInstability): (a) the K/s idealisation's first exact-delay
//    j omega crossing, its loop gain and the phase of L at 0.8 rad/s; (b) the extra vehicle lag
//    1/(T_lag s + 1) that moves that crossing to the flight-test frequency 2 pi 5 / 38 rad/s
//    (Brent on T_lag); (c) the vehicle gain K_v at which the dominant closed-loop poles oscillate
//    at that frequency, and their damping (Pade estimate refined by Newton on the exact
//    quasi-polynomial); (d) the crossover-model delay tau_e for which
//    omega_c exp(-tau_e s)/s is neutrally stable at a given frequency (Brent on the exact-delay
//    crossing; closed form (pi/2)/omega), for the paper's 0.8 rad/s and for stated variants.
//  * ClaimChecks: each claim of NOTES.md beside the computed number, the assumption, the
//    tolerance and the verdict.
//
// Nothing in here is tuned to the paper: the paper's numbers enter only as the claims that the
// verdicts compare against (namespace paper_claims below) and as the flight-test reading of Fig. 8
// (five cycles in 38 s), which is an input of the study.
//
// Numerical limits: the crossings, margins and Newton roots are as accurate as the exact-delay
// evaluation of the loops (relative 1e-13 or better here); the fits are least-squares optima
// located to tol::kPaperFitRel in ln T, and a fit over a band where the model has dynamics the
// form lacks (a resonance) reports its large error rather than hiding it.
//
// Errors: InputError for invalid options (the message names the field); NumericalError when a
// search cannot bracket its target or does not converge (the message says which and why).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "locus/core/transfer_function.hpp"
#include "locus/delay/tolerances.hpp"
#include "locus/frequency/frequency.hpp"
#include "locus/frequency/margins.hpp"
#include "locus/paper/tolerances.hpp"
#include "locus/pilot/scenarios.hpp"
#include "locus/rootlocus/root_locus.hpp"

namespace locus::pilot {

struct PaperStudyOptions {
  /// Gain K_v of the Fig. 7 effective vehicle K_v/s (rows 5 and 6): the paper gives none.
  double fig7_vehicle_gain = 1.0;
  /// Upper end of the K2 range of Fig. 11 and the gain whose closed-loop poles are marked.
  double fig11_gain_max = 10.0;
  /// The Fig. 12 convergence table runs over Pade orders 1..max_pade_order (1..tol::kPadeMaxOrder).
  int max_pade_order = 6;
  /// <= 0: tol::kPaperPadeCrossingRel.
  double pade_crossing_rel_tol = 0.0;
  /// <= 0: tol::kPaperStudyRootTol (absolute, in the unknown's unit: s for T_lag and tau_e).
  double root_tol = 0.0;
  /// Fig. 8: the flight-test oscillation, five cycles in about 38 s: 2 pi cycles / duration.
  double flight_test_cycles = 5.0;
  double flight_test_duration_s = 38.0;
  /// The Table 2 fits use this band (log-spaced points, >= 8): the crossover region where the
  /// paper's Eqs. 2-4 reduce Y_f Y_m to its simplified form, "1/T1 and 1/T2 significantly less
  /// than omega_c" (1 rad/s is 2.5 times the highest washout break of rows 1-3, 1/T1 = 0.4
  /// rad/s), and below the neuromuscular mode that the forms leave out (5 rad/s = omega_n / 2).
  double table2_omega_min_rad_s = 1.0;
  double table2_omega_max_rad_s = 5.0;
  int table2_points = 41;
  /// The AP1 lead-lag fit band: around the Fig. 5 crossover, where the data were measured.
  double ap1_fit_omega_min_rad_s = 0.1;
  double ap1_fit_omega_max_rad_s = 1.0;
  /// Range of the Bode data of Figs. 6, 9, 10: the manual-control band 0.1..10 rad/s widened
  /// (the margins themselves are searched over the default range of margins.hpp).
  double bode_omega_min_rad_s = 0.01;
  double bode_omega_max_rad_s = 20.0;

  bool IsValid(std::string* why) const;
  double PadeCrossingRelTol() const;
  double RootTol() const;
  /// 2 pi flight_test_cycles / flight_test_duration_s.
  double FlightTestOmega() const;
};

// --- The paper's claims (what the verdicts compare against) ---------------------------------
namespace paper_claims {
/// Fig. 11: "a real root to migrate to a position s = -0.4" (one significant digit).
inline constexpr double kFig11RealRoot = -0.4;
/// Figs. 10, 12: "a closed-loop instability is possible at omega = 0.8 rad/s".
inline constexpr double kInstabilityOmega = 0.8;
/// "an effective time delay on the order of 1.5 s" (crossover model).
inline constexpr double kCrossoverModelDelay = 1.5;
/// Fig. 5: "the crossover frequency appears to be somewhere between 0.3 and 0.4 rad/s".
inline constexpr double kAp1CrossoverLow = 0.3;
inline constexpr double kAp1CrossoverHigh = 0.4;
/// Fig. 5: "fitting this data with a simple lead-lag model would require ... 0.8 s".
inline constexpr double kAp1LeadLagDelay = 0.8;
/// Fig. 13: "rolloff at frequencies beyond 5 rad/s".
inline constexpr double kFig13RolloffOmega = 5.0;
}  // namespace paper_claims

// --- Fig. 11 -----------------------------------------------------------------------------------
struct Fig11Study {
  TransferFunction gain_function;          ///< G_inner (K2 = 1)
  double gain_max = 0.0;                   ///< K2 at which the poles are marked (10)
  RootLocusOptions options;                ///< those of `locus` (for a figure's own trace)
  RootLocusResult locus;                   ///< 0 <= K2 <= gain_max, at_gain = gain_max
  std::vector<Complex> closed_loop_poles;  ///< at K2 = gain_max, ascending real part
  double real_root = 0.0;                  ///< the real closed-loop pole at K2 = gain_max
  int real_branch = -1;                    ///< index into locus.branches
  double real_branch_start = 0.0;          ///< its open-loop pole (K2 = 0)
  double real_branch_zero = 0.0;           ///< the zero it runs toward
  double real_branch_end = 0.0;            ///< its point at K2 = gain_max
  bool real_branch_monotone = false;       ///< every traced point real, moving toward the zero
};

// --- Fig. 12 -----------------------------------------------------------------------------------
struct PadeCrossing {
  int order = 0;
  double omega_rad_s = 0.0;  ///< first j omega crossing of the Pade(order) locus
  double gain = 0.0;
  double omega_rel_error = 0.0;  ///< against the exact-delay crossing
  double gain_rel_error = 0.0;
};

struct Fig12Study {
  std::string scenario;                     ///< "hess-row6"
  std::string vehicle;                      ///< the vehicle and its assumption, in words
  std::string gain_name;                    ///< "K_e"
  double nominal_gain = 0.0;                ///< Table 1: 0.77
  TransferFunction gain_function;           ///< G_outer = L / K_e, exact delay
  std::vector<JwCrossing> exact_crossings;  ///< first crossings, exact delay (ascending omega)
  std::vector<PadeCrossing> convergence;    ///< N = 1..max_pade_order
  int pade_order = 0;                       ///< of the traced locus (smallest converged order)
  std::string delay_model;                  ///< "pade:N"
  TransferFunction pade_gain_function;
  RootLocusResult locus;                   ///< of pade_gain_function, at_gain = nominal_gain
  std::vector<JwCrossing> pade_crossings;  ///< every crossing of the traced (Pade) locus
};

// --- Frequency-domain loops (Figs. 6, 9, 10) ---------------------------------------------------
struct LoopStudy {
  std::string figure;    ///< "Fig. 6"
  std::string scenario;  ///< "hess-row4"
  std::string description;
  std::vector<std::string> assumptions;
  TransferFunction loop;  ///< L = Y_de Y_p Y_c, exact delay
  BodeData bode;
  MarginReport margins;
};

/// A frequency response on a log grid (for figures): magnitude in dB, phase unwrapped, deg.
struct ResponseCurve {
  std::vector<double> omega_rad_s;
  std::vector<double> magnitude_db;
  std::vector<double> phase_deg;
};

/// A fit of K_p (T_L s + 1)^a exp(-tau_e s) / (T_I s + 1)^b, a, b in {0, 1}, to Y(j omega).
struct PilotFormFit {
  std::string form;   ///< "K_p exp(-tau_e s)/(T_I s + 1)"
  bool lead = false;  ///< a = 1
  bool lag = false;   ///< b = 1
  double gain_K_p = 0.0;
  double tau_e_s = 0.0;
  double lead_T_L_s = 0.0;  ///< NaN when not in the form
  double lag_T_I_s = 0.0;   ///< NaN when not in the form
  double omega_min_rad_s = 0.0;
  double omega_max_rad_s = 0.0;
  std::vector<double> omega_rad_s;                          ///< the fit points, log-spaced
  std::vector<double> model_magnitude_db, model_phase_deg;  ///< Y (phase unwrapped from 0+)
  std::vector<double> form_magnitude_db, form_phase_deg;    ///< the fitted form
  std::vector<double> model_slope, form_slope;  ///< d ln|.| / d ln omega at the fit points
  double rms_log_error = 0.0;                   ///< sqrt(mean |ln(Y / form)|^2)
  double max_magnitude_error_db = 0.0;
  double max_phase_error_deg = 0.0;
  double max_slope_difference = 0.0;
  double asymptotic_slope = 0.0;  ///< of the form above its break: -1, 0 or +1
  int evaluations = 0;            ///< objective evaluations of the time-constant search
  /// Y and the fitted form on a wider grid, omega_min/10 .. 3 omega_max (200 points).
  ResponseCurve model_curve, form_curve;
};

/// Fits the form to y over n log-spaced points of [omega_min, omega_max] by separable least
/// squares on ln Y: for given time constants, ln K_p and tau_e are the linear least-squares
/// solution of ln|Y| = ln K_p + ln|R| and arg Y = -tau_e omega + arg R (R the rational part);
/// the time constants minimise sum |ln(Y/form)|^2, searched in ln T over break frequencies
/// 1/T from omega_min/100 to 100 omega_max (grid, then coordinate-wise golden-section/parabolic
/// minimisation to tol::kPaperFitRel). The phase of y is unwrapped from omega_min/1000 upward,
/// starting on the principal branch (so it suits a y whose phase tends to (-180, 180] deg as
/// omega -> 0, as every Y_p of Table 1 does). Throws InputError for a bad band or n < 8.
PilotFormFit FitPilotForm(const DelaySum& y, bool lead, bool lag, double omega_min_rad_s,
                          double omega_max_rad_s, int points);

struct Table2Row {
  int k = 0;
  int row = 0;                          ///< Table 1 row (1, 2, 3)
  std::string scenario;                 ///< "hess-row1"
  std::string proprioceptive_feedback;  ///< Table 2, column 3
  PilotFormFit fit;
};

struct Ap1Study {
  double crossover_rad_s = 0.0;  ///< headline gain crossover (smallest |PM|)
  double phase_margin_deg = 0.0;
  std::vector<GainCrossover> gain_crossovers;
  /// 1 / |L(j omega)| at the paper's 0.3 and 0.4 rad/s: the loop-gain factors that would put a
  /// gain crossover there (the paper's band would need a gain in between).
  double gain_factor_for_low = 0.0;
  double gain_factor_for_high = 0.0;
  double model_delay_s = 0.0;  ///< tau0 + tau1 of row 4 (the model's pure delay)
  PilotFormFit lead_lag;       ///< Y_p of row 4 fitted with a lead-lag and a delay
};

struct RateControlStudy {
  double K_v = 0.0;  ///< the Fig. 7 vehicle gain of fig9
  double gain_margin = 0.0;
  double gain_margin_db = 0.0;
  double gain_margin_omega_rad_s = 0.0;
  double phase_margin_deg = 0.0;
  double phase_margin_omega_rad_s = 0.0;
  std::optional<bool> closed_loop_stable;
  /// The gain margin of the first -180 deg phase crossover is inversely proportional to K_v:
  /// from the loop at K_v = 1, the largest K_v with a gain margin of
  /// tol::kPaperAdequateGainMarginDb there, and the phase margin at that K_v (recomputed);
  /// NaN when the loop has no -180 deg phase crossover.
  double K_v_for_adequate_gain_margin = 0.0;
  double phase_margin_at_that_K_v_deg = 0.0;
};

// --- The 0.8 rad/s question ------------------------------------------------------------------
struct CrossoverModelDelay {
  std::string name;            ///< "at_paper_omega"
  std::string assumption;      ///< in words, with the numbers
  double omega_rad_s = 0.0;    ///< where the crossover model is neutrally stable
  double tau_e_s = 0.0;        ///< found by Brent on the exact-delay crossing
  double closed_form_s = 0.0;  ///< (pi/2) / omega
  int evaluations = 0;
};

/// tau such that 1 + K exp(-tau s)/s = 0 has its first j omega crossing at omega_rad_s
/// (locus::JwCrossings, exact delay), by Brent's method to tol_s; the crossing gain is K =
/// omega_c = omega_rad_s. Closed form (pi/2)/omega_rad_s. Throws InputError for omega <= 0,
/// NumericalError when Brent does not converge.
CrossoverModelDelay SolveCrossoverModelDelay(double omega_rad_s, double tol_s);

struct InstabilityStudy {
  // (a) K/s idealisation (T_lag = 0), gain-free: the loop gain K = K_e K_v.
  double ks_crossing_omega_rad_s = 0.0;      ///< first exact-delay j omega crossing
  double ks_crossing_loop_gain = 0.0;        ///< K_e K_v there
  double ks_crossing_K_v = 0.0;              ///< at Table 1's K_e
  double ks_crossing_K_e = 0.0;              ///< at the given K_v
  double ks_phase_at_paper_omega_deg = 0.0;  ///< arg L(j 0.8), unwrapped
  double ks_magnitude_at_paper_omega = 0.0;  ///< |L(j 0.8)| at the given K_v and Table 1's K_e
  // (b) the lag that moves the crossing to the flight-test frequency.
  double flight_test_omega_rad_s = 0.0;
  double lag_T_s = 0.0;
  double lag_bracket_lo_s = 0.0, lag_bracket_hi_s = 0.0;
  double lag_tolerance_s = 0.0;
  int lag_evaluations = 0;
  double lag_crossing_omega_rad_s = 0.0;  ///< re-evaluated at lag_T_s
  double lag_crossing_loop_gain = 0.0;
  double lag_crossing_K_v = 0.0;
  // (c) the gain at which the dominant poles oscillate at the flight-test frequency (T_lag = 0).
  int oscillation_pade_order = 0;  ///< of the estimate
  double oscillation_pade_loop_gain = 0.0;
  Complex oscillation_pade_pole;
  double oscillation_pade_next_order_change = 0.0;  ///< |s_N+1 - s_N| / |s_N| (convergence)
  double oscillation_loop_gain = 0.0;               ///< K_e K_v, exact quasi-polynomial (Newton)
  double oscillation_K_v = 0.0;                     ///< at Table 1's K_e
  Complex oscillation_pole;          ///< exact root, imaginary part = flight-test omega
  double oscillation_damping = 0.0;  ///< zeta = -Re s / |s|
  double oscillation_omega_n_rad_s = 0.0;
  int oscillation_newton_iterations = 0;
  double oscillation_residual = 0.0;        ///< |D + K N e^(-sT)| / (|D| + |K N e^(-sT)|)
  double oscillation_next_pole_real = 0.0;  ///< real part of the next-rightmost (Pade) pole
  // (d) crossover-model delays.
  std::vector<CrossoverModelDelay> crossover_model;
};

// --- Claims and the whole study --------------------------------------------------------------
enum class Verdict { kAgree, kDisagree, kGap };
const char* VerdictName(Verdict v);  ///< "agree", "disagree", "gap"

struct ClaimCheck {
  std::string id;           ///< "fig11.real_root"
  std::string source;       ///< "Fig. 11"
  std::string claim;        ///< the paper's words
  std::string paper_value;  ///< "s = -0.4"
  std::string computed;     ///< the toolkit's number(s), in words
  std::string headline;     ///< the key number, short, for one-line summaries
  std::string assumption;
  std::string tolerance;
  Verdict verdict = Verdict::kGap;
  std::string figure;  ///< the figure that shows it ("fig11"), or empty
};

struct Fig13Study {
  std::string vehicle;
  double slope_low = 0.0;                ///< d ln|Y_c| / d ln omega at 0.1 rad/s (K-like: 0)
  double magnitude_at_rolloff_db = 0.0;  ///< |Y_c(j 5)| / |Y_c(0)| in dB
  double slope_high = 0.0;               ///< at 100 rad/s (first-order roll-off: -1)
};

struct PaperStudy {
  PaperStudyOptions options;
  Fig11Study fig11;
  Fig12Study fig12;
  LoopStudy fig6, fig9, fig10;
  Ap1Study ap1;
  RateControlStudy rate_control;
  std::vector<Table2Row> table2;
  InstabilityStudy instability;
  Fig13Study fig13;
  std::vector<ClaimCheck> claims;
};

Fig11Study StudyFig11(const PaperStudyOptions& options = {});
Fig12Study StudyFig12(const PaperStudyOptions& options = {});
/// Bode and margins of the built-in scenario's loop (single delay), with the overrides.
LoopStudy StudyLoop(const std::string& figure, const std::string& scenario,
                    const Parameters& overrides = {}, const BodeOptions& bode = {});
Ap1Study StudyAp1(const LoopStudy& fig6, const PaperStudyOptions& options = {});
RateControlStudy StudyRateControl(const LoopStudy& fig9, const PaperStudyOptions& options = {});
std::vector<Table2Row> StudyTable2(const PaperStudyOptions& options = {});
/// `fig12` supplies the converged Pade order and the K/s crossing (from StudyFig12).
InstabilityStudy StudyInstability(const Fig12Study& fig12, const LoopStudy& fig10,
                                  const PaperStudyOptions& options = {});
Fig13Study StudyFig13();
std::vector<ClaimCheck> CheckClaims(const PaperStudy& study);

/// Everything above, in order. Throws InputError for invalid options.
PaperStudy RunPaperStudy(const PaperStudyOptions& options = {});

}  // namespace locus::pilot
