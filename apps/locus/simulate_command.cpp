// `locus simulate SCENARIO [--time T] [--step DT] [--seed N] [--csv FILE] [--plot FILE] ...`:
// a fixed-step simulation of the pilot/vehicle loop of a built-in pilot scenario (or a scenario
// file built on one), driven by a sum of sines on the display or a CSV command (locus/sim/sim.hpp).
// Prints a summary (the step check, the delay lines, the switch statistics, the RMS of the
// signals over the measurement window, the notes); --csv writes every step (HistoryCsv), --plot
// the time histories of r, e_d, y and u_delta. A run that diverges is reported (exit 0) with its
// time; the CSV then holds the steps up to there.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>

#include "command.hpp"
#include "locus/core/format.hpp"
#include "sim_cli.hpp"
#include "staged_outputs.hpp"

namespace locus::cli::simulate_command {
namespace {

double Rms(const std::vector<double>& x, std::size_t from) {
  double s = 0.0;
  for (std::size_t i = from; i < x.size(); ++i) s += x[i] * x[i];
  return x.size() > from ? std::sqrt(s / static_cast<double>(x.size() - from)) : 0.0;
}

#if LOCUS_HAVE_PLOTS
plots::TimePlot MakeTimePlot(const sim::SimulationResult& r, const std::string& title) {
  const auto& h = r.history;
  const std::size_t stride = std::max<std::size_t>(1, h.time_s.size() / 20000);
  auto signal = [&](const std::string& label, const std::string& unit,
                    const std::vector<double>& v) {
    plots::TimeSignal s{label, unit, {}, {}};
    for (std::size_t i = 0; i < v.size(); i += stride) {
      s.time_s.push_back(h.time_s[i]);
      s.value.push_back(v[i]);
    }
    return s;
  };
  plots::TimePlot p;
  p.title = title;
  p.y_label = "Display";
  p.y2_label = "Manipulator";
  p.signals = {signal("command r", "display units", h.command),
               signal("displayed error e_d", "display units", h.displayed_error),
               signal("output y", "display units", h.output),
               signal("pilot output u_δ", "manipulator units", h.pilot_output)};
  return p;
}
#endif

int Run(const SimCliState& state) {
  std::string description;
  const pilot::PilotVehicleModel model = LoadPilotVehicle(state, &description);
  sim::SimulationOptions options = MakeSimOptions(state);
  const sim::Forcing forcing = MakeForcing(state, options);
  options.progress = MakeProgress(state);
  const sim::SimulationResult r = sim::Simulate(model, forcing, options);
  FinishProgress(state);

  // All or nothing: the CSV and the plot are staged and moved into place together.
  StagedOutputs outputs;
  if (!state.csv.empty()) outputs.WriteText(state.csv, sim::HistoryCsv(r));
#if LOCUS_HAVE_PLOTS
  if (state.plot.Requested()) outputs.Plot(state.plot, MakeTimePlot(r, description));
#endif
  outputs.Commit();
  const auto& h = r.history;
  const std::size_t from =
      std::min(h.time_s.size(), static_cast<std::size_t>(std::max(0, r.warmup_steps)));
  std::cout << "scenario       " << description << "\n"
            << "vehicle        " << model.vehicle_description << "\n";
  for (const std::string& a : model.assumptions) std::cout << "assumes        " << a << "\n";
  std::cout << "forcing        "
            << (forcing.description.empty() ? std::string("sum of sines") : forcing.description)
            << "\n"
            << "steps          " << h.time_s.size() << " of " << r.total_steps << " (dt "
            << locus::Format(r.step_s) << " s, warm-up " << r.warmup_steps << ", window "
            << locus::Format(r.window_s) << " s)\n"
            << "step check     dt*max|lambda| = " << locus::Format(r.step_mode_product, 4)
            << " (max|lambda| " << locus::Format(r.fastest_mode_rad_s, 6) << " rad/s)\n";
  for (const sim::DelayLine& d : r.delays) {
    if (d.requested_s == 0.0) continue;
    std::cout << "delay line     " << d.name << " " << locus::Format(d.requested_s)
              << " s = " << d.steps << " steps (" << locus::Format(d.realised_s) << " s)\n";
  }
  std::cout << "switch         position 1 for " << locus::Format(100.0 * r.fraction_position1, 4)
            << " % of the steps, " << r.switch_changes << " changes\n";
  if (r.diverged) {
    std::cout << "DIVERGED       at t = " << locus::Format(r.diverged_at_s, 6) << " s\n";
  } else {
    std::cout << "rms (window)   e_d " << locus::Format(Rms(h.displayed_error, from), 6)
              << ", u_delta " << locus::Format(Rms(h.pilot_output, from), 6) << ", y "
              << locus::Format(Rms(h.output, from), 6) << ", r "
              << locus::Format(Rms(h.command, from), 6) << "\n";
  }
  for (const std::string& n : r.notes) std::cout << "note           " << n << "\n";
  if (!state.csv.empty()) std::cout << "wrote          " << state.csv << "\n";
  return 0;
}

Runner Setup(CLI::App& sub) {
  auto state = std::make_shared<SimCliState>();
  AddSimOptions(sub, state.get(),
                "write every step to FILE: time_s,command,error,displayed_error,switch_position,"
                "pilot_command,remnant,pilot_output,vehicle_input,output",
                true);
  return [state] { return Run(*state); };
}

}  // namespace

LOCUS_COMMAND(Command{.name = "simulate",
                      .description = "time-domain simulation of the pilot/vehicle loop",
                      .setup = Setup,
                      .order = 60});

}  // namespace locus::cli::simulate_command
