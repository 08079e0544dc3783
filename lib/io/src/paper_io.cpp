// summary.json of the paper study (paper_io.hpp).
#include "locus/io/paper_io.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "locus/paper/tolerances.hpp"

namespace locus::io {
namespace {

using Json = nlohmann::ordered_json;

Json Num(double x) {
  return std::isfinite(x) ? Json(x) : Json(nullptr);
}
Json Cx(Complex z) {
  return Json{{"re", Num(z.real())}, {"im", Num(z.imag())}};
}
Json Cxs(const std::vector<Complex>& zs) {
  Json a = Json::array();
  for (Complex z : zs) a.push_back(Cx(z));
  return a;
}
Json Crossings(const std::vector<JwCrossing>& cs) {
  Json a = Json::array();
  for (const auto& c : cs)
    a.push_back({{"omega_rad_s", Num(c.omega_rad_s)}, {"gain", Num(c.gain)}});
  return a;
}
Json Fit(const pilot::PilotFormFit& f) {
  return {{"form", f.form},
          {"K_p", Num(f.gain_K_p)},
          {"tau_e_s", Num(f.tau_e_s)},
          {"T_L_s", f.lead ? Num(f.lead_T_L_s) : Json(nullptr)},
          {"T_I_s", f.lag ? Num(f.lag_T_I_s) : Json(nullptr)},
          {"band_rad_s", {Num(f.omega_min_rad_s), Num(f.omega_max_rad_s)}},
          {"points", f.omega_rad_s.size()},
          {"rms_log_error", Num(f.rms_log_error)},
          {"max_magnitude_error_db", Num(f.max_magnitude_error_db)},
          {"max_phase_error_deg", Num(f.max_phase_error_deg)},
          {"max_slope_difference", Num(f.max_slope_difference)},
          {"asymptotic_slope", Num(f.asymptotic_slope)},
          {"model_slope_at_band_ends", {Num(f.model_slope.front()), Num(f.model_slope.back())}},
          {"form_slope_at_band_ends", {Num(f.form_slope.front()), Num(f.form_slope.back())}}};
}
Json Margins(const pilot::LoopStudy& l) {
  const MarginReport& m = l.margins;
  Json gcs = Json::array();
  for (const auto& g : m.gain_crossovers) {
    gcs.push_back({{"omega_rad_s", Num(g.omega_rad_s)},
                   {"phase_margin_deg", Num(g.phase_margin_deg)},
                   {"delay_margin_s", Num(g.delay_margin_s)}});
  }
  return {
      {"scenario", l.scenario},
      {"loop", l.loop.ToString()},
      {"delay_model", m.delay_model},
      {"crossover_rad_s", Num(m.phase_margin_omega_rad_s)},
      {"phase_margin_deg", Num(m.phase_margin_deg)},
      {"gain_margin", Num(m.gain_margin)},
      {"gain_margin_db", Num(m.gain_margin_db)},
      {"gain_margin_omega_rad_s", Num(m.gain_margin_omega_rad_s)},
      {"delay_margin_s", Num(m.delay_margin_s)},
      {"closed_loop_stable", m.closed_loop_stable ? Json(*m.closed_loop_stable) : Json(nullptr)},
      {"gain_crossovers", gcs},
      {"assumptions", l.assumptions}};
}

}  // namespace

nlohmann::ordered_json PaperSummaryToJson(const pilot::PaperStudy& s) {
  const auto& in = s.instability;
  Json j;
  j["paper"] =
      "R. A. Hess, A Model-Based Investigation of Manipulator Characteristics and "
      "Pilot/Vehicle Performance, J. Guidance, Control, and Dynamics, 1983";
  j["fig7_vehicle_gain_K_v"] = s.options.fig7_vehicle_gain;
  j["fig11"] = {{"scenario", "hess-row6"},
                {"gain", "K2"},
                {"gain_function", s.fig11.gain_function.ToString()},
                {"K2", s.fig11.gain_max},
                {"closed_loop_poles", Cxs(s.fig11.closed_loop_poles)},
                {"real_root", Num(s.fig11.real_root)},
                {"real_branch",
                 {{"start", Num(s.fig11.real_branch_start)},
                  {"zero", Num(s.fig11.real_branch_zero)},
                  {"end", Num(s.fig11.real_branch_end)},
                  {"monotone", s.fig11.real_branch_monotone}}}};
  Json conv = Json::array();
  for (const auto& c : s.fig12.convergence) {
    conv.push_back({{"order", c.order},
                    {"omega_rad_s", Num(c.omega_rad_s)},
                    {"gain", Num(c.gain)},
                    {"omega_rel_error", Num(c.omega_rel_error)},
                    {"gain_rel_error", Num(c.gain_rel_error)}});
  }
  j["fig12"] = {{"scenario", s.fig12.scenario},
                {"vehicle", s.fig12.vehicle},
                {"gain", s.fig12.gain_name},
                {"nominal_gain", s.fig12.nominal_gain},
                {"gain_function", s.fig12.gain_function.ToString()},
                {"delay_model", s.fig12.delay_model},
                {"jw_crossings", Crossings(s.fig12.pade_crossings)},
                {"exact_delay_jw_crossings", Crossings(s.fig12.exact_crossings)},
                {"pade_convergence", conv},
                {"closed_loop_poles_at_nominal_gain",
                 s.fig12.locus.at_gain ? Cxs(s.fig12.locus.at_gain->poles) : Json::array()}};
  Json cm = Json::array();
  for (const auto& d : in.crossover_model) {
    cm.push_back({{"name", d.name},
                  {"omega_rad_s", Num(d.omega_rad_s)},
                  {"tau_e_s", Num(d.tau_e_s)},
                  {"closed_form_s", Num(d.closed_form_s)},
                  {"assumption", d.assumption}});
  }
  j["instability"] = {{"paper_omega_rad_s", pilot::paper_claims::kInstabilityOmega},
                      {"flight_test_omega_rad_s", Num(in.flight_test_omega_rad_s)},
                      {"ks_idealisation",
                       {{"crossing_omega_rad_s", Num(in.ks_crossing_omega_rad_s)},
                        {"crossing_loop_gain", Num(in.ks_crossing_loop_gain)},
                        {"crossing_K_v_at_table1_K_e", Num(in.ks_crossing_K_v)},
                        {"crossing_K_e_at_K_v", Num(in.ks_crossing_K_e)},
                        {"phase_at_paper_omega_deg", Num(in.ks_phase_at_paper_omega_deg)},
                        {"magnitude_at_paper_omega", Num(in.ks_magnitude_at_paper_omega)}}},
                      {"lag_for_flight_test",
                       {{"T_lag_s", Num(in.lag_T_s)},
                        {"bracket_s", {Num(in.lag_bracket_lo_s), Num(in.lag_bracket_hi_s)}},
                        {"tolerance_s", Num(in.lag_tolerance_s)},
                        {"evaluations", in.lag_evaluations},
                        {"crossing_omega_rad_s", Num(in.lag_crossing_omega_rad_s)},
                        {"crossing_loop_gain", Num(in.lag_crossing_loop_gain)},
                        {"crossing_K_v_at_table1_K_e", Num(in.lag_crossing_K_v)}}},
                      {"gain_for_flight_test",
                       {{"K_v_at_table1_K_e", Num(in.oscillation_K_v)},
                        {"loop_gain", Num(in.oscillation_loop_gain)},
                        {"pole", Cx(in.oscillation_pole)},
                        {"damping", Num(in.oscillation_damping)},
                        {"omega_n_rad_s", Num(in.oscillation_omega_n_rad_s)},
                        {"next_pole_real", Num(in.oscillation_next_pole_real)},
                        {"pade_order", in.oscillation_pade_order},
                        {"pade_loop_gain", Num(in.oscillation_pade_loop_gain)},
                        {"pade_pole", Cx(in.oscillation_pade_pole)},
                        {"pade_next_order_change", Num(in.oscillation_pade_next_order_change)},
                        {"newton_iterations", in.oscillation_newton_iterations},
                        {"residual", Num(in.oscillation_residual)}}},
                      {"crossover_model", cm}};
  j["ap1"] = {{"crossover_rad_s", Num(s.ap1.crossover_rad_s)},
              {"phase_margin_deg", Num(s.ap1.phase_margin_deg)},
              {"gain_factor_for_0_3_rad_s", Num(s.ap1.gain_factor_for_low)},
              {"gain_factor_for_0_4_rad_s", Num(s.ap1.gain_factor_for_high)},
              {"model_delay_s", Num(s.ap1.model_delay_s)},
              {"lead_lag_fit", Fit(s.ap1.lead_lag)},
              {"loop", Margins(s.fig6)}};
  j["rate_control"] = {
      {"gain_margin", Num(s.rate_control.gain_margin)},
      {"gain_margin_db", Num(s.rate_control.gain_margin_db)},
      {"gain_margin_omega_rad_s", Num(s.rate_control.gain_margin_omega_rad_s)},
      {"phase_margin_deg", Num(s.rate_control.phase_margin_deg)},
      {"phase_margin_omega_rad_s", Num(s.rate_control.phase_margin_omega_rad_s)},
      {"K_v", Num(s.rate_control.K_v)},
      {"K_v_for_6_db_gain_margin", Num(s.rate_control.K_v_for_adequate_gain_margin)},
      {"phase_margin_at_that_K_v_deg", Num(s.rate_control.phase_margin_at_that_K_v_deg)},
      {"closed_loop_stable", s.rate_control.closed_loop_stable
                                 ? Json(*s.rate_control.closed_loop_stable)
                                 : Json(nullptr)},
      {"loop", Margins(s.fig9)}};
  j["fig10"] = Margins(s.fig10);
  Json t2 = Json::object();
  for (const auto& r : s.table2) {
    Json row = Fit(r.fit);
    row["row"] = r.row;
    row["proprioceptive_feedback"] = r.proprioceptive_feedback;
    t2["k" + std::to_string(r.k)] = row;
  }
  j["table2"] = t2;
  j["fig13"] = {{"vehicle", s.fig13.vehicle},
                {"slope_at_0_1_rad_s", Num(s.fig13.slope_low)},
                {"magnitude_at_5_rad_s_db", Num(s.fig13.magnitude_at_rolloff_db)},
                {"slope_at_100_rad_s", Num(s.fig13.slope_high)}};
  Json claims = Json::array();
  for (const auto& c : s.claims) {
    claims.push_back({{"id", c.id},
                      {"source", c.source},
                      {"claim", c.claim},
                      {"paper", c.paper_value},
                      {"computed", c.computed},
                      {"assumption", c.assumption},
                      {"tolerance", c.tolerance},
                      {"verdict", pilot::VerdictName(c.verdict)}});
  }
  j["claims"] = claims;
  return j;
}

}  // namespace locus::io
