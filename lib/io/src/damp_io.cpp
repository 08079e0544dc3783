#include "locus/io/damp_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "locus/io/io.hpp"

namespace locus::io {
namespace {

std::string Num17(double x) {
  if (!std::isfinite(x)) return Format(x);
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

}  // namespace

std::vector<DampEntry> DampTable(const std::vector<std::complex<double>>& poles) {
  std::vector<DampEntry> table;
  for (const std::complex<double>& p : poles) {
    DampEntry e;
    e.pole = p;
    e.wn_rad_s = std::abs(p);
    e.zeta = e.wn_rad_s == 0.0 ? -1.0 : -p.real() / e.wn_rad_s;
    e.time_constant_s = p.real() == 0.0 ? std::numeric_limits<double>::infinity() : -1.0 / p.real();
    e.damped_frequency_rad_s = std::abs(p.imag());
    table.push_back(e);
  }
  std::stable_sort(table.begin(), table.end(), [](const DampEntry& a, const DampEntry& b) {
    if (a.wn_rad_s != b.wn_rad_s) return a.wn_rad_s < b.wn_rad_s;
    return a.pole.imag() < b.pole.imag();
  });
  return table;
}

nlohmann::json DampToJson(const std::vector<DampEntry>& table) {
  nlohmann::json a = nlohmann::json::array();
  for (const DampEntry& e : table) {
    a.push_back({{"re", Number(e.pole.real())},
                 {"im", Number(e.pole.imag())},
                 {"wn_rad_s", Number(e.wn_rad_s)},
                 {"zeta", Number(e.zeta)},
                 {"time_constant_s", Number(e.time_constant_s)},
                 {"damped_frequency_rad_s", Number(e.damped_frequency_rad_s)}});
  }
  return {{"poles", a}};
}

std::string DampCsv(const std::vector<DampEntry>& table) {
  std::string out = "re_1_s,im_rad_s,wn_rad_s,zeta,time_constant_s,damped_frequency_rad_s\n";
  for (const DampEntry& e : table) {
    out += Num17(e.pole.real()) + "," + Num17(e.pole.imag()) + "," + Num17(e.wn_rad_s) + "," +
           Num17(e.zeta) + "," + Num17(e.time_constant_s) + "," + Num17(e.damped_frequency_rad_s) +
           "\n";
  }
  return out;
}

}  // namespace locus::io
