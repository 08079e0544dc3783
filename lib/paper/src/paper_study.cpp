// The paper study: options, Figs. 11 and 12, the frequency-domain loops (Figs. 6, 9, 10), AP1,
// rate control, Fig. 13 and the whole run (paper_study.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/delay/pade.hpp"
#include "locus/delay/tolerances.hpp"
#include "locus/paper/paper_study.hpp"
#include "locus/paper/tolerances.hpp"
#include "paper_detail.hpp"

namespace locus::pilot {
namespace {

constexpr double kPi = std::numbers::pi;

void RequireValid(const PaperStudyOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError({.input = "paper study options"}, why);
}

const BuiltinScenario& Scenario(const std::string& name) {
  const BuiltinScenario* s = FindBuiltinScenario(name);
  if (s == nullptr) throw InputError({.input = "paper study", .text = name}, "no such scenario");
  return *s;
}

bool OnRealAxis(Complex s) {
  return std::abs(s.imag()) <= tol::kPaperRealAxis * std::max(1.0, std::abs(s));
}

// The lowest-frequency crossing with omega > 0 (crossings at omega = 0 are not oscillations).
std::optional<JwCrossing> FirstCrossing(const std::vector<JwCrossing>& crossings) {
  std::optional<JwCrossing> best;
  for (const auto& c : crossings) {
    if (c.omega_rad_s > 0.0 && (!best || c.omega_rad_s < best->omega_rad_s)) best = c;
  }
  return best;
}

}  // namespace

bool PaperStudyOptions::IsValid(std::string* why) const {
  const auto fail = [why](const std::string& m) {
    if (why != nullptr) *why = m;
    return false;
  };
  if (!(fig7_vehicle_gain >= tol::kPaperFig7GainMin &&
        fig7_vehicle_gain <= tol::kPaperFig7GainMax)) {
    return fail("fig7_vehicle_gain (K_v) must be in [" + locus::Format(tol::kPaperFig7GainMin) +
                ", " + locus::Format(tol::kPaperFig7GainMax) + "] (tol::kPaperFig7Gain*)");
  }
  if (!(std::isfinite(fig11_gain_max) && fig11_gain_max > 0.0)) {
    return fail("fig11_gain_max (K2) must be finite and > 0");
  }
  if (max_pade_order < 1 || max_pade_order >= tol::kPadeMaxOrder) {
    return fail("max_pade_order must be in 1.." + std::to_string(tol::kPadeMaxOrder - 1));
  }
  if (!std::isfinite(pade_crossing_rel_tol) || pade_crossing_rel_tol >= 1.0) {
    return fail("pade_crossing_rel_tol must be finite and < 1 (<= 0: the default)");
  }
  if (!std::isfinite(root_tol)) return fail("root_tol must be finite (<= 0: the default)");
  if (!(std::isfinite(flight_test_cycles) && flight_test_cycles > 0.0 &&
        std::isfinite(flight_test_duration_s) && flight_test_duration_s > 0.0)) {
    return fail("flight_test_cycles and flight_test_duration_s must be finite and > 0");
  }
  if (!(std::isfinite(table2_omega_min_rad_s) && std::isfinite(table2_omega_max_rad_s) &&
        table2_omega_min_rad_s > 0.0 && table2_omega_min_rad_s < table2_omega_max_rad_s)) {
    return fail("table2 band must be finite with 0 < min < max (rad/s)");
  }
  if (table2_points < 8) return fail("table2_points must be >= 8");
  if (!(std::isfinite(bode_omega_min_rad_s) && std::isfinite(bode_omega_max_rad_s) &&
        bode_omega_min_rad_s > 0.0 && bode_omega_min_rad_s < bode_omega_max_rad_s)) {
    return fail("bode range must be finite with 0 < min < max (rad/s)");
  }
  if (!(std::isfinite(ap1_fit_omega_min_rad_s) && std::isfinite(ap1_fit_omega_max_rad_s) &&
        ap1_fit_omega_min_rad_s > 0.0 && ap1_fit_omega_min_rad_s < ap1_fit_omega_max_rad_s)) {
    return fail("ap1 fit band must be finite with 0 < min < max (rad/s)");
  }
  return true;
}

double PaperStudyOptions::PadeCrossingRelTol() const {
  return pade_crossing_rel_tol > 0.0 ? pade_crossing_rel_tol : tol::kPaperPadeCrossingRel;
}
double PaperStudyOptions::RootTol() const {
  return root_tol > 0.0 ? root_tol : tol::kPaperStudyRootTol;
}
double PaperStudyOptions::FlightTestOmega() const {
  return 2.0 * kPi * flight_test_cycles / flight_test_duration_s;
}

// --- Fig. 11 -----------------------------------------------------------------------------------

Fig11Study StudyFig11(const PaperStudyOptions& options) {
  RequireValid(options);
  Fig11Study r;
  const StructuralModel model = HessTable1Model(6);
  r.gain_function = model.InnerLoopGainFunction();
  r.gain_max = options.fig11_gain_max;
  RootLocusOptions lo;
  lo.gain_max = r.gain_max;
  lo.at_gain = r.gain_max;
  lo.keep_all_points = true;  // the claim checks every traced point of the real branch
  r.options = lo;
  r.locus = RootLocus(r.gain_function, lo);

  const ClosedLoopPolesAtGain at = ClosedLoopPoles(r.gain_function, r.gain_max);
  if (!at.converged) throw NumericalError("Fig. 11: closed-loop poles: " + at.message);
  r.closed_loop_poles = at.poles;
  std::sort(r.closed_loop_poles.begin(), r.closed_loop_poles.end(), [](Complex a, Complex b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  int real_count = 0;
  for (Complex p : r.closed_loop_poles) {
    if (OnRealAxis(p)) {
      r.real_root = p.real();
      ++real_count;
    }
  }
  if (real_count != 1) {
    throw NumericalError("Fig. 11: expected one real closed-loop pole at K2 = " +
                         locus::Format(r.gain_max) + ", found " + std::to_string(real_count));
  }

  // The real branch: the one leaving the real open-loop pole. It runs toward the real zero.
  double zero = 0.0;
  bool have_zero = false;
  for (Complex z : r.locus.zeros) {
    if (OnRealAxis(z)) {
      zero = z.real();
      have_zero = true;
    }
  }
  for (std::size_t b = 0; b < r.locus.branches.size(); ++b) {
    const auto& branch = r.locus.branches[b];
    if (!branch.empty() && branch.front().gain == 0.0 && OnRealAxis(branch.front().s)) {
      r.real_branch = static_cast<int>(b);
    }
  }
  if (r.real_branch < 0 || !have_zero) {
    throw NumericalError("Fig. 11: no branch leaves a real open-loop pole toward a real zero");
  }
  const auto& branch = r.locus.branches[static_cast<std::size_t>(r.real_branch)];
  r.real_branch_start = branch.front().s.real();
  r.real_branch_zero = zero;
  r.real_branch_end = branch.back().s.real();
  r.real_branch_monotone = true;
  for (std::size_t i = 0; i < branch.size(); ++i) {
    if (!OnRealAxis(branch[i].s)) r.real_branch_monotone = false;
    if (i > 0 &&
        !(std::abs(branch[i].s.real() - zero) <= std::abs(branch[i - 1].s.real() - zero))) {
      r.real_branch_monotone = false;
    }
  }
  return r;
}

// --- Fig. 12 -----------------------------------------------------------------------------------

Fig12Study StudyFig12(const PaperStudyOptions& options) {
  RequireValid(options);
  Fig12Study r;
  r.scenario = "hess-row6";
  const PilotVehicleModel m =
      Scenario(r.scenario).Build({{"K_v", options.fig7_vehicle_gain}}, "paper study");
  r.vehicle = m.vehicle_description;
  r.gain_name = m.pilot.OuterGainName();
  r.nominal_gain = m.pilot.OuterGain();
  r.gain_function = m.pilot.OuterLoopPerUnitGain(m.vehicle).ToTransferFunction();

  RootLocusOptions exact_options;
  exact_options.trace = false;
  exact_options.max_delay_crossings = 3;
  r.exact_crossings = JwCrossings(r.gain_function, exact_options);
  const auto exact = FirstCrossing(r.exact_crossings);
  if (!exact) throw NumericalError("Fig. 12: the exact-delay outer locus has no j omega crossing");

  const double rel_tol = options.PadeCrossingRelTol();
  for (int n = 1; n <= options.max_pade_order; ++n) {
    const auto first = FirstCrossing(JwCrossings(SubstitutePade(r.gain_function, n)));
    if (!first) continue;
    PadeCrossing c;
    c.order = n;
    c.omega_rad_s = first->omega_rad_s;
    c.gain = first->gain;
    c.omega_rel_error = std::abs(c.omega_rad_s - exact->omega_rad_s) / exact->omega_rad_s;
    c.gain_rel_error = std::abs(c.gain - exact->gain) / std::abs(exact->gain);
    if (r.pade_order == 0 && c.omega_rel_error <= rel_tol && c.gain_rel_error <= rel_tol) {
      r.pade_order = n;
    }
    r.convergence.push_back(c);
  }
  if (r.pade_order == 0) {
    throw NumericalError("Fig. 12: no Pade order up to " + std::to_string(options.max_pade_order) +
                         " reproduces the exact-delay crossing to " + locus::Format(rel_tol) +
                         " relative; raise max_pade_order");
  }
  r.delay_model = "pade:" + std::to_string(r.pade_order);
  r.pade_gain_function = SubstitutePade(r.gain_function, r.pade_order);
  RootLocusOptions lo;
  lo.at_gain = r.nominal_gain;
  r.locus = RootLocus(r.pade_gain_function, lo);
  r.pade_crossings = r.locus.jw_crossings;
  return r;
}

// --- Loops ------------------------------------------------------------------------------------

LoopStudy StudyLoop(const std::string& figure, const std::string& scenario,
                    const Parameters& overrides, const BodeOptions& bode) {
  const BuiltinScenario& sc = Scenario(scenario);
  const PilotVehicleModel m = sc.Build(overrides, "paper study");
  LoopStudy r;
  r.figure = figure;
  r.scenario = scenario;
  r.description = sc.description;
  r.assumptions = m.assumptions;
  r.assumptions.push_back(m.vehicle_description);
  r.loop = m.pilot.OuterLoopExact(m.vehicle);
  r.bode = Bode(r.loop, bode);
  r.margins = Margins(r.loop);
  return r;
}

Ap1Study StudyAp1(const LoopStudy& fig6, const PaperStudyOptions& options) {
  RequireValid(options);
  Ap1Study r;
  r.crossover_rad_s = fig6.margins.phase_margin_omega_rad_s;
  r.phase_margin_deg = fig6.margins.phase_margin_deg;
  r.gain_crossovers = fig6.margins.gain_crossovers;
  r.gain_factor_for_low =
      1.0 / std::abs(fig6.loop.FrequencyResponse(paper_claims::kAp1CrossoverLow));
  r.gain_factor_for_high =
      1.0 / std::abs(fig6.loop.FrequencyResponse(paper_claims::kAp1CrossoverHigh));
  const StructuralModel row4 = HessTable1Model(4);
  r.model_delay_s = row4.tau0 + (row4.P1 > 0.0 ? row4.tau1 : 0.0);
  r.lead_lag = FitPilotForm(row4.PilotDescribingFunction(), /*lead=*/true, /*lag=*/true,
                            options.ap1_fit_omega_min_rad_s, options.ap1_fit_omega_max_rad_s,
                            options.table2_points);
  return r;
}

RateControlStudy StudyRateControl(const LoopStudy& fig9, const PaperStudyOptions& options) {
  RequireValid(options);
  RateControlStudy r;
  r.K_v = options.fig7_vehicle_gain;
  r.gain_margin = fig9.margins.gain_margin;
  r.gain_margin_db = fig9.margins.gain_margin_db;
  r.gain_margin_omega_rad_s = fig9.margins.gain_margin_omega_rad_s;
  r.phase_margin_deg = fig9.margins.phase_margin_deg;
  r.phase_margin_omega_rad_s = fig9.margins.phase_margin_omega_rad_s;
  r.closed_loop_stable = fig9.margins.closed_loop_stable;
  // The gain margin of the first (lowest-frequency) -180 deg phase crossover scales as 1/K_v:
  // measured on the loop at K_v = 1, it gives the largest K_v with an adequate gain margin.
  const LoopStudy unit =
      r.K_v == 1.0 ? fig9 : StudyLoop(fig9.figure, fig9.scenario, {{"K_v", 1.0}});
  double unit_margin = std::numeric_limits<double>::quiet_NaN();
  for (const auto& pc : unit.margins.phase_crossovers) {
    if (pc.phase_deg == -180.0) {
      unit_margin = pc.gain_margin;
      break;
    }
  }
  r.K_v_for_adequate_gain_margin =
      unit_margin / std::pow(10.0, tol::kPaperAdequateGainMarginDb / 20.0);
  r.phase_margin_at_that_K_v_deg = std::numeric_limits<double>::quiet_NaN();
  if (std::isfinite(r.K_v_for_adequate_gain_margin)) {
    const PilotVehicleModel m =
        Scenario(fig9.scenario).Build({{"K_v", r.K_v_for_adequate_gain_margin}}, "paper study");
    r.phase_margin_at_that_K_v_deg = Margins(m.pilot.OuterLoopExact(m.vehicle)).phase_margin_deg;
  }
  return r;
}

Fig13Study StudyFig13() {
  const PilotVehicleModel m = Scenario("hess-fig13").Build({}, "paper study");
  Fig13Study r;
  r.vehicle = m.vehicle_description;
  const DelaySum y(m.vehicle);
  r.slope_low = detail::LogMagnitudeSlope(y, 0.1);
  r.slope_high = detail::LogMagnitudeSlope(y, 100.0);
  r.magnitude_at_rolloff_db =
      20.0 * std::log10(std::abs(m.vehicle.FrequencyResponse(paper_claims::kFig13RolloffOmega)) /
                        std::abs(m.vehicle.DcGain()));
  return r;
}

PaperStudy RunPaperStudy(const PaperStudyOptions& options) {
  RequireValid(options);
  PaperStudy s;
  s.options = options;
  const Parameters fig7 = {{"K_v", options.fig7_vehicle_gain}};
  s.fig11 = StudyFig11(options);
  s.fig12 = StudyFig12(options);
  BodeOptions bode;
  bode.omega_min_rad_s = options.bode_omega_min_rad_s;
  bode.omega_max_rad_s = options.bode_omega_max_rad_s;
  s.fig6 = StudyLoop("Fig. 6", "hess-row4", {}, bode);
  s.fig9 = StudyLoop("Fig. 9", "hess-row5", fig7, bode);
  s.fig10 = StudyLoop("Fig. 10", "hess-row6", fig7, bode);
  s.ap1 = StudyAp1(s.fig6, options);
  s.rate_control = StudyRateControl(s.fig9, options);
  s.table2 = StudyTable2(options);
  s.instability = StudyInstability(s.fig12, s.fig10, options);
  s.fig13 = StudyFig13();
  s.claims = CheckClaims(s);
  return s;
}

}  // namespace locus::pilot
