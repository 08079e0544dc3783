// The text outputs of `locus paper`: report.md, summary.json and the short stdout summary.
#pragma once

#include <string>
#include <vector>

#include "locus/paper/paper_study.hpp"
#include "paper_figures.hpp"

namespace locus::cli {

/// report.md: every claim beside the computed number, the assumption, the tolerance and the
/// verdict, then one section per figure and study with the figures embedded (relative links to
/// <stem>.png; empty `figures` says the build has no plots).
std::string PaperReportMarkdown(const pilot::PaperStudy& study,
                                const std::vector<PaperFigure>& figures);

/// summary.json (see the README): every number of the study; complex numbers as {"re", "im"};
/// NaN and infinities as null.
std::string PaperSummaryJson(const pilot::PaperStudy& study, const std::vector<std::string>& files);

/// A few lines for stdout: the key numbers with their verdicts.
std::string PaperStdoutSummary(const pilot::PaperStudy& study);

}  // namespace locus::cli
