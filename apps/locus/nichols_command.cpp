// `locus nichols MODEL [--delay exact|pade:N] [--range WMIN:WMAX] [--points N] [--json]
//  [--csv FILE] [--plot FILE] [--show]`: the Nichols curve, magnitude (dB) against unwrapped
// phase (deg) of L(j omega) on the adaptive Bode grid (locus/frequency/frequency_curves.hpp), exact
// delay or its [N/N] Pade approximant. A summary table by default (range, points, the crossovers
// with their margins, the closed-loop verdict of `locus margins`); --json prints the schema of
// locus/io/curves_io.hpp, --csv FILE writes "omega_rad_s,phase_deg,magnitude_db". --plot draws
// the curve with the critical points and the closed-loop M contours.
// A scenario file's [analysis] delay, range_rad_s and points apply unless given here. Bad
// options exit 2 naming the option; no file is written when the command fails.
#include <memory>
#include <string>

#include "command.hpp"
#include "figures.hpp"
#include "frequency_command.hpp"
#include "locus/frequency/frd.hpp"
#include "locus/frequency/frequency_curves.hpp"
#include "locus/io/curves_io.hpp"

namespace locus::cli::nichols_command {
namespace {

const CurveCommand<BodeData> kNichols {
  .what = "Nichols", .csv_columns = "omega_rad_s,phase_deg,magnitude_db",
  .curve = [](const TransferFunction& loop, const BodeOptions& o) { return NicholsCurve(loop, o); },
  .frd_curve = [](const FrequencyResponseData& d, double lo,
                  double hi) { return FrdBode(d, lo, hi); },
  .sparse_curve = [](const ResponseFunction& loop,
                     const BodeOptions& o) { return NicholsCurve(loop, o); },
  .csv = [](const BodeData& d) { return io::NicholsCsv(d); },
  .json = [](const BodeData& d) { return io::NicholsToJson(d); },
#if LOCUS_HAVE_PLOTS
  .figure = [](const BodeData& d, std::string title) -> plots::Figure {
    return NicholsFigure(d, std::move(title));
  },
#endif
};

Runner Setup(CLI::App& sub) {
  auto state = std::make_shared<FrequencyCommandOptions>();
  AddFrequencyOptions(sub, state.get(),
                      {.json = "print the curve as JSON",
                       .csv = "write omega_rad_s,phase_deg,magnitude_db to FILE",
                       .plot_axes = NicholsAxes()});
  return [state] { return RunCurveCommand(*state, kNichols); };
}

}  // namespace

LOCUS_COMMAND(Command{.name = "nichols",
                      .description = "Nichols curve of L(j omega) (MATLAB nichols)",
                      .setup = Setup,
                      .order = 33});

}  // namespace locus::cli::nichols_command
