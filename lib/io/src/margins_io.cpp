#include "locus/io/margins_io.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "locus/frequency/tolerances.hpp"
#include "locus/io/io.hpp"

namespace locus::io {

namespace {

std::string Cell(const std::string& s, std::size_t width) {
  return s.size() >= width ? s + " " : s + std::string(width - s.size(), ' ');
}

std::string F(double x) {
  return Format(x, 12);
}

using Json = nlohmann::ordered_json;

// A JSON number, or null for NaN/Inf.
Json N(double x) {
  if (!std::isfinite(x)) return nullptr;
  return x;
}

Json Complexes(const std::vector<Complex>& zs) {
  Json out = Json::array();
  for (const Complex& z : zs) out.push_back({{"re", N(z.real())}, {"im", N(z.imag())}});
  return out;
}

Json Optional(const std::optional<bool>& b) {
  if (!b.has_value()) return nullptr;
  return *b;
}

Json OptionalInt(const std::optional<int>& i) {
  if (!i.has_value()) return nullptr;
  return *i;
}

std::string Verdict(const std::optional<bool>& b) {
  if (!b.has_value()) return "UNDECIDED";
  return *b ? "STABLE" : "NOT STABLE";
}

}  // namespace

nlohmann::ordered_json MarginsToJson(const MarginReport& r) {
  Json gains = Json::array();
  for (const auto& g : r.gain_crossovers) {
    gains.push_back({{"omega_rad_s", N(g.omega_rad_s)},
                     {"phase_margin_deg", N(g.phase_margin_deg)},
                     {"delay_margin_s", N(g.delay_margin_s)},
                     {"rel_error_bound", N(g.rel_error_bound)}});
  }
  Json phases = Json::array();
  for (const auto& p : r.phase_crossovers) {
    phases.push_back({{"omega_rad_s", N(p.omega_rad_s)},
                      {"gain_margin", N(p.gain_margin)},
                      {"gain_margin_db", N(p.gain_margin_db)},
                      {"rel_error_bound", N(p.rel_error_bound)}});
  }
  Json poles = Json::object();
  const ClosedLoopPoleCheck& cp = r.closed_loop_poles;
  if (cp.computed) {
    poles = {{"model", cp.model},
             {"stable", Optional(cp.stable)},
             {"rhp", cp.rhp},
             {"on_axis", cp.on_axis},
             {"poles", Complexes(cp.poles)},
             {"pade_band_rad_s", N(cp.pade_band_rad_s)},
             {"reason", cp.reason}};
  } else {
    poles = nullptr;
  }
  const NyquistCount& n = r.nyquist;
  Json nyquist = {{"applied", n.applied},
                  {"stable", Optional(n.stable)},
                  {"open_loop_rhp_poles", n.open_loop_rhp_poles},
                  {"clockwise_encirclements", OptionalInt(n.clockwise_encirclements)},
                  {"closed_loop_rhp_poles", OptionalInt(n.closed_loop_rhp_poles)},
                  {"detail", n.detail},
                  {"reason", n.reason}};
  Json out = {{"delay_model", r.delay_model},
              {"range_rad_s", {N(r.range.lo_rad_s), N(r.range.hi_rad_s)}},
              {"gain_crossovers", gains},
              {"phase_crossovers", phases},
              {"gain_margin", N(r.gain_margin)},
              {"gain_margin_db", N(r.gain_margin_db)},
              {"phase_margin_deg", N(r.phase_margin_deg)},
              {"delay_margin_s", N(r.delay_margin_s)},
              {"closed_loop_stable", Optional(r.closed_loop_stable)},
              {"gain_margin_omega_rad_s", N(r.gain_margin_omega_rad_s)},
              {"phase_margin_omega_rad_s", N(r.phase_margin_omega_rad_s)},
              {"delay_margin_omega_rad_s", N(r.delay_margin_omega_rad_s)},
              {"delay_s", N(r.delay_s)},
              {"range_rule", r.range.rule},
              {"crossover_accuracy",
               {{"stated_rel", N(tol::kCrossoverRelTol)},
                {"met", r.crossover_accuracy_met},
                {"worst_rel_error_bound", N(r.crossover_rel_error_bound)}}},
              {"phase_crossovers_truncated", std::isfinite(r.phase_crossovers_listed_to_rad_s)},
              {"phase_crossovers_listed_to_rad_s", N(r.phase_crossovers_listed_to_rad_s)},
              {"phase_crossovers_in_range_about", N(r.phase_crossovers_in_range)},
              {"stability", {{"nyquist", nyquist}, {"closed_loop_poles", poles}}},
              {"notes", r.notes}};
  return out;
}

std::string MarginsTable(const MarginReport& r, const std::string& model) {
  std::ostringstream o;
  o << "model          " << model << "\n";
  o << "delay          ";
  if (r.delay_model == "data") {
    o << "in the data (frequency-response data)\n";
  } else if (r.delay_s == 0.0) {
    o << "none\n";
  } else if (r.delay_model == "exact") {
    o << F(r.delay_s) << " s, exact\n";
  } else {
    o << F(r.delay_s) << " s, replaced by Pade [" << r.delay_model.substr(5) << "/"
      << r.delay_model.substr(5) << "]\n";
  }
  o << "range          " << F(r.range.lo_rad_s) << " .. " << F(r.range.hi_rad_s) << " rad/s ("
    << r.range.rule << ")\n";

  o << "\ngain crossovers, |L(jw)| = 1: " << r.gain_crossovers.size() << "\n";
  if (!r.gain_crossovers.empty()) {
    o << "  " << Cell("omega_rad_s", 20) << Cell("phase_margin_deg", 20) << "delay_margin_s\n";
    for (const auto& g : r.gain_crossovers) {
      o << "  " << Cell(F(g.omega_rad_s), 20) << Cell(F(g.phase_margin_deg), 20)
        << F(g.delay_margin_s) << (g.converged ? "" : "  (not converged)") << "\n";
    }
  }
  o << "\nphase crossovers, arg L(jw) = -180 deg mod 360: " << r.phase_crossovers.size();
  if (std::isfinite(r.phase_crossovers_listed_to_rad_s)) {
    o << " (TRUNCATED: listed up to " << F(r.phase_crossovers_listed_to_rad_s)
      << " rad/s, of about " << F(r.phase_crossovers_in_range) << " in the range)";
  }
  o << "\n";
  if (!r.phase_crossovers.empty()) {
    o << "  " << Cell("omega_rad_s", 20) << Cell("gain_margin", 20) << Cell("gain_margin_db", 20)
      << "phase_deg\n";
    for (const auto& p : r.phase_crossovers) {
      o << "  " << Cell(F(p.omega_rad_s), 20) << Cell(F(p.gain_margin), 20)
        << Cell(F(p.gain_margin_db), 20) << F(p.phase_deg)
        << (p.converged ? "" : "  (not converged)") << "\n";
    }
  }
  auto at = [](double w) { return std::isnan(w) ? std::string() : " at " + F(w) + " rad/s"; };
  o << "\nmargins (MATLAB margin: the crossovers closest to instability)\n";
  o << "  gain margin    " << F(r.gain_margin) << " (" << F(r.gain_margin_db) << " dB)"
    << at(r.gain_margin_omega_rad_s) << "\n";
  o << "  phase margin   " << F(r.phase_margin_deg) << " deg" << at(r.phase_margin_omega_rad_s)
    << "\n";
  o << "  delay margin   " << F(r.delay_margin_s) << " s" << at(r.delay_margin_omega_rad_s) << "\n";

  o << "\nclosed loop, unity negative feedback: " << Verdict(r.closed_loop_stable) << "\n";
  const NyquistCount& n = r.nyquist;
  if (n.applied) {
    o << "  Nyquist        " << Verdict(n.stable) << ": "
      << (n.detail.empty() ? n.reason : n.detail) << "\n";
    if (!n.detail.empty() && !n.reason.empty()) o << "                 " << n.reason << "\n";
  } else {
    o << "  Nyquist        not applied: " << n.reason << "\n";
  }
  const ClosedLoopPoleCheck& cp = r.closed_loop_poles;
  if (cp.computed) {
    o << "  poles          " << Verdict(cp.stable) << " (" << cp.model << "): " << cp.rhp
      << " in the right half-plane, " << cp.on_axis << " on the j omega axis, of "
      << cp.poles.size() << "\n";
    if (!cp.reason.empty()) o << "                 " << cp.reason << "\n";
  }
  if (!r.notes.empty()) {
    o << "\nnotes\n";
    for (const auto& note : r.notes) o << "  - " << note << "\n";
  }
  return o.str();
}

nlohmann::ordered_json BodeToJson(const BodeData& b) {
  Json w = Json::array();
  Json m = Json::array();
  Json p = Json::array();
  for (std::size_t i = 0; i < b.omega_rad_s.size(); ++i) {
    w.push_back(N(b.omega_rad_s[i]));
    m.push_back(N(b.magnitude_db[i]));
    p.push_back(N(b.phase_deg[i]));
  }
  return {{"range_rad_s", {N(b.range.lo_rad_s), N(b.range.hi_rad_s)}},
          {"range_rule", b.range.rule},
          {"base_points", b.base_points},
          {"added_points", b.added_points},
          {"omega_rad_s", w},
          {"magnitude_db", m},
          {"phase_deg", p},
          {"notes", b.notes}};
}

std::string BodeCsv(const BodeData& b) {
  std::string out = "omega_rad_s,magnitude_db,phase_deg\n";
  char line[128];
  for (std::size_t i = 0; i < b.omega_rad_s.size(); ++i) {
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g\n", b.omega_rad_s[i], b.magnitude_db[i],
                  b.phase_deg[i]);
    out += line;
  }
  return out;
}

}  // namespace locus::io
