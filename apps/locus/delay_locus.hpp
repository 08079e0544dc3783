// The exact-delay root locus as the commands that draw one use it (`locus rlocus` of a delay
// loop, `locus run` of an rlocus [[plot]] with delay = "exact", `locus paper`'s Fig. 12): the
// trace in a window (locus/rootlocus/delay_root_locus.hpp), the Pade(N) locus beside it, and the
// figure: drawn in the window (no overview: the branches are known only there), the Pade(N)
// branches dashed over it with one key entry each.
#pragma once

#include <optional>
#include <string>

#include "figures.hpp"
#include "locus/core/error.hpp"
#include "locus/core/transfer_function.hpp"
#include "locus/rootlocus/delay_root_locus.hpp"
#include "locus/rootlocus/root_locus.hpp"

namespace locus::cli {

/// The branches of D + K N e^(-sT) = 0 (G = N/D e^(-sT)) with the gain range, sign and at-gain
/// of `options`, inside `window` (empty: the default window, the dominant region). An
/// InputError of the library about the window is reported at `window_where` (the --window
/// option, a scenario's plot[N].window), with the window's text when the location has none.
DelayRootLocusResult TraceExactDelayLocus(const TransferFunction& g,
                                          const RootLocusOptions& options,
                                          const std::optional<SPlaneWindow>& window,
                                          const InputLocation& window_where);

/// The locus of G with its delay replaced by the [order/order] Pade approximant, with the
/// options of the exact one and, when its gain range is automatic, the exact trace's range.
RootLocusResult TracePadeBeside(const TransferFunction& g, const RootLocusOptions& options,
                                const DelayRootLocusResult& exact, int order);

#if LOCUS_HAVE_PLOTS
/// The figure of an exact-delay locus in its window (RootLocusFigure with the window as the
/// view and no overview); with `pade` (traced by TracePadeBeside with `pade_order`), its branches
/// dashed over the exact ones, the key saying "exact delay" and "Padé(N)".
plots::RootLocusPlot ExactLocusFigure(const DelayRootLocusResult& exact, std::string title,
                                      const LocusFigureExtras& extras,
                                      const RootLocusResult* pade = nullptr, int pade_order = 0);
#endif

}  // namespace locus::cli
