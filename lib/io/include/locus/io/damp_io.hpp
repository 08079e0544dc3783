// MATLAB's damp table of a set of poles, and its writers (`locus damp`).
//
// For each pole p (each repeated by its multiplicity), sorted by natural frequency then by
// imaginary part (MATLAB's order):
//   wn_rad_s                |p|
//   zeta                    -cos(arg p) = -Re p / |p|; MATLAB's -1 for p = 0
//   time_constant_s         1/(zeta wn) = -1/Re p (negative: an unstable pole; inf for Re p = 0)
//   damped_frequency_rad_s  |Im p|, the frequency of the oscillation
// JSON: {"poles": [{"re", "im", "wn_rad_s", "zeta", "time_constant_s",
// "damped_frequency_rad_s"}...]} (null for inf). CSV: header
// "re_1_s,im_rad_s,wn_rad_s,zeta,time_constant_s,damped_frequency_rad_s", %.17g, "inf".
#pragma once

#include <nlohmann/json.hpp>

#include <complex>
#include <string>
#include <vector>

namespace locus::io {

struct DampEntry {
  std::complex<double> pole;
  double wn_rad_s = 0.0;
  double zeta = 0.0;
  double time_constant_s = 0.0;
  double damped_frequency_rad_s = 0.0;
};

/// The table, sorted as described.
std::vector<DampEntry> DampTable(const std::vector<std::complex<double>>& poles);
nlohmann::json DampToJson(const std::vector<DampEntry>& table);
std::string DampCsv(const std::vector<DampEntry>& table);

}  // namespace locus::io
