// `--delay exact|pade:N` for the commands that take the loop as it is (poles, pzmap, damp, step,
// impulse, lsim): exact keeps e^(-sT) (each command's own exact method), pade:N replaces it by
// its [N/N] Pade approximant first, so the command shows what the Pade model does.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "locus/core/transfer_function.hpp"
#include "model_input.hpp"

namespace locus::cli {

/// Adds --delay exact|pade:N to `sub`; the text goes to *delay (checked when the command runs,
/// by AnalysisChoices::Delay, so a scenario file's analysis.delay applies when it is not given).
void AddDelayOption(CLI::App& sub, std::string* delay);

/// "exact" (order 0) or "pade:N": the choice as --delay and the JSON's "delay_model" spell it.
std::string DelayModelName(int pade_order);

/// The loop with the delay choice applied.
struct DelayChoice {
  TransferFunction loop;  ///< `g` unchanged (exact), or with its delay as [N/N] Pade
  int pade_order = 0;     ///< 0: exact
  /// "exact" or "Pade [N/N] of exp(-T s)" for the report; "none" for a loop without a delay.
  std::string Describe(const TransferFunction& original) const;
  std::string ModelName() const { return DelayModelName(pade_order); }
};

/// Takes --delay (`cli`, empty when not given) or the scenario's analysis.delay through
/// `choices`, and applies it to `g`. A Pade order given for a loop without a delay changes
/// nothing. Throws InputError (exit 2) for a malformed choice.
DelayChoice ChooseDelay(AnalysisChoices& choices, const std::string& cli,
                        const TransferFunction& g);

}  // namespace locus::cli
