#include "locus/io/closed_loop_io.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "locus/core/format.hpp"

namespace locus::io {
namespace {

using Json = nlohmann::ordered_json;

Json N(double x) {
  if (!std::isfinite(x)) return nullptr;
  return x;
}

std::string F(double x) {
  return Format(x, 12);
}

std::string Csv(double x) {
  if (!std::isfinite(x)) return Format(x);
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

Json Peak(const FrequencyPeak& p, const char* name) {
  return {{name, N(p.value)},
          {"omega_rad_s", N(p.omega_rad_s)},
          {"where", p.where},
          {"converged", p.converged}};
}

std::string At(const FrequencyPeak& p) {
  if (p.where == "dc") return "at w = 0 (DC)";
  if (p.where == "infinity") return "as w -> inf";
  std::string s = "at " + F(p.omega_rad_s) + " rad/s";
  if (p.where == "range_low") s += " (bottom of the range)";
  if (p.where == "range_high") s += " (top of the range)";
  if (!p.converged) s += " (not converged)";
  return s;
}

std::string DiskAt(const DiskMarginReport& d) {
  if (std::isnan(d.omega_rad_s)) return "";
  FrequencyPeak p;
  p.omega_rad_s = d.omega_rad_s;
  p.where = d.where;
  p.converged = d.converged;
  return " " + At(p);
}

}  // namespace

std::string BandwidthRule() {
  return "MATLAB bandwidth: the first frequency where |T(jw)| drops below |T(0)| 10^(-3/20)";
}

nlohmann::ordered_json DiskMarginToJson(const DiskMarginReport& d) {
  const DiskMarginValues& m = d.margin;
  return {{"alpha", N(m.alpha)},
          {"gain_margin", {N(m.gain_lo), N(m.gain_hi)}},
          {"gain_margin_db", {N(m.gain_lo_db), N(m.gain_hi_db)}},
          {"phase_margin_deg", N(m.phase_deg)},
          {"omega_rad_s", N(d.omega_rad_s)},
          {"skew", N(d.skew)},
          {"where", d.where},
          {"converged", d.converged}};
}

void AppendClosedLoopJson(const ClosedLoopFrequencyReport& c, const DiskMarginReport& d,
                          nlohmann::ordered_json* j) {
  Json& out = *j;
  out["sensitivity_peak"] = Peak(c.sensitivity, "ms");
  out["complementary_peak"] = Peak(c.complementary, "mt");
  out["stability_margin"] = {{"value", N(c.stability_margin)},
                             {"omega_rad_s", N(c.stability_margin_omega_rad_s)}};
  out["bandwidth_rad_s"] = N(c.bandwidth_rad_s);
  out["bandwidth_rule"] = BandwidthRule();
  out["dc_gain"] = {{"open_loop", N(c.dc_gain_open_loop)},
                    {"closed_loop", N(c.dc_gain_closed_loop)}};
  out["disk_margin"] = DiskMarginToJson(d);
  Json& notes = out["notes"];
  if (!notes.is_array()) notes = Json::array();
  if (std::isinf(c.dc_gain_open_loop)) {
    notes.push_back("dc_gain.open_loop is null: L(0) is infinite (a pole at s = 0)");
  }
  for (const std::string& n : c.notes) notes.push_back(n);
  for (const std::string& n : d.notes) notes.push_back(n);
}

std::string ClosedLoopTable(const ClosedLoopFrequencyReport& c, const DiskMarginReport& d) {
  std::ostringstream o;
  o << "\nclosed-loop frequency response, S = 1/(1 + L), T = L/(1 + L)\n";
  o << "  sensitivity peak Ms    " << F(c.sensitivity.value) << " " << At(c.sensitivity) << "\n";
  o << "  complementary peak Mt  " << F(c.complementary.value) << " " << At(c.complementary)
    << "\n";
  o << "  stability margin       " << F(c.stability_margin) << " = min |1 + L(jw)| = 1/Ms\n";
  o << "  bandwidth              ";
  if (std::isnan(c.bandwidth_rad_s)) {
    o << "not defined\n";
  } else {
    o << F(c.bandwidth_rad_s) << " rad/s (-3 dB of |T| relative to |T(0)|)\n";
  }
  o << "  DC gain                L(0) = " << F(c.dc_gain_open_loop)
    << ", T(0) = " << F(c.dc_gain_closed_loop) << "\n";
  const DiskMarginValues& m = d.margin;
  o << "  disk margin (skew " << F(d.skew) << ")  alpha " << F(m.alpha) << DiskAt(d) << "\n";
  o << "    gain margin          [" << F(m.gain_lo) << ", " << F(m.gain_hi) << "] = ["
    << F(m.gain_lo_db) << ", " << F(m.gain_hi_db) << "] dB\n";
  o << "    phase margin         +-" << F(m.phase_deg) << " deg\n";
  if (!c.notes.empty() || !d.notes.empty()) {
    o << "  notes\n";
    for (const std::string& n : c.notes) o << "  - " << n << "\n";
    for (const std::string& n : d.notes) o << "  - " << n << "\n";
  }
  return o.str();
}

nlohmann::ordered_json DiskMarginCurveToJson(const DiskMarginReport& d) {
  Json w = Json::array(), a = Json::array(), lo = Json::array(), hi = Json::array(),
       lo_db = Json::array(), hi_db = Json::array(), pm = Json::array();
  for (std::size_t i = 0; i < d.curve.size(); ++i) {
    const DiskMarginValues& v = d.curve[i];
    w.push_back(N(d.curve_omega_rad_s[i]));
    a.push_back(N(v.alpha));
    lo.push_back(N(v.gain_lo));
    hi.push_back(N(v.gain_hi));
    lo_db.push_back(N(v.gain_lo_db));
    hi_db.push_back(N(v.gain_hi_db));
    pm.push_back(N(v.phase_deg));
  }
  Json stable = nullptr;
  if (d.closed_loop_stable.has_value()) stable = *d.closed_loop_stable;
  return {{"skew", N(d.skew)},
          {"range_rad_s", {N(d.range.lo_rad_s), N(d.range.hi_rad_s)}},
          {"range_rule", d.range.rule},
          {"disk_margin", DiskMarginToJson(d)},
          {"closed_loop_stable", stable},
          {"curve",
           {{"omega_rad_s", w},
            {"alpha", a},
            {"gain_margin_lo", lo},
            {"gain_margin_hi", hi},
            {"gain_margin_lo_db", lo_db},
            {"gain_margin_hi_db", hi_db},
            {"phase_margin_deg", pm}}},
          {"notes", d.notes}};
}

std::string DiskMarginCsv(const DiskMarginReport& d) {
  std::string out =
      "omega_rad_s,alpha,gain_margin_lo,gain_margin_hi,gain_margin_lo_db,gain_margin_hi_db,"
      "phase_margin_deg\n";
  for (std::size_t i = 0; i < d.curve.size(); ++i) {
    const DiskMarginValues& v = d.curve[i];
    out += Csv(d.curve_omega_rad_s[i]) + "," + Csv(v.alpha) + "," + Csv(v.gain_lo) + "," +
           Csv(v.gain_hi) + "," + Csv(v.gain_lo_db) + "," + Csv(v.gain_hi_db) + "," +
           Csv(v.phase_deg) + "\n";
  }
  return out;
}

std::string DiskMarginTable(const DiskMarginReport& d, const std::string& model, int per_decade) {
  std::ostringstream o;
  const DiskMarginValues& m = d.margin;
  o << "disk margin of " << model << ", skew " << F(d.skew) << "\n";
  o << "  alpha          " << F(m.alpha) << DiskAt(d) << "\n";
  o << "  gain margin    [" << F(m.gain_lo) << ", " << F(m.gain_hi) << "] = [" << F(m.gain_lo_db)
    << ", " << F(m.gain_hi_db) << "] dB\n";
  o << "  phase margin   +-" << F(m.phase_deg) << " deg\n";
  o << "  closed loop    "
    << (!d.closed_loop_stable.has_value() ? "UNDECIDED"
                                          : (*d.closed_loop_stable ? "STABLE" : "NOT STABLE"))
    << "\n";
  o << "\nalpha(w) = 1/|S(jw) + (skew - 1)/2|, " << d.curve.size() << " points from "
    << F(d.range.lo_rad_s) << " to " << F(d.range.hi_rad_s) << " rad/s; shown " << per_decade
    << " per decade\n";
  // The gain-margin column holds "[-lo, hi]" of two 12-digit numbers (up to 33 characters).
  o << "  omega_rad_s         alpha               gain_margin_db                    "
       "phase_margin_deg\n";
  if (!d.curve.empty()) {
    const double lo = std::log10(d.curve_omega_rad_s.front());
    std::size_t last = d.curve.size();
    for (std::size_t i = 0; i < d.curve.size(); ++i) {
      const double k = std::floor((std::log10(d.curve_omega_rad_s[i]) - lo) * per_decade + 1e-9);
      const std::size_t slot = static_cast<std::size_t>(k);
      if (i != 0 && slot == last && i + 1 != d.curve.size()) continue;
      last = slot;
      const DiskMarginValues& v = d.curve[i];
      std::string gm = "[" + F(v.gain_lo_db) + ", " + F(v.gain_hi_db) + "]";
      char line[200];
      std::snprintf(line, sizeof line, "  %-20s%-20s%-34s%s\n", F(d.curve_omega_rad_s[i]).c_str(),
                    F(v.alpha).c_str(), gm.c_str(), F(v.phase_deg).c_str());
      o << line;
    }
  }
  if (!d.notes.empty()) {
    o << "\nnotes\n";
    for (const std::string& n : d.notes) o << "  - " << n << "\n";
  }
  return o.str();
}

}  // namespace locus::io
