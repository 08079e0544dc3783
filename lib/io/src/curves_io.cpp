#include "locus/io/curves_io.hpp"

#include <cmath>
#include <cstdio>

#include "locus/io/io.hpp"

namespace locus::io {
namespace {

using Json = nlohmann::ordered_json;

Json N(double x) {
  if (!std::isfinite(x)) return nullptr;
  return x;
}

Json Header(const FrequencyRange& range, int base, int added) {
  return {{"range_rad_s", {N(range.lo_rad_s), N(range.hi_rad_s)}},
          {"range_rule", range.rule},
          {"base_points", base},
          {"added_points", added}};
}

std::string Row(double a, double b, double c) {
  char line[128];
  const auto cell = [](double x, char* buf, std::size_t n) {
    if (std::isfinite(x)) {
      std::snprintf(buf, n, "%.17g", x);
    } else {
      std::snprintf(buf, n, "%s", Format(x).c_str());
    }
  };
  char x[40], y[40], z[40];
  cell(a, x, sizeof x);
  cell(b, y, sizeof y);
  cell(c, z, sizeof z);
  std::snprintf(line, sizeof line, "%s,%s,%s\n", x, y, z);
  return line;
}

}  // namespace

nlohmann::ordered_json NyquistToJson(const NyquistData& d) {
  Json j = Header(d.range, d.base_points, d.added_points);
  Json points = Json::array();
  for (std::size_t i = 0; i < d.omega_rad_s.size(); ++i) {
    points.push_back(
        {{"omega_rad_s", N(d.omega_rad_s[i])}, {"real", N(d.real[i])}, {"imag", N(d.imag[i])}});
  }
  j["points"] = std::move(points);
  j["notes"] = d.notes;
  return j;
}

std::string NyquistCsv(const NyquistData& d) {
  std::string out = "omega_rad_s,real,imag\n";
  for (std::size_t i = 0; i < d.omega_rad_s.size(); ++i)
    out += Row(d.omega_rad_s[i], d.real[i], d.imag[i]);
  return out;
}

nlohmann::ordered_json NicholsToJson(const BodeData& d) {
  Json j = Header(d.range, d.base_points, d.added_points);
  Json points = Json::array();
  for (std::size_t i = 0; i < d.omega_rad_s.size(); ++i) {
    points.push_back({{"omega_rad_s", N(d.omega_rad_s[i])},
                      {"phase_deg", N(d.phase_deg[i])},
                      {"magnitude_db", N(d.magnitude_db[i])}});
  }
  j["points"] = std::move(points);
  j["notes"] = d.notes;
  return j;
}

std::string NicholsCsv(const BodeData& d) {
  std::string out = "omega_rad_s,phase_deg,magnitude_db\n";
  for (std::size_t i = 0; i < d.omega_rad_s.size(); ++i)
    out += Row(d.omega_rad_s[i], d.phase_deg[i], d.magnitude_db[i]);
  return out;
}

}  // namespace locus::io
