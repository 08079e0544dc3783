// The certified roots of the breakaway polynomial with what their certificate computed at each:
// D(s), N(s) and L(s) = D'/D - N'/N, so that FindBreakawayCandidates (root_locus_special.cpp)
// takes the gain -D/N and the multiple-root test at a root from them instead of evaluating the
// factors again. Private to those two files.
#pragma once

#include <optional>
#include <vector>

#include "root_locus_detail.hpp"

namespace locus::detail {

struct BreakawayRootValue {
  bool known = false;  ///< the values below are those at the root (else not computed there)
  ScaledComplex d, n;  ///< Factored::Value of D and of N at the root (the same doubles)
  Complex l;           ///< L at the root, as the certificate's last evaluation formed it
  double abs_sum = 0;  ///< that evaluation's bound of the sum of the moduli of L's terms
};

struct BreakawayRoots {
  std::vector<Complex> roots;
  std::vector<BreakawayRootValue> values;  ///< one per root
};

/// CertifiedBreakawayRoots (root_locus_detail.hpp) with the values at the roots.
std::optional<BreakawayRoots> CertifiedBreakawayRootValues(const LoopData& loop,
                                                           const Polynomial& b);

}  // namespace locus::detail
