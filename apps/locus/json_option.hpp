// `--json[=FILE]`: the JSON of a command that prints a table. Every command's bare `--json`
// prints its JSON on standard output instead of the table; the commands that also take
// `--json=FILE` (damp, pzmap, step, impulse, lsim) write it to FILE instead, staged with the
// other outputs (all or nothing), and print the table as usual. The file is named after '='
// only: a flag never takes the next word, which stays the MODEL.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "staged_outputs.hpp"

namespace locus::cli {

/// What --json[=FILE] asked for: "" nothing, "-" standard output, else the file.
struct JsonTarget {
  std::string value;
  bool Requested() const { return !value.empty(); }
  bool ToStdout() const { return value == "-"; }
};

/// Adds `--json[=FILE]` to `sub`; `what` names the JSON's content ("{\"poles\": [...], ...}").
CLI::Option* AddJsonOption(CLI::App& sub, JsonTarget* target, const std::string& what);

/// Stages `text` for the file of `target` (nothing for standard output or when not asked).
void StageJson(const JsonTarget& target, const std::string& text, StagedOutputs* outputs);

/// The hint for a parse error caused by --json: `--json FILE.json` written with a space (the
/// FILE was taken as the MODEL and the MODEL left over), or `--json=FILE` given to a command
/// whose --json only prints. `error` is the parse error's text: the first hint is given only for
/// an argument that was not expected, the second only for an error about --json. Empty
/// otherwise.
std::string JsonSpaceHint(int argc, char** argv, const std::string& error);

}  // namespace locus::cli
