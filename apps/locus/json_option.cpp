#include "json_option.hpp"

#include <cstring>

namespace locus::cli {

CLI::Option* AddJsonOption(CLI::App& sub, JsonTarget* target, const std::string& what) {
  // "{-}": the value of a bare --json; --json=FILE gives FILE.
  return sub
      .add_flag("--json{-}", target->value,
                "print " + what + " on stdout instead of the table; --json=FILE writes it to FILE")
      ->option_text("[=FILE]");
}

void StageJson(const JsonTarget& target, const std::string& text, StagedOutputs* outputs) {
  if (target.Requested() && !target.ToStdout()) outputs->WriteText(target.value, text);
}

std::string JsonSpaceHint(int argc, char** argv, const std::string& error) {
  if (error.find("not expected") != std::string::npos) {
    for (int i = 1; i + 1 < argc; ++i) {
      if (std::strcmp(argv[i], "--json") != 0) continue;
      const std::string next = argv[i + 1];
      if (next.size() > 5 && next.compare(next.size() - 5, 5, ".json") == 0) {
        return "--json takes its file after '=': --json=" + next;
      }
    }
  }
  if (error.find("--json") == std::string::npos) return "";
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--json=", 7) == 0) {
      return "this command's --json prints on stdout and takes no file (use > FILE)";
    }
  }
  return "";
}

}  // namespace locus::cli
