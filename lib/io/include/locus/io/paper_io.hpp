// The summary of the paper study (locus/paper/paper_study.hpp) as JSON: the body of the
// summary.json that `locus paper` writes (the command adds "files" and "time_histories"), and
// what the Python package's locus.paper.reproduce returns. Every number of the study; complex
// numbers as {"re", "im"}; NaN and infinities as null. Keys: "paper", "fig7_vehicle_gain_K_v",
// "fig11", "fig12", "instability", "ap1", "rate_control", "fig10", "table2", "fig13", "claims"
// (README, `locus paper`, lists what each holds).
#pragma once

#include <nlohmann/json.hpp>

#include "locus/paper/paper_study.hpp"

namespace locus::io {

nlohmann::ordered_json PaperSummaryToJson(const pilot::PaperStudy& study);

}  // namespace locus::io
