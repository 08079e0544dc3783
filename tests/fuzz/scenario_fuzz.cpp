// libFuzzer target: the scenario (TOML) loader. Any text must either give a Scenario whose
// model builds, or throw InputError (file, line, key) or NumericalError; anything else is a
// finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "locus/error.hpp"
#include "locus/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 2048) return -1;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const locus::Scenario s = locus::ParseScenario(text, "fuzz.toml", "/nonexistent");
    (void)s.Build();
  } catch (const locus::InputError&) {
  } catch (const locus::NumericalError&) {
  }
  return 0;
}
