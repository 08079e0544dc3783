// Option parsing shared by `locus sweep`, `locus solve` and `locus merge`: -p/--set NAME=VALUE,
// file output by extension, and the progress bar. Bad values throw InputError naming the option.
#pragma once

#include <string>
#include <vector>

#include "frequency_options.hpp"
#include "locus/core/error.hpp"
#include "locus/model/expression.hpp"
#include "param_option.hpp"

namespace locus::cli {

/// NAME=VALUE pairs of repeated --set options.
inline Parameters ParseSetOptions(const std::vector<std::string>& items) {
  Parameters out;
  for (const std::string& item : items) {
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw InputError({.input = "--set", .text = item}, "expected NAME=VALUE, e.g. K_v=2");
    }
    const std::string name = item.substr(0, eq);
    if (out.contains(name)) {
      throw InputError({.input = "--set", .key = name, .text = item}, "set twice");
    }
    out[name] = ParseNumber(item.substr(eq + 1), "--set", item);
  }
  return out;
}

/// The parameters fixed by -p NAME=VALUE (`assignments`, ParseParamAssignments: constant
/// expressions) and by --set NAME=VALUE (`set`, its alias: numbers); a name given by both is
/// InputError.
inline Parameters FixedParameters(const std::vector<std::string>& assignments,
                                  const std::vector<std::string>& set) {
  Parameters fixed = ParseParamAssignments(assignments);
  for (const auto& [name, value] : ParseSetOptions(set)) {
    if (fixed.contains(name)) {
      throw InputError({.input = "--set", .key = name},
                       "'" + name + "' is also fixed by -p " + name + "=VALUE: give it once");
    }
    fixed[name] = value;
  }
  return fixed;
}

/// "csv" or "json" from the extension of `path` (case-sensitive .csv/.json), else InputError.
inline std::string OutputFormat(const std::string& path, const std::string& option) {
  const auto ends = [&](const std::string& ext) {
    return path.size() > ext.size() && path.compare(path.size() - ext.size(), ext.size(), ext) == 0;
  };
  if (ends(".csv")) return "csv";
  if (ends(".json")) return "json";
  throw InputError({.input = option, .text = path},
                   "the output format follows the extension: use FILE.csv or FILE.json");
}

/// A one-line progress bar on stderr (the caller checks that stderr is a terminal).
class ProgressBar {
 public:
  explicit ProgressBar(std::string what);
  void Update(std::size_t done, std::size_t total);
  ~ProgressBar();

 private:
  std::string what_;
  double start_s_ = 0.0;
  bool drawn_ = false;
};

}  // namespace locus::cli
