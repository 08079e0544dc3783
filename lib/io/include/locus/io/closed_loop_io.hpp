// Writers for the closed-loop frequency quantities (locus/frequency/closed_loop.hpp) and disk
// margins (locus/frequency/disk_margins.hpp): JSON, a plain-text table, CSV.
//
// Added to the margins JSON (AppendClosedLoopJson), after its keys:
//   "sensitivity_peak": {"ms", "omega_rad_s", "where", "converged"},
//   "complementary_peak": {"mt", "omega_rad_s", "where", "converged"},
//   "stability_margin": {"value", "omega_rad_s"}      (min |1 + L(jw)| = 1/Ms),
//   "bandwidth_rad_s", "bandwidth_rule",
//   "dc_gain": {"open_loop", "closed_loop"}           (L(0), T(0)),
//   "disk_margin": {"alpha", "gain_margin": [lo, hi], "gain_margin_db": [lo, hi],
//                   "phase_margin_deg", "omega_rad_s", "skew", "where", "converged"},
// and their notes appended to "notes". omega_rad_s is 0 for a peak at DC and null for one at
// w -> inf ("where" says which), or for the disk margin of an unstable closed loop. Non-finite
// numbers are null: an infinite upper gain margin, L(0) of a loop with a pole at s = 0 (a note
// says so), an undefined bandwidth.
//
// `locus diskmargin` JSON (DiskMarginCurveToJson): {"skew", "range_rad_s", "range_rule",
//   "disk_margin": {...as above}, "closed_loop_stable", "curve": {"omega_rad_s": [...],
//   "alpha": [...], "gain_margin_lo": [...], "gain_margin_hi": [...], "gain_margin_lo_db": [...],
//   "gain_margin_hi_db": [...], "phase_margin_deg": [...]}, "notes"}.
// CSV (DiskMarginCsv): omega_rad_s,alpha,gain_margin_lo,gain_margin_hi,gain_margin_lo_db,
//   gain_margin_hi_db,phase_margin_deg, 17 significant digits; inf as "inf".
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

#include "locus/frequency/closed_loop.hpp"
#include "locus/frequency/disk_margins.hpp"

namespace locus::io {

/// The MATLAB bandwidth convention, in words (the "bandwidth_rule").
std::string BandwidthRule();

nlohmann::ordered_json DiskMarginToJson(const DiskMarginReport& disk);
/// Adds the keys above to a margins JSON object (io::MarginsToJson) and the notes to its "notes".
void AppendClosedLoopJson(const ClosedLoopFrequencyReport& closed_loop,
                          const DiskMarginReport& disk, nlohmann::ordered_json* margins_json);
/// The closed-loop section of the margins table, with its notes.
std::string ClosedLoopTable(const ClosedLoopFrequencyReport& closed_loop,
                            const DiskMarginReport& disk);

nlohmann::ordered_json DiskMarginCurveToJson(const DiskMarginReport& disk);
std::string DiskMarginCsv(const DiskMarginReport& disk);
/// The summary `locus diskmargin` prints: the disk margin (the minimum of alpha(w), refined), then
/// the curve at the first grid point of every 1/per_decade decade (and the last point).
std::string DiskMarginTable(const DiskMarginReport& disk, const std::string& model,
                            int per_decade = 2);

}  // namespace locus::io
