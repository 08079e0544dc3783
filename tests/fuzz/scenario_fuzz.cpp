// libFuzzer target: the scenario (TOML) loader. Any text must either give a Scenario whose
// model builds, or throw InputError (file, line, key) or NumericalError; anything else is a
// finding. Mass chains above 20000 masses are loaded but not built (see below).
#include <cstddef>
#include <cstdint>
#include <string>

#include "locus/core/error.hpp"
#include "locus/scenario/scenario.hpp"
#include "locus/scenario/sparse_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 2048) return -1;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const locus::Scenario s = locus::ParseScenario(text, "fuzz.toml", "/nonexistent");
    // A mass chain is built in time linear in its size (seconds for 1e6 masses under the
    // sanitizers): chains above 20000 masses are parsed and checked, not built, so that a run
    // stays short (found at mass_chain = "880892", tests/fuzz/regressions/scenario/).
    if (s.model_kind == "mass_chain" &&
        locus::ParseMassChainSpec(s.sparse.mass_chain, "fuzz.toml").masses > 20000) {
      return 0;
    }
    (void)s.Build();
  } catch (const locus::InputError&) {
  } catch (const locus::NumericalError&) {
  }
  return 0;
}
