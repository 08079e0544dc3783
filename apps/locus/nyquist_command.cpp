// `locus nyquist MODEL [--delay exact|pade:N] [--range WMIN:WMAX] [--points N] [--json]
//  [--csv FILE] [--plot FILE] [--show]`: the Nyquist curve L(j omega), omega > 0, on the adaptive
// Bode grid (locus/frequency/frequency_curves.hpp), with the exact delay or its [N/N] Pade
// approximant. A summary table by default (range, points, the crossings of the negative real axis
// with their gain margins, the closed-loop verdict of `locus margins`); --json prints the schema of
// locus/io/curves_io.hpp, --csv FILE writes "omega_rad_s,real,imag". --plot draws L(j omega)
// and its mirror image with the critical point -1 and the unit circle.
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

namespace locus::cli::nyquist_command {
namespace {

const CurveCommand<NyquistData> kNyquist {
  .what = "Nyquist", .csv_columns = "omega_rad_s,real,imag",
  .curve = [](const TransferFunction& loop, const BodeOptions& o) { return NyquistCurve(loop, o); },
  .frd_curve = [](const FrequencyResponseData& d, double lo,
                  double hi) { return FrdNyquist(d, lo, hi); },
  .sparse_curve = [](const ResponseFunction& loop,
                     const BodeOptions& o) { return NyquistCurve(loop, o); },
  .csv = [](const NyquistData& d) { return io::NyquistCsv(d); },
  .json = [](const NyquistData& d) { return io::NyquistToJson(d); },
#if LOCUS_HAVE_PLOTS
  .figure = [](const NyquistData& d, std::string title) -> plots::Figure {
    return NyquistFigure(d, std::move(title));
  },
#endif
};

Runner Setup(CLI::App& sub) {
  auto state = std::make_shared<FrequencyCommandOptions>();
  AddFrequencyOptions(sub, state.get(),
                      {.json = "print the curve as JSON",
                       .csv = "write omega_rad_s,real,imag to FILE",
                       .plot_axes = NyquistAxes()});
  return [state] { return RunCurveCommand(*state, kNyquist); };
}

}  // namespace

LOCUS_COMMAND(Command{.name = "nyquist",
                      .description = "Nyquist curve of L(j omega) (MATLAB nyquist)",
                      .setup = Setup,
                      .order = 32});

}  // namespace locus::cli::nyquist_command
