// One vocabulary for the `locus` command line: the placeholders its help shows for option values
// (FILE, N, LO:HI instead of CLI11's TEXT, INT, FLOAT), the MATLAB names accepted for subcommands
// (margin, allmargin) and the nearest known name for a mistyped subcommand.
#pragma once

#include <CLI/CLI.hpp>

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace locus::cli {

/// The help formatter of every subcommand: option values are named as a person would name them
/// (a table by option name, e.g. --csv FILE, --range LO:HI, --delay exact|pade:N, else N for an
/// integer and X for a number), a positional by its own name.
std::shared_ptr<CLI::Formatter> MakeHelpFormatter();

/// The placeholder for the value of option `opt` (empty for a flag).
std::string ValuePlaceholder(const CLI::Option& opt);

/// Other names a subcommand answers to (MATLAB's: margin and allmargin for margins).
std::vector<std::string> CommandAliases(std::string_view command);

/// The known name nearest to `word` (edit distance with transpositions, or a name that contains
/// the word or is contained in it), or "" when none is near enough to be a likely typo.
std::string NearestName(std::string_view word, const std::vector<std::string>& names);

}  // namespace locus::cli
