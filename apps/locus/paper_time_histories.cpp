// Figs. 2 and 3 of `locus paper` (paper_time_histories.hpp).
//
// The run: Table 1 rows 1 and 2 with the Table 1 switch probability P1 (random switch, mean
// dwell 0.5 s in position 1), no remnant, vehicle gain K = 0.5 for both (the paper gives none;
// at K = 1 the row-2 loop is unstable, locus margins), the default sum of ten sines from 0.3 to
// 15 rad/s on the display, a 1 ms step, seed 1, 30 s of warm-up, then the 30 s segment shown.
#include "paper_time_histories.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "locus/core/error.hpp"
#include "locus/io/io.hpp"
#include "locus/pilot/scenarios.hpp"
#include "locus/sim/sim.hpp"

namespace locus::cli {
namespace {

constexpr double kVehicleGain = 0.5;
constexpr double kWarmupS = 30.0;
constexpr double kSegmentS = 30.0;
constexpr double kStepS = 1e-3;

/// rms(dx/dt) / rms(x), dx/dt by central differences.
double MeanFrequency(const std::vector<double>& x, double dt) {
  double s0 = 0.0;
  double s1 = 0.0;
  for (std::size_t i = 1; i + 1 < x.size(); ++i) {
    const double d = (x[i + 1] - x[i - 1]) / (2.0 * dt);
    s0 += x[i] * x[i];
    s1 += d * d;
  }
  return s0 > 0.0 ? std::sqrt(s1 / s0) : 0.0;
}

PaperTimeHistory Run(const std::string& figure, const std::string& scenario,
                     const std::string& stem) {
  const pilot::PilotVehicleModel model =
      pilot::FindBuiltinScenario(scenario)->Build({{"K", kVehicleGain}});
  sim::SimulationOptions o;
  o.step_s = kStepS;
  o.warmup_s = kWarmupS;
  o.duration_s = kWarmupS + kSegmentS;
  o.seed = 1;
  sim::Forcing f;
  f.sines = sim::DesignSumOfSines({}, kSegmentS);
  const sim::SimulationResult r = sim::Simulate(model, f, o);
  if (r.diverged) {
    throw NumericalError(figure + ": the simulated " + scenario +
                         " loop diverged at t = " + locus::Format(r.diverged_at_s, 6) + " s");
  }
  PaperTimeHistory h;
  h.figure = figure;
  h.scenario = scenario;
  h.stem = stem;
  h.vehicle_gain = kVehicleGain;
  h.segment_s = r.window_s;
  const auto from = static_cast<std::size_t>(r.warmup_steps);
  h.time_s.assign(r.history.time_s.begin() + static_cast<long>(from), r.history.time_s.end());
  h.displayed_error.assign(r.history.displayed_error.begin() + static_cast<long>(from),
                           r.history.displayed_error.end());
  h.pilot_output.assign(r.history.pilot_output.begin() + static_cast<long>(from),
                        r.history.pilot_output.end());
  h.u_mean_frequency_rad_s = MeanFrequency(h.pilot_output, kStepS);
  h.e_mean_frequency_rad_s = MeanFrequency(h.displayed_error, kStepS);
  h.notes = r.notes;
  return h;
}

bool ClaimAgrees(const std::vector<PaperTimeHistory>& runs) {
  return runs.size() == 2 && runs[0].u_mean_frequency_rad_s < runs[1].u_mean_frequency_rad_s;
}

}  // namespace

std::vector<PaperTimeHistory> RunPaperTimeHistories() {
  return {Run("Fig. 2", "hess-row1", "fig2_time_history_K"),
          Run("Fig. 3", "hess-row2", "fig3_time_history_K_over_s")};
}

void AddTimeHistoryFigures([[maybe_unused]] const std::vector<PaperTimeHistory>& runs,
                           [[maybe_unused]] std::vector<PaperFigure>* figures) {
#if LOCUS_HAVE_PLOTS
  for (const PaperTimeHistory& h : runs) {
    const std::size_t stride = std::max<std::size_t>(1, h.time_s.size() / 6000);
    plots::TimeSignal e{"displayed error e_d", "display units", {}, {}};
    plots::TimeSignal u{"pilot output u_δ", "manipulator units", {}, {}};
    for (std::size_t i = 0; i < h.time_s.size(); i += stride) {
      e.time_s.push_back(h.time_s[i]);
      e.value.push_back(h.displayed_error[i]);
      u.time_s.push_back(h.time_s[i]);
      u.value.push_back(h.pilot_output[i]);
    }
    plots::TimePlot p;
    p.title = h.figure + ": error and control from the structural model, " +
              (h.scenario == "hess-row1" ? "Y_c = K" : "Y_c = K/s") + " (" + h.scenario + ")";
    p.y_label = "Error";
    p.y2_label = "Control";
    p.signals = {e, u};
    figures->push_back({h.stem,
                        h.figure + ": e_d(t) and u_δ(t) of the simulated structural model, " +
                            h.scenario + ", K = " + locus::Format(h.vehicle_gain),
                        p});
  }
#endif
}

std::string PaperTimeHistoryMarkdown(const std::vector<PaperTimeHistory>& runs,
                                     const std::vector<PaperFigure>& figures) {
  std::ostringstream md;
  md << "## Figs. 2 and 3: time histories of the simulated structural model\n\n"
     << "The paper: \"Notice the lower frequency content of u_δ(t) in Fig. 2 [Y_c = K] as "
        "opposed to that in Fig. 3 [Y_c = K/s].\" The toolkit simulates both loops with "
        "`locus::sim` and measures the frequency content as the mean frequency "
        "ω̄ = rms(du/dt) / rms(u) over the segment shown.\n\n"
     << "Assumptions: Table 1 rows 1 and 2 with their P1 as a random switch (mean dwell 0.5 s "
        "in position 1), no remnant, vehicle gain K = "
     << locus::Format(kVehicleGain)
     << " for both (the paper gives none; at K = 1 the row-2 loop is unstable), ten sines "
        "from 0.3 to 15 rad/s on the display (amplitude 1 up to 1.5 rad/s, 0.1 above), step "
     << locus::Format(kStepS) << " s, seed 1, " << locus::Format(kWarmupS)
     << " s warm-up, then the " << locus::Format(kSegmentS) << " s segment shown.\n\n"
     << "| figure | scenario | ω̄ of u_δ (rad/s) | ω̄ of e_d (rad/s) |\n|---|---|---|---|\n";
  for (const PaperTimeHistory& h : runs) {
    md << "| " << h.figure << " | " << h.scenario << " | "
       << locus::Format(h.u_mean_frequency_rad_s, 4) << " | "
       << locus::Format(h.e_mean_frequency_rad_s, 4) << " |\n";
  }
  md << "\nVerdict: " << (ClaimAgrees(runs) ? "**agrees**" : "**disagrees**")
     << " (ω̄ of u_δ lower for Y_c = K than for Y_c = K/s).\n\n";
  for (const PaperTimeHistory& h : runs) {
    for (const PaperFigure& f : figures) {
      if (f.stem == h.stem) {
        md << "![" << f.caption << "](" << f.stem << ".png)\n\n*" << f.caption << "* ([SVG]("
           << f.stem << ".svg))\n\n";
      }
    }
  }
  return md.str();
}

nlohmann::json PaperTimeHistoryJson(const std::vector<PaperTimeHistory>& runs) {
  nlohmann::json j;
  for (const PaperTimeHistory& h : runs) {
    j[h.figure == "Fig. 2" ? "fig2" : "fig3"] = {
        {"scenario", h.scenario},
        {"vehicle_gain", io::Number(h.vehicle_gain)},
        {"segment_s", io::Number(h.segment_s)},
        {"u_mean_frequency_rad_s", io::Number(h.u_mean_frequency_rad_s)},
        {"e_mean_frequency_rad_s", io::Number(h.e_mean_frequency_rad_s)}};
  }
  j["claim_agrees"] = ClaimAgrees(runs);
  return j;
}

}  // namespace locus::cli
