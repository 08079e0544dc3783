// Writers for the margins of frequency-response data (locus/frequency/frd.hpp): `locus margins
// FILE.csv` as JSON and as a table.
//
// JSON: the margins JSON of margins_io.hpp (delay_model "data", delay_s 0) with the closed-loop
// keys of closed_loop_io.hpp (bandwidth_rad_s and dc_gain null: not from data), then
//   "method": "interpolated FRD",
//   "interpolation": "magnitude_db and unwrapped phase_deg linear in ln(omega) between the given
//                     points",
//   "data": {"name", "points", "omega_range_rad_s": [first, last],
//            "open_loop_rhp_poles": P or null},
//   "closed_loop": "stable" | "not stable" | "undecided",
//   "closed_loop_reason": why it is undecided or not stable ("" when stable).
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "locus/frequency/closed_loop.hpp"
#include "locus/frequency/disk_margins.hpp"
#include "locus/frequency/frd.hpp"
#include "locus/frequency/margins.hpp"

namespace locus::io {

nlohmann::ordered_json FrdMarginsToJson(const FrequencyResponseData& data,
                                        const MarginReport& margins,
                                        const ClosedLoopFrequencyReport& closed_loop,
                                        const DiskMarginReport& disk);
/// MarginsTable, then the data and method lines and the closed-loop peaks (no bandwidth or DC
/// gain: the data do not reach w = 0).
std::string FrdMarginsTable(const FrequencyResponseData& data, const MarginReport& margins,
                            const ClosedLoopFrequencyReport& closed_loop,
                            const DiskMarginReport& disk);

}  // namespace locus::io
