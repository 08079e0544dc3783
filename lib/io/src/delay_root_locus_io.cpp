// The JSON of the exact-delay root locus (root_locus_io.hpp).
#include "locus/io/io.hpp"
#include "locus/io/root_locus_io.hpp"

namespace locus::io {
namespace {

nlohmann::json CrossingToJson(const WindowCrossing& c) {
  return {{"s", ToJson(c.s)}, {"gain", Number(c.gain)}, {"edge", WindowEdgeName(c.edge)}};
}

}  // namespace

nlohmann::json DelayRootLocusToJson(const DelayRootLocusResult& r, const ModelSource& model,
                                    const TransferFunction& traced,
                                    const std::optional<GainAtPoint>& at_point,
                                    const RootLocusResult* pade, int pade_order,
                                    const TransferFunction* pade_traced) {
  nlohmann::json j = RootLocusToJson(r.locus, model, traced, 0, std::nullopt, at_point);
  j["delay_model"] = "exact";
  j["window"] = {{"re_min", Number(r.window.re_min)},
                 {"re_max", Number(r.window.re_max)},
                 {"im_min", Number(r.window.im_min)},
                 {"im_max", Number(r.window.im_max)},
                 {"automatic", r.window_automatic}};
  j["boundary_crossings"] = nlohmann::json::array();
  for (const WindowCrossing& c : r.crossings) {
    nlohmann::json x = CrossingToJson(c);
    x["entering"] = c.entering;
    j["boundary_crossings"].push_back(x);
  }
  j["branch_starts"] = nlohmann::json::array();
  for (std::size_t i = 0; i < r.locus.branches.size(); ++i) {
    const LocusPoint& first = r.locus.branches[i].front();
    nlohmann::json start = {{"s", ToJson(first.s)}, {"gain", Number(first.gain)}};
    if (i < r.entries.size() && r.entries[i]) {
      start["kind"] = "boundary";
      start["edge"] = WindowEdgeName(r.entries[i]->edge);
    } else {
      start["kind"] = first.gain == 0.0 ? "pole" : "gain_min";
    }
    j["branch_starts"].push_back(start);
  }
  for (std::size_t i = 0; i < r.exits.size() && i < j["branch_ends"].size(); ++i)
    if (r.exits[i]) j["branch_ends"][i]["boundary"] = CrossingToJson(*r.exits[i]);
  if (r.locus.at_gain) j["at_gain"]["certified"] = r.locus.at_gain->converged;
  if (pade != nullptr) {
    j["compare_pade"] = {{"pade_order", pade_order},
                         {"loop", pade_traced ? pade_traced->ToString() : ""},
                         {"jw_crossings", JwCrossingsToJson(pade->jw_crossings)},
                         {"branches", LocusPointsToJson(pade->branches)}};
    const nlohmann::json full = RootLocusToJson(*pade, model, traced, pade_order);
    j["compare_pade"]["branch_ends"] = full["branch_ends"];
  }
  return j;
}

}  // namespace locus::io
