// `locus scenarios [--json] [--csv FILE]`: the built-in scenarios with their one-line
// descriptions, their parameters and defaults, and (with --json) their assumptions. --csv FILE
// writes scenario,parameter,default,description, one row per parameter (atomically).
#include <iostream>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "locus/io/io.hpp"
#include "locus/pilot/scenarios.hpp"

namespace locus::cli::scenarios_command {
namespace {

constexpr std::size_t kLineWidth = 100;

std::string DefaultText(const pilot::ScenarioParameter& p) {
  return p.default_value ? locus::Format(*p.default_value) : "(unused)";
}

void PrintText(std::ostream& out) {
  for (const auto& s : pilot::ListBuiltinScenarios()) {
    out << s.name << "  " << s.description << "\n";
    std::string line = "    ";
    for (const auto& p : s.parameters) {
      const std::string item = p.name + "=" + DefaultText(p);
      if (line.size() > 4 && line.size() + 1 + item.size() > kLineWidth) {
        out << line << "\n";
        line = "    ";
      }
      line += (line.size() > 4 ? " " : "") + item;
    }
    out << line << "\n";
  }
  out << "A name is accepted wherever a MODEL is; `locus scenarios --json` adds the meaning of "
         "each parameter and the assumptions.\n";
}

nlohmann::ordered_json ToJson() {
  auto list = nlohmann::ordered_json::array();
  for (const auto& s : pilot::ListBuiltinScenarios()) {
    auto parameters = nlohmann::ordered_json::array();
    for (const auto& p : s.parameters) {
      parameters.push_back({{"name", p.name},
                            {"default", p.default_value ? nlohmann::ordered_json(*p.default_value)
                                                        : nlohmann::ordered_json(nullptr)},
                            {"description", p.description}});
    }
    list.push_back({{"name", s.name},
                    {"description", s.description},
                    {"parameters", parameters},
                    {"assumptions", s.assumptions}});
  }
  return {{"scenarios", list},
          {"note", "a parameter default of null is '—' in Table 1: not used by that row"}};
}

// scenario,parameter,default,description: one row per parameter (default empty when unused).
std::string ToCsv() {
  const auto quote = [](const std::string& t) {
    std::string q = "\"";
    for (char c : t) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  std::string out = "scenario,parameter,default,description\n";
  for (const auto& s : pilot::ListBuiltinScenarios()) {
    for (const auto& p : s.parameters) {
      out += s.name + "," + p.name + "," +
             (p.default_value ? locus::Format(*p.default_value, 17) : std::string()) + "," +
             quote(p.description) + "\n";
    }
  }
  return out;
}

}  // namespace

LOCUS_COMMAND(Command{
    .name = "scenarios",
    .description = "List the built-in scenarios (Hess 1983, Table 1 rows and Fig. 13)",
    .setup = [](CLI::App& sub) -> Runner {
      auto json = std::make_shared<bool>(false);
      auto csv = std::make_shared<std::string>();
      sub.add_flag("--json", *json, "print JSON: names, descriptions, parameters, assumptions");
      sub.add_option("--csv", *csv,
                     "write scenario,parameter,default,description to FILE (one row per "
                     "parameter)");
      return [json, csv]() {
        if (!csv->empty()) {
          io::WriteFileAtomic(*csv, ToCsv());
          if (!*json) {
            std::cout << "wrote " << *csv << "\n";
            return 0;
          }
        }
        if (*json) {
          std::cout << ToJson().dump(2) << "\n";
        } else {
          PrintText(std::cout);
        }
        return 0;
      };
    },
    .order = 90,
});

}  // namespace locus::cli::scenarios_command
