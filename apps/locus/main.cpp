// The `locus` command: global options, subcommand dispatch and the exit-code contract
// (0 success, 1 numerical failure, 2 bad input). Subcommands register themselves (command.hpp).
#include <algorithm>
#include <cstdio>
#include <iostream>

#include "command.hpp"
#include "locus/core/error.hpp"

#ifndef LOCUS_VERSION
#define LOCUS_VERSION "unknown"
#endif

namespace locus::cli {
std::vector<Command>& Registry() {
  static std::vector<Command> commands;
  return commands;
}
}  // namespace locus::cli

int main(int argc, char** argv) {
  using namespace locus::cli;
  CLI::App app{"locus: root-locus and stability analysis of pilot/vehicle systems", "locus"};
  app.set_version_flag("--version", std::string("locus ") + LOCUS_VERSION);
  app.require_subcommand(1);
  app.fallthrough(false);

  auto commands = Registry();
  std::stable_sort(commands.begin(), commands.end(),
                   [](const Command& a, const Command& b) { return a.order < b.order; });
  std::vector<std::pair<CLI::App*, Runner>> runners;
  for (const auto& c : commands) {
    CLI::App* sub = app.add_subcommand(c.name, c.description);
    runners.emplace_back(sub, c.setup(*sub));
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help, --version
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }

  try {
    for (auto& [sub, run] : runners) {
      if (sub->parsed()) return run();
    }
  } catch (const locus::InputError& e) {
    std::cerr << "locus: error: " << e.what() << "\n";
    return 2;
  } catch (const locus::NumericalError& e) {
    std::cerr << "locus: numerical failure: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "locus: internal error: " << e.what() << "\n";
    return 1;
  }
  return 2;
}
