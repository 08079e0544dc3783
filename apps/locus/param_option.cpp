#include "param_option.hpp"

#include "locus/core/error.hpp"
#include "locus/core/transfer_function.hpp"

namespace locus::cli {

void AddParamOption(CLI::App& sub, std::vector<std::string>* assignments, const std::string& help) {
  sub.add_option("-p,--param", *assignments, help);
}

Parameters ParseParamAssignments(const std::vector<std::string>& assignments) {
  Parameters parameters;
  for (const std::string& assignment : assignments) {
    const std::size_t eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw InputError({.input = "--param", .text = assignment}, "expected NAME=VALUE");
    }
    const std::string name = assignment.substr(0, eq);
    const std::string input = "--param " + name;
    const TransferFunction value = ParseTransferFunction(assignment.substr(eq + 1), {}, input);
    if (value.Num().Degree() > 0 || value.Den().Degree() != 0 || value.HasDelay()) {
      throw InputError({.input = input, .text = assignment.substr(eq + 1)},
                       "a parameter value must be a constant (no s, no exp)");
    }
    if (parameters.contains(name)) {
      throw InputError({.input = "--param", .key = name, .text = assignment},
                       "'" + name + "' is given twice: give each parameter once");
    }
    parameters[name] = value.Num().IsZero() ? 0.0 : value.Num()[0] / value.Den()[0];
  }
  return parameters;
}

}  // namespace locus::cli
