// Writers for the root locus (locus/rootlocus/root_locus.hpp): JSON and CSV, as `locus rlocus`
// prints them.
//
// JSON (nlohmann::json, keys sorted): {"model", "gain_name", "nominal_gain", "loop" (G as traced,
// TransferFunction::ToString), "delay_s" (the model's delay, s), "pade_order" (N of the [N/N]
// approximant traced in place of the delay; null when none), "negative",
// "gain_range": {"min", "max" (null when automatic and nothing was traced), "automatic"},
// "poles", "zeros" (repeated by multiplicity), "asymptotes": {"centroid" (null without
// asymptotes), "angles_deg"}, "breakaway": [{"s", "gain", "multiplicity"}],
// "departure": [{"pole", "angle_deg"}], "arrival": [{"zero", "angle_deg"}],
// "jw_crossings": [{"omega_rad_s", "gain"}], "exact_delay_jw_crossings" (only when given),
// "branches": [[{"gain", "re", "im"}, ...], ...], "gain_marks" (the same form: each branch at
// |K| = 10^n), "branch_ends": [{"kind": "zero" | "asymptote" | "infinity" | "stationary" |
// "open" | "stopped", "at" (zero, stationary), "angle_deg" (asymptote)}],
// "at_gain": {"gain", "poles"} or null, "at_point": {"s", "gain", "gain_imag", "on_locus"} (only
// when given), "diagnostics": {the RootLocusDiagnostics counters and flags, "max_match_distance",
// "max_residual", "rounding_limited", "cancelled", "notes"}, "assumptions"}. Complex numbers are
// {"re", "im"} (re in 1/s, im in rad/s), gains are the signed K of 1 + K G = 0, angles in
// degrees; a non-finite number is null.
//
// CSV: the header "branch,gain,re,im", then one row per traced point of every branch (branch
// index from 0, the signed gain, re in 1/s, im in rad/s), every number as %.17g (exactly the
// double).
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "locus/core/transfer_function.hpp"
#include "locus/rootlocus/delay_root_locus.hpp"
#include "locus/rootlocus/root_locus.hpp"
#include "locus/scenario/model_source.hpp"

namespace locus::io {

/// [{"omega_rad_s", "gain"}, ...]
/// The name of a branch end's kind as the JSON, the CSV and the Python package spell it: "zero",
/// "asymptote", "infinity", "stationary", "stopped", "boundary" or "open".
const char* BranchEndKindName(BranchEnd::Kind k);

nlohmann::json JwCrossingsToJson(const std::vector<JwCrossing>& crossings);
/// [[{"gain", "re", "im"}, ...], ...]: one array per branch.
nlohmann::json LocusPointsToJson(const std::vector<std::vector<LocusPoint>>& branches);

/// The JSON above. `model` gives "model", "gain_name", "nominal_gain", "delay_s" (its loop's
/// delay) and "assumptions"; `traced` is the G that was traced ("loop"); `pade_order` > 0 when a
/// Pade approximant replaced the delay; `exact_delay_crossings` are the exact j omega crossings
/// of a delay loop (JwCrossings); `at_point` is GainForPoint's answer for a requested point.
nlohmann::json RootLocusToJson(
    const RootLocusResult& result, const ModelSource& model, const TransferFunction& traced,
    int pade_order = 0,
    const std::optional<std::vector<JwCrossing>>& exact_delay_crossings = std::nullopt,
    const std::optional<GainAtPoint>& at_point = std::nullopt);

/// The CSV above.
std::string RootLocusCsv(const RootLocusResult& result);

/// The exact-delay locus (locus/rootlocus/delay_root_locus.hpp): the JSON above of
/// result.locus (with "pade_order" null), plus "delay_model": "exact", "window": {"re_min",
/// "re_max", "im_min", "im_max", "automatic"}, "boundary_crossings": [{"s", "gain", "edge",
/// "entering"}] (every crossing of the boundary in the range), per branch "branch_starts":
/// [{"kind": "pole" | "boundary" | "gain_min", "s", "gain", "edge" (boundary)}] and, in each
/// "branch_ends" entry of kind "boundary", "boundary": {"s", "gain", "edge"} where it leaves the
/// window ("edge": "bottom" | "right" | "top" | "left"); "at_gain" gains "certified" (the list is
/// every root in the window, by the boundary count). `pade` (with its order), when given, is the
/// Pade locus traced beside it: "compare_pade": {"pade_order", "loop", "jw_crossings",
/// "branches", "branch_ends"}.
nlohmann::json DelayRootLocusToJson(const DelayRootLocusResult& result, const ModelSource& model,
                                    const TransferFunction& traced,
                                    const std::optional<GainAtPoint>& at_point = std::nullopt,
                                    const RootLocusResult* pade = nullptr, int pade_order = 0,
                                    const TransferFunction* pade_traced = nullptr);

}  // namespace locus::io
