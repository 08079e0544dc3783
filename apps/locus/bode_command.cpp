// `locus bode MODEL [--delay exact|pade:N] [--range WMIN:WMAX] [--points N] [--csv FILE]
//  [--json] [--plot FILE] [--show]`: magnitude (dB) and unwrapped phase (deg) of L(j omega) with
// the exact delay (or its [N/N] Pade approximant), on the adaptive grid of
// locus/frequency/frequency.hpp (denser near resonances and crossovers). CSV
// "omega_rad_s,magnitude_db,phase_deg" on stdout unless --csv FILE (written atomically), --plot or
// --show is given; --json prints JSON. --plot draws the Bode plot with every gain and phase
// crossover in the range marked with its margin. A scenario file's [analysis] delay, range_rad_s
// and points apply unless given here. Bad options exit 2 naming the option, and no file is written.
// --closed-loop gives T = L/(1 + L), --sensitivity S = 1/(1 + L) instead of L, each evaluated from
// L(jw) (the delay inside the loop, exact or Pade as --delay says) on the response-based grid of
// frequency.hpp (no crossover marks on their plot); not yet for a sparse state-space MODEL.
// MODEL may be frequency-response data (FILE.csv, --column NAME; locus/frequency/frd.hpp): the
// given points are printed (of L, or of T or S computed at each point), --range keeps those in it.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "figures.hpp"
#include "frequency_command.hpp"
#include "frequency_inputs.hpp"
#include "frequency_options.hpp"
#include "locus/core/error.hpp"
#include "locus/frequency/closed_loop.hpp"
#include "locus/frequency/frd.hpp"
#include "locus/frequency/frequency.hpp"
#include "locus/frequency/margins.hpp"
#include "locus/frequency/tolerances.hpp"
#include "locus/io/io.hpp"
#include "locus/io/margins_io.hpp"
#include "locus/scenario/sparse_model.hpp"
#include "param_option.hpp"
#include "staged_outputs.hpp"

namespace locus::cli::bode_command {
namespace {

struct BodeState {
  FrequencyCommandOptions frequency;
  bool closed_loop = false;  ///< --closed-loop: T = L/(1 + L)
  bool sensitivity = false;  ///< --sensitivity: S = 1/(1 + L)
};

// --closed-loop / --sensitivity: the response-based Bode of T or S, evaluated from L(jw) with the
// delay model of the command line (closed_loop.hpp).
int RunClosedLoopBode(const BodeState& state, const FrequencyInputs& in) {
  const FrequencyCommandOptions& st = state.frequency;
  const ClosedLoopKind kind =
      state.sensitivity ? ClosedLoopKind::kSensitivity : ClosedLoopKind::kComplementary;
  const std::string what = state.sensitivity ? "Sensitivity S" : "Closed loop T";
  const BodeData bode = Bode(*ClosedLoopResponse(in.loop, kind), in.bode);
  StagedOutputs out;
  if (!st.csv.empty()) out.WriteText(st.csv, io::BodeCsv(bode));
#if LOCUS_HAVE_PLOTS
  if (st.plot.Requested()) {
    out.Plot(st.plot,
             BodeFigure(bode, nullptr, in.Title(what), state.sensitivity ? "S(jω)" : "T(jω)"));
  }
#endif
  out.Commit();
  if (st.json) {
    nlohmann::ordered_json j = io::BodeToJson(bode);
    j["response"] = state.sensitivity ? "S = 1/(1 + L)" : "T = L/(1 + L)";
    j["delay_model"] = in.DelayModel();
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  if (!st.csv.empty()) {
    std::cout << "wrote " << bode.omega_rad_s.size() << " points to " << st.csv << "\n";
  }
  if (!st.plot.path.empty()) std::cout << "wrote " << st.plot.path << "\n";
  if (st.csv.empty() && !st.plot.Requested()) std::cout << io::BodeCsv(bode);
  for (const std::string& n : bode.notes) std::cerr << "locus: note: " << n << "\n";
  return 0;
}

// A sparse state-space loop: the response-based Bode, no plot or Pade.
int RunSparseBode(const FrequencyCommandOptions& st, const FrequencyModel& m) {
  const BodeData bode = Bode(*m.sparse, m.sparse_bode);
  StagedOutputs out;
  if (!st.csv.empty()) out.WriteText(st.csv, io::BodeCsv(bode));
  out.Commit();
  if (st.json) {
    std::cout << io::BodeToJson(bode).dump(2) << "\n";
  } else if (st.csv.empty()) {
    std::cout << io::BodeCsv(bode);
  } else {
    std::cout << "wrote " << bode.omega_rad_s.size() << " points to " << st.csv << "\n";
  }
  for (const std::string& n : bode.notes) std::cerr << "locus: note: " << n << "\n";
  return 0;
}

// Frequency-response data: the given points (of L, or of T or S computed at each point).
int RunFrdBode(const BodeState& state, const FrequencyModel& m) {
  const FrequencyCommandOptions& st = state.frequency;
  const bool closed = state.closed_loop || state.sensitivity;
  const FrequencyResponseData d =
      closed ? FrdClosedLoopData(*m.frd, state.sensitivity ? ClosedLoopKind::kSensitivity
                                                           : ClosedLoopKind::kComplementary)
             : *m.frd;
  const BodeData bode = FrdBode(d, m.frd_range.first, m.frd_range.second);
  StagedOutputs out;
  if (!st.csv.empty()) out.WriteText(st.csv, io::BodeCsv(bode));
#if LOCUS_HAVE_PLOTS
  if (st.plot.Requested()) {
    const MarginReport margins = FrdMargins(*m.frd);
    out.Plot(st.plot, BodeFigure(bode, closed ? nullptr : &margins, "Bode: " + d.name + " (data)",
                                 closed ? (state.sensitivity ? "S(jω), data" : "T(jω), data")
                                        : "L(jω), data"));
  }
#endif
  out.Commit();
  if (st.json) {
    nlohmann::ordered_json j = io::BodeToJson(bode);
    j["method"] = "frequency-response data (the given points)";
    if (closed) j["response"] = state.sensitivity ? "S = 1/(1 + L)" : "T = L/(1 + L)";
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  if (!st.csv.empty()) {
    std::cout << "wrote " << bode.omega_rad_s.size() << " points to " << st.csv << "\n";
  }
  if (!st.plot.path.empty()) std::cout << "wrote " << st.plot.path << "\n";
  if (st.csv.empty() && !st.plot.Requested()) std::cout << io::BodeCsv(bode);
  return 0;
}

int RunBode(const BodeState& state) {
  const FrequencyCommandOptions& st = state.frequency;
  if (state.closed_loop && state.sensitivity) {
    throw InputError({.input = "--closed-loop"},
                     "give either --closed-loop (T) or --sensitivity (S)");
  }
  const bool closed = state.closed_loop || state.sensitivity;
  const FrequencyModel m = ResolveFrequencyModel(st, /*uses_points=*/true, /*accepts_sparse=*/true);
  if (m.frd) return RunFrdBode(state, m);
  if (m.sparse && closed) {
    throw InputError({.input = "MODEL", .text = st.model},
                     "--closed-loop and --sensitivity are not available for a sparse state-space "
                     "model yet");
  }
  if (m.sparse) return RunSparseBode(st, m);
  const FrequencyInputs& in = m.inputs;
  if (closed) return RunClosedLoopBode(state, in);
  const BodeData bode = Bode(in.loop, in.bode);
  StagedOutputs out;
  if (!st.csv.empty()) out.WriteText(st.csv, io::BodeCsv(bode));
#if LOCUS_HAVE_PLOTS
  if (st.plot.Requested()) {
    MarginOptions mo = in.margins;
    mo.omega_min_rad_s = bode.omega_rad_s.front();
    mo.omega_max_rad_s = bode.omega_rad_s.back();
    mo.closed_loop_poles = false;
    const MarginReport margins = Margins(in.input.model.loop, mo);
    out.Plot(st.plot, BodeFigure(bode, &margins, in.Title("Bode"), in.CurveLabel()));
  }
#endif
  out.Commit();
  if (!st.csv.empty() && !st.json) {
    std::cout << "wrote " << bode.omega_rad_s.size() << " points (" << bode.base_points << " base, "
              << bode.added_points << " adaptive) to " << st.csv << "\n";
  }
  if (!st.plot.path.empty() && !st.json) std::cout << "wrote " << st.plot.path << "\n";
  if (st.json) {
    nlohmann::ordered_json j = io::BodeToJson(bode);
    j["delay_model"] = in.DelayModel();
    std::cout << j.dump(2) << "\n";
  } else if (st.csv.empty() && !st.plot.Requested()) {
    std::cout << io::BodeCsv(bode);
  }
  if (!st.json) {
    for (const std::string& n : bode.notes) std::cerr << "locus: note: " << n << "\n";
  }
  return 0;
}

Runner Setup(CLI::App& sub) {
  auto state = std::make_shared<BodeState>();
  AddFrequencyOptions(
      sub, &state->frequency,
      {.csv = "write omega_rad_s,magnitude_db,phase_deg to FILE", .plot_axes = BodeAxes()});
  sub.add_flag("--closed-loop", state->closed_loop,
               "the closed loop T = L/(1 + L) (unity negative feedback), evaluated from L(jw) "
               "with the delay inside the loop");
  sub.add_flag("--sensitivity", state->sensitivity, "the sensitivity S = 1/(1 + L)");
  return [state] { return RunBode(*state); };
}

}  // namespace

LOCUS_COMMAND(Command{.name = "bode",
                      .description = "magnitude and unwrapped phase on an adaptive grid",
                      .setup = Setup,
                      .order = 31});

}  // namespace locus::cli::bode_command
