// Writers for parameter sweeps (locus/study/study.hpp): CSV and JSON, as `locus sweep` writes
// them, and the merge of shard outputs into the output of the unsharded run (`locus merge`).
//
// CSV: the header of the parameter columns (SweepResult::parameter_columns, the unit in the name:
// "T1_s"), the measure columns (SweepResult::measure_columns), "point" and "error", then one line
// per point in grid order. Numbers as %.17g (exactly the double), "inf"/"-inf", empty for NaN
// (a missing value); boolean columns (study::IsBooleanColumn: closed_loop_stable) true/false;
// the error empty when the point has none, quoted when it holds a comma or a quote (a quote
// doubled; newlines become spaces).
//
// JSON (2-space indent, keys in this order, then a newline): {"scenario" (the MODEL as given),
// "delay_model" ("exact" | "pade:N"), "fixed": {name: value}, "parameters": [{"name", "column",
// "start", "stop", "count", "spacing": "lin" | "log"}], "measures" (as listed), "columns" (the
// measure columns), "grid_points" (of the whole grid), "shard": {"index", "count",
// "first_point", "end_point"} (the points [first_point, end_point) of the grid), "rows":
// [{"point", "parameters": {column: value}, "values": {column: value}, "error" (null when
// none)}]}. A non-finite number (an infinite margin, a missing value) is null, as in margins
// JSON; a boolean column's value is true/false.
#pragma once

#include <string>
#include <vector>

#include "locus/study/study.hpp"

namespace locus::io {

/// The CSV above.
std::string SweepToCsv(const study::SweepResult& result);
/// The JSON above, as text.
std::string SweepToJson(const study::SweepResult& result);

/// Joins shard outputs (all CSV or all JSON, as SweepToCsv/SweepToJson wrote them) into the
/// output of the unsharded run: identical headers (CSV) or metadata (JSON), rows ordered by
/// point, no point twice, no gap (JSON: every one of grid_points; CSV: 0 .. the largest point);
/// the JSON's "shard" becomes {"index": 1, "count": 1, "first_point": 0, "end_point":
/// grid_points}. `names` name the inputs in messages. Throws InputError.
std::string MergeSweepOutputs(const std::vector<std::string>& contents,
                              const std::vector<std::string>& names);

}  // namespace locus::io
