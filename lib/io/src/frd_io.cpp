#include "locus/io/frd_io.hpp"

#include <cmath>
#include <sstream>

#include "locus/core/format.hpp"
#include "locus/io/closed_loop_io.hpp"
#include "locus/io/margins_io.hpp"

namespace locus::io {
namespace {

std::string F(double x) {
  return Format(x, 12);
}

std::string Verdict(const std::optional<bool>& stable) {
  if (!stable.has_value()) return "undecided";
  return *stable ? "stable" : "not stable";
}

std::string At(const FrequencyPeak& p) {
  std::string s = "at " + F(p.omega_rad_s) + " rad/s";
  if (p.where == "range_low") s += " (the lowest point: the peak may lie below the data)";
  if (p.where == "range_high") s += " (the highest point: the peak may lie above the data)";
  return s;
}

}  // namespace

nlohmann::ordered_json FrdMarginsToJson(const FrequencyResponseData& data,
                                        const MarginReport& margins,
                                        const ClosedLoopFrequencyReport& closed_loop,
                                        const DiskMarginReport& disk) {
  nlohmann::ordered_json j = MarginsToJson(margins);
  AppendClosedLoopJson(closed_loop, disk, &j);
  j["method"] = "interpolated FRD";
  j["interpolation"] =
      "magnitude_db and unwrapped phase_deg linear in ln(omega) between the given points";
  nlohmann::ordered_json rhp = nullptr;
  if (data.open_loop_rhp_poles) rhp = *data.open_loop_rhp_poles;
  j["data"] = {{"name", data.name},
               {"points", data.Size()},
               {"omega_range_rad_s", {data.omega_rad_s.front(), data.omega_rad_s.back()}},
               {"open_loop_rhp_poles", rhp}};
  j["closed_loop"] = Verdict(margins.closed_loop_stable);
  j["closed_loop_reason"] = margins.nyquist.reason;
  return j;
}

std::string FrdMarginsTable(const FrequencyResponseData& data, const MarginReport& margins,
                            const ClosedLoopFrequencyReport& c, const DiskMarginReport& d) {
  std::ostringstream o;
  o << "data           " << data.Size() << " points from " << F(data.omega_rad_s.front()) << " to "
    << F(data.omega_rad_s.back()) << " rad/s; P = "
    << (data.open_loop_rhp_poles ? std::to_string(*data.open_loop_rhp_poles)
                                 : std::string("not given"))
    << "\n";
  o << "method         interpolated FRD (dB and unwrapped phase linear in ln w between points)\n";
  o << MarginsTable(margins, data.name);
  o << "\nclosed-loop frequency response on the interpolated data, S = 1/(1 + L), T = L/(1 + L)\n";
  o << "  sensitivity peak Ms    " << F(c.sensitivity.value) << " " << At(c.sensitivity) << "\n";
  o << "  complementary peak Mt  " << F(c.complementary.value) << " " << At(c.complementary)
    << "\n";
  o << "  stability margin       " << F(c.stability_margin) << " = min |1 + L(jw)| = 1/Ms\n";
  const DiskMarginValues& m = d.margin;
  o << "  disk margin (skew " << F(d.skew) << ")  alpha " << F(m.alpha);
  if (!std::isnan(d.omega_rad_s)) {
    FrequencyPeak p;
    p.omega_rad_s = d.omega_rad_s;
    p.where = d.where;
    o << " " << At(p);
  }
  o << "\n";
  o << "    gain margin          [" << F(m.gain_lo) << ", " << F(m.gain_hi) << "] = ["
    << F(m.gain_lo_db) << ", " << F(m.gain_hi_db) << "] dB\n";
  o << "    phase margin         +-" << F(m.phase_deg) << " deg\n";
  o << "  notes\n";
  for (const std::string& n : c.notes) o << "  - " << n << "\n";
  for (const std::string& n : d.notes) o << "  - " << n << "\n";
  return o.str();
}

}  // namespace locus::io
