// libFuzzer target: the expression parser. Any input must either parse into a well-formed
// N/D exp(-T s) or throw InputError (bad input) or NumericalError; anything else (a crash, an
// uncaught exception, a sanitizer report, a non-finite coefficient) is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "locus/core/error.hpp"
#include "locus/model/expression.hpp"

namespace {
bool Finite(const locus::Polynomial& p) {
  for (double c : p.Ascending()) {
    if (!std::isfinite(c)) return false;
  }
  return true;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 512) return -1;  // long inputs only repeat what short ones test, slowly
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const locus::Parameters parameters{{"K", 2.0}, {"tau", 0.1}, {"wn", 10.0}};
  try {
    const locus::TransferFunction g = locus::ParseTransferFunction(text, parameters, "fuzz");
    if (!(g.Delay() >= 0.0) || !std::isfinite(g.Delay())) std::abort();
    if (!Finite(g.Num()) || !Finite(g.Den())) std::abort();
    if (g.Den().IsZero()) std::abort();
  } catch (const locus::InputError&) {
  } catch (const locus::NumericalError&) {
  }
  return 0;
}
