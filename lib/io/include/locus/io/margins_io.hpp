// Writers for margin reports and Bode data: JSON, a plain-text table, CSV.
//
// Margins JSON (issue 3's schema, then extras):
//   {"delay_model": "exact" | "pade:N", "range_rad_s": [lo, hi],
//    "gain_crossovers": [{"omega_rad_s", "phase_margin_deg", "delay_margin_s"}],
//    "phase_crossovers": [{"omega_rad_s", "gain_margin", "gain_margin_db"}],
//    "gain_margin", "gain_margin_db", "phase_margin_deg", "delay_margin_s",
//    "closed_loop_stable",
//    "gain_margin_omega_rad_s", "phase_margin_omega_rad_s", "delay_margin_omega_rad_s",
//    "delay_s", "range_rule", "stability": {"nyquist": {...}, "closed_loop_poles": {...}},
//    "notes": [...]}
// An infinite margin (no crossover of that kind) and a missing frequency are null; a notes
// entry says which. closed_loop_stable is null when undecided (the notes say why).
//
// Bode CSV: the header "omega_rad_s,magnitude_db,phase_deg", then one row per point, every
// number with 17 significant digits (exactly the double).
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "locus/frequency/frequency.hpp"
#include "locus/frequency/margins.hpp"

namespace locus::io {

/// Keys in the order above (ordered_json).
nlohmann::ordered_json MarginsToJson(const MarginReport& report);
/// The report as a table for a terminal; `model` names the loop in the first line.
std::string MarginsTable(const MarginReport& report, const std::string& model);

nlohmann::ordered_json BodeToJson(const BodeData& bode);
std::string BodeCsv(const BodeData& bode);

}  // namespace locus::io
