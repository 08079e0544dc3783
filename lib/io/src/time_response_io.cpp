#include "locus/io/time_response_io.hpp"

#include <cmath>
#include <cstdio>

#include "locus/io/io.hpp"

namespace locus::io {
namespace {

std::string Num17(double x) {
  if (!std::isfinite(x)) return Format(x);
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

nlohmann::json Numbers(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double x : v) a.push_back(Number(x));
  return a;
}

}  // namespace

nlohmann::json StepInfoToJson(const sim::StepInfo& info, bool full) {
  nlohmann::json j = {{"peak", Number(info.peak)},
                      {"peak_time_s", Number(info.peak_time_s)},
                      {"steady_state", Number(info.steady_state)}};
  if (full) {
    j["rise_time_s"] = Number(info.rise_time_s);
    j["settling_time_s"] = Number(info.settling_time_s);
    j["overshoot_pct"] = Number(info.overshoot_pct);
    j["undershoot_pct"] = Number(info.undershoot_pct);
  }
  return j;
}

nlohmann::json TimeResponseToJson(const sim::TimeResponse& r, const TimeResponseLabel& label) {
  nlohmann::json j = {{"kind", label.kind},
                      {"model", label.model},
                      {"closed_loop", label.closed_loop},
                      {"gain_name", label.gain_name},
                      {"gain", Number(label.gain)},
                      {"step_s", Number(r.step_s)},
                      {"delay_steps", r.delay_steps},
                      {"history_levels", r.history_levels},
                      {"method", r.method},
                      {"notes", r.notes},
                      {"time_s", Numbers(r.time_s)},
                      {"response", Numbers(r.response)}};
  if (label.kind == "lsim") {
    j["input"] = Numbers(r.input);
  } else {
    j["info"] = StepInfoToJson(r.info, label.kind == "step");
  }
  return j;
}

std::string TimeResponseCsv(const sim::TimeResponse& r, bool with_input) {
  std::string out = with_input ? "time_s,u,response\n" : "time_s,response\n";
  for (std::size_t i = 0; i < r.time_s.size(); ++i) {
    out += Num17(r.time_s[i]);
    if (with_input) out += "," + Num17(i < r.input.size() ? r.input[i] : 0.0);
    out += "," + Num17(r.response[i]) + "\n";
  }
  return out;
}

}  // namespace locus::io
