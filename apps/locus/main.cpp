// The `locus` command: global options, subcommand dispatch and the exit-code contract
// (0 success, 1 numerical failure, 2 bad input). Subcommands register themselves (command.hpp).
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "command.hpp"
#include "json_option.hpp"
#include "locus/core/error.hpp"
#include "vocabulary.hpp"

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

  app.formatter(MakeHelpFormatter());  // inherited by every subcommand added below

  auto commands = Registry();
  std::stable_sort(commands.begin(), commands.end(),
                   [](const Command& a, const Command& b) { return a.order < b.order; });
  std::vector<std::pair<CLI::App*, Runner>> runners;
  std::vector<std::string> names;
  for (const auto& c : commands) {
    CLI::App* sub = app.add_subcommand(c.name, c.description);
    names.push_back(c.name);
    for (const auto& alias : CommandAliases(c.name)) {
      sub->alias(alias);
      names.push_back(alias);
    }
    runners.emplace_back(sub, c.setup(*sub));
  }

  // A first word that is neither an option nor a subcommand: name it and suggest the nearest.
  if (argc > 1 && argv[1][0] != '-' &&
      std::find(names.begin(), names.end(), argv[1]) == names.end()) {
    std::cerr << "locus: error: unknown command '" << argv[1] << "'";
    const std::string nearest = NearestName(argv[1], names);
    if (!nearest.empty()) std::cerr << "; did you mean '" << nearest << "'?";
    std::cerr << " (locus --help lists the commands)\n";
    return 2;
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help, --version
  } catch (const CLI::ParseError& e) {
    // As every other bad input: "locus: error: ...", exit 2, and where the options are listed.
    const std::vector<CLI::App*> parsed = app.get_subcommands();
    const std::string help =
        parsed.empty() ? "locus --help" : "locus " + parsed.front()->get_name() + " --help";
    const std::string hint = JsonSpaceHint(argc, argv, e.what());
    std::cerr << "locus: error: " << e.what() << (hint.empty() ? "" : "; " + hint) << " (" << help
              << " lists the options)\n";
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
