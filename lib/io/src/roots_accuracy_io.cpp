// Stated against achieved accuracy of computed roots (locus/io/roots_accuracy_io.hpp).
#include "locus/io/roots_accuracy_io.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "locus/core/format.hpp"

namespace locus::io {
namespace {

constexpr double kStatedFloor = 1e-12;  // what the README states for simple roots
constexpr double kScanSlack = 2.0;      // the bound's 5 % scan and rounding

// The index of the root that fails its statement worst, or -1.
int WorstFailing(const RootsResult& roots, const RootsVerification& v) {
  int worst = -1;
  double worst_ratio = 1.0;
  if (!v.checked) return -1;
  for (std::size_t i = 0; i < roots.roots.size() && i < v.relative_bounds.size(); ++i) {
    const Root& r = roots.roots[i];
    const double bound = v.relative_bounds[i];
    double ratio = 0.0;
    if (!std::isfinite(bound)) {
      ratio = std::numeric_limits<double>::infinity();
    } else if (r.multiplicity == 1) {
      ratio = bound / (kScanSlack * std::max(r.forward_error_estimate, kStatedFloor));
    }
    if (ratio > worst_ratio) {
      worst_ratio = ratio;
      worst = static_cast<int>(i);
    }
  }
  return worst;
}

}  // namespace

bool RootsAccuracyMet(const RootsResult& roots, const RootsVerification& v) {
  return WorstFailing(roots, v) < 0;
}

nlohmann::json RootsAccuracyToJson(const RootsResult& roots, const RootsVerification& v) {
  nlohmann::json j;
  j["stated_relative"] = std::max(roots.worst_forward_error_estimate, 0.0);
  if (v.checked && std::isfinite(v.worst_relative_bound)) {
    j["bound_relative"] = v.worst_relative_bound;
  } else {
    j["bound_relative"] = nullptr;
  }
  j["checked"] = v.checked;
  j["met"] = RootsAccuracyMet(roots, v);
  return j;
}

std::string RootsAccuracyNote(const RootsResult& roots, const RootsVerification& v) {
  const int i = WorstFailing(roots, v);
  if (i < 0) return "";
  const Root& r = roots.roots[static_cast<std::size_t>(i)];
  const double bound = v.relative_bounds[static_cast<std::size_t>(i)];
  std::string root = locus::Format(r.value.real(), 8);
  if (r.value.imag() != 0.0) {
    root += (r.value.imag() < 0 ? " - " : " + ") + locus::Format(std::abs(r.value.imag()), 8) + "j";
  }
  if (r.multiplicity > 1) root += " (multiplicity " + std::to_string(r.multiplicity) + ")";
  if (!std::isfinite(bound)) {
    return "the computed roots do not meet their stated accuracy: root " + root +
           " is not within any certified distance of " + std::to_string(r.multiplicity) +
           " root(s) of the polynomial (Pellet bound in long double): it is not reliable";
  }
  return "the computed roots do not meet their stated accuracy: root " + root + " may be off by " +
         locus::Format(bound, 3) + " relative (Pellet bound in long double), " +
         "more than its estimate " +
         locus::Format(std::max(r.forward_error_estimate, kStatedFloor), 3);
}

}  // namespace locus::io
