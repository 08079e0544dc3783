// The exact-delay locus of the drawing commands (delay_locus.hpp).
#include "delay_locus.hpp"

#include <cmath>

#include "locus/delay/pade.hpp"

namespace locus::cli {

DelayRootLocusResult TraceExactDelayLocus(const TransferFunction& g,
                                          const RootLocusOptions& options,
                                          const std::optional<SPlaneWindow>& window,
                                          const InputLocation& window_where) {
  DelayRootLocusOptions o;
  o.window = window;
  o.gain_min = options.gain_min;
  o.gain_max = options.gain_max;
  o.negative = options.negative;
  o.at_gain = options.at_gain;
  try {
    return DelayRootLocus(g, o);
  } catch (const InputError& e) {
    // The library names its argument "window": here it is the caller's input.
    if (e.where().input != "window") throw;
    InputLocation where = window_where;
    if (where.text.empty()) where.text = window ? window->ToString() : e.where().text;
    throw InputError(where, e.message());
  }
}

RootLocusResult TracePadeBeside(const TransferFunction& g, const RootLocusOptions& options,
                                const DelayRootLocusResult& exact, int order) {
  RootLocusOptions po = options;
  if (po.gain_max <= 0.0) po.gain_max = exact.locus.diagnostics.gain_max;
  return RootLocus(SubstitutePade(g, order), po);
}

#if LOCUS_HAVE_PLOTS
plots::RootLocusPlot ExactLocusFigure(const DelayRootLocusResult& exact, std::string title,
                                      const LocusFigureExtras& extras, const RootLocusResult* pade,
                                      int pade_order) {
  plots::RootLocusPlot fig = RootLocusFigure(exact.locus, std::move(title), extras);
  fig.real_range_1_s = plots::AxisRange{exact.window.re_min, exact.window.re_max};
  fig.imag_range_rad_s = plots::AxisRange{exact.window.im_min, exact.window.im_max};
  fig.overview = false;
  if (pade != nullptr) {
    for (const auto& branch : pade->branches) {
      plots::RootLocusBranch b;
      for (const auto& pt : branch) {
        b.s.push_back(pt.s);
        b.gain.push_back(std::abs(pt.gain));
      }
      if (b.s.size() >= 2) fig.comparison_branches.push_back(std::move(b));
    }
    fig.comparison_label = "Padé(" + std::to_string(pade_order) + ")";
    fig.branches_label = "exact delay";
  }
  return fig;
}
#endif

}  // namespace locus::cli
