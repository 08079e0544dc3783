// Figs. 2 and 3 of `locus paper`: the time histories of e_d(t) and u_delta(t) of the structural
// model "digitally simulated as part of a single-axis tracking task" (Hess 1983, from Ref. 6),
// for Y_c = K (Table 1 row 1, Fig. 2) and Y_c = K/s (row 2, Fig. 3), with locus::sim. The paper's
// claim: u_delta(t) has a lower frequency content in Fig. 2 than in Fig. 3. The toolkit measures
// it as the mean frequency omega_bar = rms(du/dt) / rms(u) over the recorded segment.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "paper_figures.hpp"

namespace locus::cli {

struct PaperTimeHistory {
  std::string figure;    ///< "Fig. 2"
  std::string scenario;  ///< "hess-row1"
  std::string stem;      ///< file stem of the figure
  double vehicle_gain = 0.0;
  double segment_s = 0.0;  ///< length of the recorded segment (after the warm-up)
  double u_mean_frequency_rad_s = 0.0;
  double e_mean_frequency_rad_s = 0.0;
  std::vector<double> time_s, displayed_error, pilot_output;  ///< the segment
  std::vector<std::string> notes;                             ///< the run's assumptions
};

/// Simulates rows 1 and 2 (see the .cpp for the run's settings, all stated in the report).
std::vector<PaperTimeHistory> RunPaperTimeHistories();

/// Appends the two time-history figures (a build with plots only).
void AddTimeHistoryFigures(const std::vector<PaperTimeHistory>& runs,
                           std::vector<PaperFigure>* figures);

/// The report.md section: settings, the claim and the verdict, the figures embedded.
std::string PaperTimeHistoryMarkdown(const std::vector<PaperTimeHistory>& runs,
                                     const std::vector<PaperFigure>& figures);

/// {"fig2": {...}, "fig3": {...}, "claim_agrees": bool} for summary.json.
nlohmann::json PaperTimeHistoryJson(const std::vector<PaperTimeHistory>& runs);

}  // namespace locus::cli
