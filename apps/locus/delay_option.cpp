// --delay exact|pade:N for poles, pzmap, damp, step, impulse and lsim (delay_option.hpp).
#include "delay_option.hpp"

#include "locus/core/format.hpp"
#include "locus/delay/pade.hpp"

namespace locus::cli {

void AddDelayOption(CLI::App& sub, std::string* delay) {
  sub.add_option("--delay", *delay,
                 "exact (default) or pade:N to replace the delay by its [N/N] Pade approximant");
}

std::string DelayModelName(int pade_order) {
  return pade_order > 0 ? "pade:" + std::to_string(pade_order) : "exact";
}

std::string DelayChoice::Describe(const TransferFunction& original) const {
  if (!original.HasDelay()) return "none";
  const std::string e = "exp(-" + locus::Format(original.Delay()) + " s)";
  if (pade_order == 0) return "exact " + e;
  const std::string n = std::to_string(pade_order);
  return "[" + n + "/" + n + "] Pade approximant of " + e;
}

DelayChoice ChooseDelay(AnalysisChoices& choices, const std::string& cli,
                        const TransferFunction& g) {
  DelayChoice out{g, choices.Delay(cli)};
  if (out.pade_order > 0 && g.HasDelay()) out.loop = SubstitutePade(g, out.pade_order);
  if (!g.HasDelay()) out.pade_order = 0;
  return out;
}

}  // namespace locus::cli
