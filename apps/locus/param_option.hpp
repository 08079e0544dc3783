// `-p, --param NAME=VALUE` for every command that takes a MODEL: values for the names an
// expression uses, or overrides of a scenario's [parameters] / a built-in scenario's parameters.
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "locus/model/expression.hpp"

namespace locus::cli {

/// Adds the repeatable option -p,--param to `sub`; the raw assignments go to *assignments.
void AddParamOption(CLI::App& sub, std::vector<std::string>* assignments,
                    const std::string& help =
                        "a value for a name used in MODEL, or an override of a "
                        "scenario parameter (repeatable)");

/// Parses NAME=VALUE assignments; VALUE is any constant expression ("0.5", "1/3", "0x1p-2").
/// A later assignment of a name replaces an earlier one. Throws InputError naming
/// "--param NAME" and the text for a missing '=', an empty name, or a value that is not a
/// constant.
Parameters ParseParamAssignments(const std::vector<std::string>& assignments);

}  // namespace locus::cli
