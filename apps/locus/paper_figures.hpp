// The figures of `locus paper`: plots structs filled from the paper study (no drawing here).
#pragma once

#include <string>
#include <vector>

#include "locus/paper/paper_study.hpp"

#if LOCUS_HAVE_PLOTS
#include "locus/plots/figure.hpp"
#endif

namespace locus::cli {

/// One figure of the report: the file stem (the PNG and SVG share it), its caption, and what it
/// shows in the report's words.
struct PaperFigure {
  std::string stem;     ///< "fig11_inner_locus"
  std::string caption;  ///< one line, for report.md
#if LOCUS_HAVE_PLOTS
  plots::Figure figure;
#endif
};

/// fig11, fig12 (whole and detail, Pade; and with the exact delay), the Bode plots of Figs. 6, 9,
/// 10 and the Table 2 comparison.
std::vector<PaperFigure> PaperFigures(const pilot::PaperStudy& study);

}  // namespace locus::cli
