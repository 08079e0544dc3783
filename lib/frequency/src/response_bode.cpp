// Bode data of a loop known by its frequency response only (ResponseFunction, e.g. a SparseLoop),
// on a grid refined in ln w, and the ResponseFunction defaults.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/frequency/frequency.hpp"
#include "locus/frequency/response_function.hpp"
#include "locus/frequency/tolerances.hpp"
#include "response_grid.hpp"

namespace locus {

using detail::response::Db;
using detail::response::Grid;
using detail::response::kRadToDeg;
using detail::response::OriginOrder;
using detail::response::Sample;
using detail::response::UnwrappedPhase;
using detail::response::Wrap;

std::vector<Complex> ResponseFunction::EvaluateWithError(
    const std::vector<double>& omega_rad_s, std::vector<double>* relative_error) const {
  std::vector<Complex> out = Evaluate(omega_rad_s);
  if (relative_error != nullptr) {
    relative_error->assign(out.size(), std::numeric_limits<double>::quiet_NaN());
  }
  return out;
}

ResonanceSet ResponseFunction::Resonances(double, double) const {
  ResonanceSet out;
  out.method = "the loop gives no poles and zeros";
  return out;
}

BodeData Bode(const ResponseFunction& loop, const BodeOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError({.input = "BodeOptions"}, why);
  BodeData out;
  if (options.omega_min_rad_s > 0.0) {
    out.range.lo_rad_s = options.omega_min_rad_s;
    out.range.hi_rad_s = options.omega_max_rad_s;
    out.range.rule = "given";
  } else {
    out.range = loop.DefaultRange();
  }
  const int points = options.points > 0 ? options.points : tol::kBodeDefaultPoints;
  Grid grid(loop, out.range.lo_rad_s, out.range.hi_rad_s, points);
  if (options.adaptive) {
    double peak = 0.0;
    for (const Sample& x : grid.Samples()) {
      if (std::isfinite(std::abs(x.l))) peak = std::max(peak, std::abs(x.l));
    }
    const double floor = tol::kResponseBodeFloor * peak;
    grid.Refine(
        [floor](const Sample& a, const Sample& b) {
          const double ma = std::abs(a.l), mb = std::abs(b.l);
          if (!(ma > 0.0) || !(mb > 0.0) || !std::isfinite(ma) || !std::isfinite(mb)) {
            return false;
          }
          if (ma < floor && mb < floor) return false;
          return std::abs(Wrap(std::arg(b.l) - std::arg(a.l))) * kRadToDeg >
                     tol::kBodeMaxPhaseStepDeg ||
                 std::abs(Db(b.l) - Db(a.l)) > tol::kBodeMaxMagnitudeStepDb;
        },
        tol::kBodeMaxPoints);
  }
  const std::vector<Sample>& s = grid.Samples();
  double q_estimate = 0.0;
  const std::optional<int> q = OriginOrder(s, &q_estimate);
  const std::vector<double> phi = UnwrappedPhase(s, q.value_or(0));
  int dropped = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!std::isfinite(std::abs(s[i].l)) || std::abs(s[i].l) == 0.0) {
      ++dropped;
      continue;
    }
    out.omega_rad_s.push_back(s[i].w);
    out.magnitude_db.push_back(Db(s[i].l));
    out.phase_deg.push_back(phi[i] * kRadToDeg);
  }
  out.base_points = points;
  out.added_points = static_cast<int>(s.size()) - points;
  out.notes.push_back("response-based Bode of " + loop.Description() +
                      ": the phase is unwrapped along the grid from the branch nearest " +
                      locus::Format(-90.0 * q.value_or(0)) + " deg at the lowest frequency");
  if (!q) {
    out.notes.push_back("the low-frequency slope " + locus::Format(-q_estimate) +
                        " is not an integer: the range does not reach the asymptote, the phase "
                        "branch may be off by a multiple of 90 deg");
  }
  if (options.adaptive) {
    out.notes.push_back("no refinement where |L| is below " +
                        locus::Format(tol::kResponseBodeFloor) +
                        " x its largest base-grid value (the phase there may step more than " +
                        locus::Format(tol::kBodeMaxPhaseStepDeg) + " deg)");
  }
  if (dropped > 0) {
    out.notes.push_back(std::to_string(dropped) +
                        " points where |L| is 0 or infinite in double precision are left out");
  }
  if (grid.Capped()) {
    out.notes.push_back("refinement stopped at " + std::to_string(tol::kBodeMaxPoints) +
                        " points: the phase may jump by more than " +
                        locus::Format(tol::kBodeMaxPhaseStepDeg) + " deg between points");
  }
  if (std::string accuracy = loop.AccuracyNote(); !accuracy.empty()) {
    out.notes.push_back(std::move(accuracy));
  }
  return out;
}

}  // namespace locus
