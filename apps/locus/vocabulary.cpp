// The command line's vocabulary: value placeholders in help, subcommand aliases, suggestions.
#include "vocabulary.hpp"

#include <algorithm>
#include <array>
#include <sstream>
#include <utility>

namespace locus::cli {
namespace {

// Placeholders by long option name. An option whose code already names its value (type_name
// other than CLI11's own TEXT, INT, UINT, FLOAT, BOOLEAN) keeps that name.
constexpr std::array<std::pair<std::string_view, std::string_view>, 41> kPlaceholders{{
    {"at-gain", "K"},
    {"at-point", "RE,IM"},
    {"band", "LO:HI"},
    {"bracket", "LO:HI"},
    {"components", "N"},
    {"csv", "FILE"},
    {"delay", "exact|pade:N"},
    {"dwell", "SECONDS"},
    {"fig7-gain", "K"},
    {"find", "NAME"},
    {"forcing-csv", "FILE"},
    {"gain", "K"},
    {"gains", "LO:HI"},
    {"input", "FILE"},
    {"jobs", "N"},
    {"json", "FILE"},
    {"max-evaluations", "N"},
    {"num-order", "M"},
    {"out", "DIR"},
    {"pade", "N"},
    {"param", "NAME=VALUE"},
    {"phase-error-deg", "DEG"},
    {"points", "N"},
    {"range", "LO:HI"},
    {"rate-limit", "X"},
    {"rel-tol", "TOL"},
    {"remnant-filter", "H(s)"},
    {"remnant-rms", "X"},
    {"saturation", "X"},
    {"seed", "N"},
    {"shelf", "RAD_S"},
    {"skew", "SIGMA"},
    {"step", "SECONDS"},
    {"such-that", "MEASURE=VALUE"},
    {"time", "SECONDS"},
    {"warmup", "SECONDS"},
    {"window", "RE_MIN:RE_MAX,IM_MIN:IM_MAX"},
    {"wn", "W1,W2,..."},
    {"xlim", "LO:HI"},
    {"ylim", "LO:HI"},
    {"zeta", "Z1,Z2,..."},
}};

bool IsCli11Type(std::string_view type) {
  return type == "TEXT" || type == "INT" || type == "UINT" || type == "FLOAT" ||
         type == "BOOLEAN" || type == "NUMBER" || type == "POSITIVE" || type == "NONNEGATIVE";
}

std::string_view Lookup(std::string_view name) {
  for (const auto& [key, value] : kPlaceholders) {
    if (key == name) return value;
  }
  return {};
}

class HelpFormatter : public CLI::Formatter {
 public:
  std::string make_option_name(const CLI::Option* opt, bool positional) const override {
    // A flag's default value ("--json{-}") is not part of its name.
    std::string name = CLI::Formatter::make_option_name(opt, positional);
    for (std::size_t open = name.find('{'); open != std::string::npos; open = name.find('{')) {
      const std::size_t close = name.find('}', open);
      if (close == std::string::npos) break;
      name.erase(open, close - open + 1);
    }
    return name;
  }
  std::string make_option_opts(const CLI::Option* opt) const override {
    std::ostringstream out;
    const std::string& text = opt->get_option_text();
    if (text.rfind("[=", 0) == 0) return text;  // an optional value: --json[=FILE]
    if (!text.empty()) return " " + text;
    // A flag (CLI11 gives it expected(0) but a type size of 1) takes no value: no placeholder.
    if (opt->get_type_size() != 0 && opt->get_expected_max() != 0) {
      // A positional is named by its own name (MODEL, T, N): no second placeholder.
      if (opt->nonpositional()) out << " " << ValuePlaceholder(*opt);
      if (opt->get_expected_max() == CLI::detail::expected_max_vector_size) out << " ...";
      if (opt->get_required()) out << " REQUIRED";
    }
    return out.str();
  }
};

// Damerau-Levenshtein distance (optimal string alignment).
std::size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[a.size()][b.size()];
}

}  // namespace

std::string ValuePlaceholder(const CLI::Option& opt) {
  if (opt.get_type_size() == 0 || opt.get_expected_max() == 0) return "";  // a flag
  std::string type = opt.get_type_name();
  // CLI11 appends each validator's description after a colon ("INT:INT in [0 - 4096]").
  const std::string base = type.substr(0, type.find(':'));
  if (!base.empty() && !IsCli11Type(base)) return base;
  const std::string_view named = Lookup(opt.get_single_name());
  if (!named.empty()) return std::string(named);
  if (base == "INT" || base == "UINT") return "N";
  if (base == "TEXT") return "VALUE";
  return "X";
}

std::shared_ptr<CLI::Formatter> MakeHelpFormatter() {
  return std::make_shared<HelpFormatter>();
}

std::vector<std::string> CommandAliases(std::string_view command) {
  if (command == "margins") return {"margin", "allmargin"};
  return {};
}

std::string NearestName(std::string_view word, const std::vector<std::string>& names) {
  std::string best;
  std::size_t best_distance = word.size() / 3 + 2;  // beyond this a name is no likely typo
  for (const auto& name : names) {
    std::size_t distance = EditDistance(word, name);
    if (word.size() >= 3 && (name.find(word) != std::string::npos ||
                             std::string_view(word).find(name) != std::string_view::npos)) {
      distance = std::min(distance, std::size_t{1});
    }
    if (distance < best_distance) {
      best_distance = distance;
      best = name;
    }
  }
  return best;
}

}  // namespace locus::cli
