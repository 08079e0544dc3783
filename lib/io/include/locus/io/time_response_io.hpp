// Writers for time responses (locus/sim/time_response.hpp): `locus step`, `impulse`, `lsim`.
//
// JSON (keys sorted): {"kind" ("step", "impulse" or "lsim"), "closed_loop", "gain", "gain_name",
// "model", "step_s", "delay_steps", "history_levels", "method", "notes", "time_s": [...],
// "response": [...], "input": [...] (lsim only), "info": {...} (step and impulse)}. info, as
// MATLAB's stepinfo (definitions in time_response.hpp): step: "rise_time_s", "settling_time_s",
// "overshoot_pct", "undershoot_pct", "peak", "peak_time_s", "steady_state"; impulse: "peak",
// "peak_time_s", "steady_state". null where undefined (no steady state, not settled in the run).
// Numbers as the shortest text that reads back as the same double.
//
// CSV: header "time_s,response" (lsim: "time_s,u,response"), one row per sample, %.17g.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "locus/sim/time_response.hpp"

namespace locus::io {

/// What the response is of, for the JSON.
struct TimeResponseLabel {
  std::string kind{};  ///< "step", "impulse", "lsim"
  std::string model{};
  bool closed_loop = false;
  std::string gain_name = "K";
  double gain = 1.0;
};

nlohmann::json TimeResponseToJson(const sim::TimeResponse& response,
                                  const TimeResponseLabel& label);
std::string TimeResponseCsv(const sim::TimeResponse& response, bool with_input);
/// The info object alone (as in the JSON).
nlohmann::json StepInfoToJson(const sim::StepInfo& info, bool full);

}  // namespace locus::io
