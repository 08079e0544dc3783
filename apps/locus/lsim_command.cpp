// `locus lsim MODEL --input FILE.csv [--closed-loop] [--gain K] [--csv FILE]
// [--json[=FILE]] [--plot FILE]`: the response of a loop, open or closed, delays exact, to a
// sampled input (columns time_s,u; linear between samples) (locus/sim/time_response.hpp; options in
// time_response_cli.hpp).
#include <memory>

#include "command.hpp"
#include "time_response_cli.hpp"

namespace locus::cli::lsim_command {
namespace {

Runner Setup(CLI::App& sub) {
  auto state = std::make_shared<TimeResponseCliState>();
  AddTimeResponseOptions(sub, state.get(), ResponseKind::kInput);
  return [state] { return RunTimeResponse(*state, ResponseKind::kInput); };
}

}  // namespace

LOCUS_COMMAND(Command{.name = "lsim",
                      .description = "response to a sampled input (CSV time_s,u), delays exact",
                      .setup = Setup,
                      .order = 47});

}  // namespace locus::cli::lsim_command
