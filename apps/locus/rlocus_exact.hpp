// `locus rlocus` for a loop with an exact delay: the branches of D + K N e^(-sT) = 0 inside a
// window (locus/rootlocus/delay_root_locus.hpp), printed as a table or JSON, written as CSV and
// drawn; --compare-pade N traces the [N/N] Pade model beside it.
#pragma once

#include <complex>
#include <optional>
#include <string>

#include "figures.hpp"
#include "locus/core/transfer_function.hpp"
#include "locus/rootlocus/root_locus.hpp"
#include "model_input.hpp"
#include "plot_option.hpp"

namespace locus::cli {

/// What `locus rlocus` hands over for an exact-delay trace.
struct ExactLocusRequest {
  const ModelInput* input = nullptr;
  TransferFunction g;               ///< L / nominal gain, with its delay
  RootLocusOptions options;         ///< gains, sign, at_gain (already resolved)
  std::string window;               ///< --window RE_MIN:RE_MAX,IM_MIN:IM_MAX; empty: automatic
  std::optional<int> compare_pade;  ///< --compare-pade N
  std::optional<std::complex<double>> point;  ///< --at-point
  bool json = false;
  std::string csv;
  PlotRequest plot;
#if LOCUS_HAVE_PLOTS
  LocusFigureExtras extras;
#endif
};

/// Traces, prints and writes; returns the exit code (InputError for a bad --window).
int RunExactDelayLocus(const ExactLocusRequest& request);

}  // namespace locus::cli
