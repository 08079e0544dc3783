// `locus bode MODEL [--range WMIN:WMAX] [--points N] [--csv FILE] [--json]`: magnitude (dB) and
// unwrapped phase (deg) of L(j omega) with the exact delay, on the adaptive grid of
// locus/frequency.hpp (denser near resonances and crossovers). CSV
// "omega_rad_s,magnitude_db,phase_deg" on stdout by default; --csv FILE writes it to FILE
// (atomically) instead; --json prints JSON. Bad options exit 2 naming the option, and no file
// is written.
#include <iostream>
#include <memory>
#include <string>

#include "command.hpp"
#include "frequency_options.hpp"
#include "locus/frequency.hpp"
#include "locus/io.hpp"
#include "locus/io/margins_io.hpp"
#include "locus/model_source.hpp"
#include "locus/sparse_model.hpp"
#include "locus/tolerances.hpp"

namespace locus::cli {
namespace {

int RunBode(const std::string& spec, const std::string& range, const std::string& points,
            const std::string& csv, bool json) {
  BodeOptions options;
  if (!range.empty()) {
    const auto [lo, hi] = ParseRange(range);
    options.omega_min_rad_s = lo;
    options.omega_max_rad_s = hi;
  }
  if (!points.empty()) options.points = ParseCount(points, "--points", 2, tol::kBodeMaxPoints);
  const ModelSource model = LoadAnyModel(spec, "MODEL");
  const BodeData bode = Bode(model, options);
  if (!csv.empty()) {
    io::WriteFileAtomic(csv, io::BodeCsv(bode));
    if (!json) {
      std::cout << "wrote " << bode.omega_rad_s.size() << " points (" << bode.base_points
                << " base, " << bode.added_points << " adaptive) to " << csv << "\n";
    }
  }
  if (json) {
    std::cout << io::BodeToJson(bode).dump(2) << "\n";
  } else if (csv.empty()) {
    std::cout << io::BodeCsv(bode);
  }
  if (!json) {
    for (const std::string& n : bode.notes) std::cerr << "locus: note: " << n << "\n";
  }
  return 0;
}

Runner Setup(CLI::App& sub) {
  struct State {
    std::string model;
    std::string range;
    std::string points;
    std::string csv;
    bool json = false;
  };
  auto state = std::make_shared<State>();
  sub.add_option("MODEL", state->model,
                 "open loop L(s): an expression, a built-in scenario or a scenario file")
      ->required();
  sub.add_option("--range", state->range, "WMIN:WMAX in rad/s (default: from the model)");
  sub.add_option("--points", state->points,
                 "base log-spaced points (default " + std::to_string(tol::kBodeDefaultPoints) +
                     "); the adaptive grid adds more");
  sub.add_option("--csv", state->csv, "write omega_rad_s,magnitude_db,phase_deg to FILE");
  sub.add_flag("--json", state->json, "print JSON");
  return [state] {
    return RunBode(state->model, state->range, state->points, state->csv, state->json);
  };
}

}  // namespace

LOCUS_COMMAND(Command{.name = "bode",
                      .description = "magnitude and unwrapped phase on an adaptive grid",
                      .setup = Setup,
                      .order = 31});

}  // namespace locus::cli
