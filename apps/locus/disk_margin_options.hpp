// --skew SIGMA of `locus margins` and `locus diskmargin`: the skew of the disk margin
// (locus/frequency/disk_margins.hpp), any finite number; 0 when not given.
#pragma once

#include <cmath>
#include <string>

#include "frequency_options.hpp"
#include "locus/core/error.hpp"

namespace locus::cli {

inline double ParseSkew(const std::string& text) {
  if (text.empty()) return 0.0;
  const double skew = ParseNumber(text, "--skew", text);
  if (!std::isfinite(skew)) {
    throw InputError({.input = "--skew", .text = text}, "the skew must be a finite number");
  }
  return skew;
}

}  // namespace locus::cli
