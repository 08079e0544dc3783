// `locus impulse MODEL [--closed-loop] [--gain K] [--time T] [--step DT] [--csv FILE]
// [--json[=FILE]] [--plot FILE]`: the impulse response of a loop, open or closed, delays exact,
// with its peak (locus/sim/time_response.hpp; options in time_response_cli.hpp).
#include <memory>

#include "command.hpp"
#include "time_response_cli.hpp"

namespace locus::cli::impulse_command {
namespace {

Runner Setup(CLI::App& sub) {
  auto state = std::make_shared<TimeResponseCliState>();
  AddTimeResponseOptions(sub, state.get(), ResponseKind::kImpulse);
  return [state] { return RunTimeResponse(*state, ResponseKind::kImpulse); };
}

}  // namespace

LOCUS_COMMAND(Command{.name = "impulse",
                      .description = "impulse response, open or closed loop, delays exact",
                      .setup = Setup,
                      .order = 46});

}  // namespace locus::cli::impulse_command
