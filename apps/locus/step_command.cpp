// `locus step MODEL [--closed-loop] [--gain K] [--time T] [--step DT] [--csv FILE]
// [--json[=FILE]] [--plot FILE]`: the step response of a loop, open or closed, delays exact, with
// MATLAB's stepinfo (locus/sim/time_response.hpp; options in time_response_cli.hpp).
#include <memory>

#include "command.hpp"
#include "time_response_cli.hpp"

namespace locus::cli::step_command {
namespace {

Runner Setup(CLI::App& sub) {
  auto state = std::make_shared<TimeResponseCliState>();
  AddTimeResponseOptions(sub, state.get(), ResponseKind::kStep);
  return [state] { return RunTimeResponse(*state, ResponseKind::kStep); };
}

}  // namespace

LOCUS_COMMAND(Command{
    .name = "step",
    .description = "step response and stepinfo, open or closed loop, delays exact",
    .setup = Setup,
    .order = 45});

}  // namespace locus::cli::step_command
