#include "locus/io/root_locus_io.hpp"

#include <cstdio>

#include "locus/io/io.hpp"

namespace locus::io {

const char* BranchEndKindName(BranchEnd::Kind k) {
  switch (k) {
    case BranchEnd::Kind::kZero:
      return "zero";
    case BranchEnd::Kind::kAsymptote:
      return "asymptote";
    case BranchEnd::Kind::kInfinity:
      return "infinity";
    case BranchEnd::Kind::kStationary:
      return "stationary";
    case BranchEnd::Kind::kStopped:
      return "stopped";
    case BranchEnd::Kind::kBoundary:
      return "boundary";
    case BranchEnd::Kind::kOpen:
      break;
  }
  return "open";
}

nlohmann::json JwCrossingsToJson(const std::vector<JwCrossing>& crossings) {
  auto out = nlohmann::json::array();
  for (const JwCrossing& x : crossings)
    out.push_back({{"omega_rad_s", Number(x.omega_rad_s)}, {"gain", Number(x.gain)}});
  return out;
}

nlohmann::json LocusPointsToJson(const std::vector<std::vector<LocusPoint>>& branches) {
  auto out = nlohmann::json::array();
  for (const auto& b : branches) {
    auto pts = nlohmann::json::array();
    for (const LocusPoint& p : b)
      pts.push_back(
          {{"gain", Number(p.gain)}, {"re", Number(p.s.real())}, {"im", Number(p.s.imag())}});
    out.push_back(std::move(pts));
  }
  return out;
}

nlohmann::json RootLocusToJson(const RootLocusResult& r, const ModelSource& model,
                               const TransferFunction& traced, int pade_order,
                               const std::optional<std::vector<JwCrossing>>& exact_delay_crossings,
                               const std::optional<GainAtPoint>& at_point) {
  nlohmann::json j;
  j["model"] = model.name;
  j["gain_name"] = model.gain_name;
  j["nominal_gain"] = Number(model.nominal_gain);
  j["loop"] = traced.ToString();
  j["delay_s"] = Number(model.loop.Delay());
  j["pade_order"] = pade_order > 0 ? nlohmann::json(pade_order) : nlohmann::json(nullptr);
  j["negative"] = r.negative;
  // An automatic upper end means nothing when the branches were not traced.
  const bool open_range = !r.diagnostics.traced && r.diagnostics.gain_max_automatic;
  j["gain_range"] = {{"min", Number(r.diagnostics.gain_min)},
                     {"max", open_range ? nlohmann::json(nullptr) : Number(r.diagnostics.gain_max)},
                     {"automatic", r.diagnostics.gain_max_automatic}};
  j["poles"] = ToJson(r.poles);
  j["zeros"] = ToJson(r.zeros);
  j["asymptotes"] = {{"centroid", r.asymptotes.centroid ? Number(*r.asymptotes.centroid)
                                                        : nlohmann::json(nullptr)},
                     {"angles_deg", r.asymptotes.angles_deg}};
  j["breakaway"] = nlohmann::json::array();
  for (const BreakawayPoint& b : r.breakaway)
    j["breakaway"].push_back(
        {{"s", ToJson(b.s)}, {"gain", Number(b.gain)}, {"multiplicity", b.multiplicity}});
  j["departure"] = nlohmann::json::array();
  for (const DepartureAngle& d : r.departure)
    j["departure"].push_back({{"pole", ToJson(d.pole)}, {"angle_deg", Number(d.angle_deg)}});
  j["arrival"] = nlohmann::json::array();
  for (const ArrivalAngle& a : r.arrival)
    j["arrival"].push_back({{"zero", ToJson(a.zero)}, {"angle_deg", Number(a.angle_deg)}});
  j["jw_crossings"] = JwCrossingsToJson(r.jw_crossings);
  if (exact_delay_crossings)
    j["exact_delay_jw_crossings"] = JwCrossingsToJson(*exact_delay_crossings);
  j["branches"] = LocusPointsToJson(r.branches);
  j["gain_marks"] = LocusPointsToJson(r.gain_marks);
  j["branch_ends"] = nlohmann::json::array();
  for (const BranchEnd& e : r.branch_ends) {
    nlohmann::json end = {{"kind", BranchEndKindName(e.kind)}};
    if (e.kind == BranchEnd::Kind::kZero || e.kind == BranchEnd::Kind::kStationary)
      end["at"] = ToJson(e.target);
    if (e.kind == BranchEnd::Kind::kAsymptote) end["angle_deg"] = Number(e.angle_deg);
    j["branch_ends"].push_back(end);
  }
  j["at_gain"] = r.at_gain ? nlohmann::json{{"gain", Number(r.at_gain->gain)},
                                            {"poles", ToJson(r.at_gain->poles)}}
                           : nlohmann::json(nullptr);
  if (at_point) {
    j["at_point"] = {{"s", ToJson(at_point->s)},
                     {"gain", Number(at_point->gain)},
                     {"gain_imag", Number(at_point->gain_imag + 0.0)},
                     {"on_locus", at_point->on_locus}};
  }
  const RootLocusDiagnostics& d = r.diagnostics;
  j["diagnostics"] = {{"traced", d.traced},
                      {"why_not_traced", d.why_not_traced},
                      {"complete", d.complete},
                      {"why_incomplete", d.why_incomplete},
                      {"work", d.work},
                      {"points", d.points},
                      {"collinear_dropped", d.collinear_dropped},
                      {"steps_accepted", d.steps_accepted},
                      {"steps_rejected", d.steps_rejected},
                      {"checkpoints", d.checkpoints},
                      {"certified", d.certified},
                      {"resolves", d.resolves},
                      {"jumps_detected", d.jumps_detected},
                      {"jumps_repaired", d.jumps_repaired},
                      {"discontinuities", d.discontinuities},
                      {"max_match_distance", Number(d.max_match_distance)},
                      {"max_residual", Number(d.max_residual)},
                      {"rounding_limited", d.rounding_limited},
                      {"cancelled", ToJson(d.cancelled)},
                      {"notes", d.notes}};
  j["assumptions"] = model.assumptions;
  return j;
}

std::string RootLocusCsv(const RootLocusResult& r) {
  std::string out = "branch,gain,re,im\n";
  char line[128];
  for (std::size_t b = 0; b < r.branches.size(); ++b) {
    for (const LocusPoint& p : r.branches[b]) {
      std::snprintf(line, sizeof line, "%zu,%.17g,%.17g,%.17g\n", b, p.gain, p.s.real(),
                    p.s.imag());
      out += line;
    }
  }
  return out;
}

}  // namespace locus::io
