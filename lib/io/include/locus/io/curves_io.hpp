// Writers for Nyquist and Nichols data (locus/frequency/frequency_curves.hpp): JSON and CSV.
//
// Nyquist JSON: {"range_rad_s": [lo, hi], "range_rule", "base_points", "added_points",
//   "points": [{"omega_rad_s", "real", "imag"}], "notes"}; CSV header "omega_rad_s,real,imag".
// Nichols JSON: {"range_rad_s": [lo, hi], "range_rule", "base_points", "added_points",
//   "points": [{"omega_rad_s", "phase_deg", "magnitude_db"}], "notes"}; CSV header
//   "omega_rad_s,phase_deg,magnitude_db". real and imag are the dimensionless parts of L(j w).
// Every CSV number has 17 significant digits (exactly the double); a non-finite value is "inf",
// "-inf" or "nan" in CSV and null in JSON.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "locus/frequency/frequency.hpp"
#include "locus/frequency/frequency_curves.hpp"

namespace locus::io {

nlohmann::ordered_json NyquistToJson(const NyquistData& nyquist);
std::string NyquistCsv(const NyquistData& nyquist);

nlohmann::ordered_json NicholsToJson(const BodeData& nichols);
std::string NicholsCsv(const BodeData& nichols);

}  // namespace locus::io
