#include "model_input.hpp"

#include <iostream>

#include "frequency_options.hpp"
#include "locus/core/format.hpp"

namespace locus::cli {
namespace {

std::string Pair(const std::pair<double, double>& p) {
  return "[" + locus::Format(p.first) + ", " + locus::Format(p.second) + "]";
}

// Which [analysis] keys the file sets (delay counts when it is not the default "exact").
std::vector<std::string> KeysSet(const ScenarioAnalysis& a) {
  std::vector<std::string> keys;
  if (a.delay != "exact") keys.push_back("delay");
  if (a.range_rad_s) keys.push_back("range_rad_s");
  if (a.points) keys.push_back("points");
  if (a.gains) keys.push_back("gains");
  if (a.at_gain) keys.push_back("at_gain");
  return keys;
}

// analysis.delay as a Pade order (0: exact); an order out of range names the file and key.
int ScenarioDelay(const Scenario& sc) {
  try {
    return ParseDelayModel(sc.analysis.delay);
  } catch (const InputError& e) {
    throw InputError({.input = sc.file, .key = "analysis.delay", .text = sc.analysis.delay},
                     e.message());
  }
}

}  // namespace

ModelInput LoadModelInput(const ModelSpec& spec, const Parameters& parameters) {
  if (spec.kind == ModelSpec::Kind::kScenarioFile && spec.IsSparse()) {
    // Its transfer function is left zero: analysing that would print G = 0 as if right.
    throw InputError({.input = spec.text, .line = spec.scenario->model_line, .key = "model"},
                     "the scenario holds a sparse state-space model (" + spec.scenario->model_kind +
                         "): only `locus bode`, `locus margins`, `locus nyquist` and `locus "
                         "nichols` accept one");
  }
  if (spec.kind == ModelSpec::Kind::kMassChain) {
    (void)ParseDenseModelSpec(spec.text, spec.input_name);  // throws: the one wording
  }
  ModelInput in;
  in.model = BuildModel(spec, parameters);
  in.scenario = spec.scenario;
  return in;
}

ModelInput LoadModelInput(const std::string& spec, const Parameters& parameters) {
  return LoadModelInput(ParseDenseModelSpec(spec), parameters);
}

AnalysisChoices::AnalysisChoices(const std::optional<Scenario>& scenario)
    : scenario_(scenario ? &*scenario : nullptr) {}

void AnalysisChoices::Note(const std::string& key, const std::string& value,
                           const std::string& source) {
  used_.push_back(key + " = " + value + " (" + source + ")");
}

int AnalysisChoices::Delay(const std::string& cli, const std::string& option) {
  consumed_keys_.push_back("delay");
  if (!cli.empty()) {
    const int order = ParseDelayModel(cli);
    Note("delay", cli, option);
    return order;
  }
  if (scenario_ == nullptr) return 0;
  const std::string& d = scenario_->analysis.delay;
  Note("delay", d, d == "exact" ? "default" : "[analysis]");
  return ScenarioDelay(*scenario_);
}

std::optional<int> AnalysisChoices::PadeOrder(std::optional<int> cli, const std::string& option) {
  consumed_keys_.push_back("delay");
  if (cli) {
    Note("delay", "pade:" + std::to_string(*cli), option);
    return cli;
  }
  if (scenario_ == nullptr) return std::nullopt;
  const std::string& d = scenario_->analysis.delay;
  if (d == "exact") {
    Note("delay", d, "default");
    return std::nullopt;
  }
  Note("delay", d, "[analysis]");
  return ScenarioDelay(*scenario_);
}

std::optional<std::pair<double, double>> AnalysisChoices::Range(const std::string& cli) {
  consumed_keys_.push_back("range_rad_s");
  if (!cli.empty()) {
    const auto r = ParseRange(cli);
    Note("range_rad_s", Pair(r), "--range");
    return r;
  }
  if (scenario_ == nullptr) return std::nullopt;
  if (scenario_->analysis.range_rad_s) {
    Note("range_rad_s", Pair(*scenario_->analysis.range_rad_s), "[analysis]");
    return scenario_->analysis.range_rad_s;
  }
  Note("range_rad_s", "from the model", "default");
  return std::nullopt;
}

std::optional<int> AnalysisChoices::Points(const std::string& cli, int max_points) {
  consumed_keys_.push_back("points");
  if (!cli.empty()) {
    const int n = ParseCount(cli, "--points", 2, max_points);
    Note("points", std::to_string(n), "--points");
    return n;
  }
  if (scenario_ == nullptr) return std::nullopt;
  if (scenario_->analysis.points) {
    const int n = *scenario_->analysis.points;
    if (n > max_points) {
      throw InputError(
          {.input = scenario_->file, .key = "analysis.points", .text = std::to_string(n)},
          "at most " + std::to_string(max_points) + " points");
    }
    Note("points", std::to_string(n), "[analysis]");
    return n;
  }
  Note("points", "default", "default");
  return std::nullopt;
}

std::optional<std::pair<double, double>> AnalysisChoices::Gains(bool cli_given) {
  consumed_keys_.push_back("gains");
  if (cli_given) {
    used_.push_back("gains from --gains");
    return std::nullopt;
  }
  if (scenario_ == nullptr) return std::nullopt;
  if (scenario_->analysis.gains) {
    Note("gains", Pair(*scenario_->analysis.gains), "[analysis]");
    return scenario_->analysis.gains;
  }
  Note("gains", "automatic", "default");
  return std::nullopt;
}

std::optional<double> AnalysisChoices::AtGain(std::optional<double> cli) {
  consumed_keys_.push_back("at_gain");
  if (cli) {
    if (scenario_ != nullptr) Note("at_gain", locus::Format(*cli), "--at-gain");
    return cli;
  }
  if (scenario_ == nullptr) return std::nullopt;
  if (scenario_->analysis.at_gain) {
    Note("at_gain", locus::Format(*scenario_->analysis.at_gain), "[analysis]");
    return scenario_->analysis.at_gain;
  }
  Note("at_gain", "the nominal gain", "default");
  return std::nullopt;
}

std::string AnalysisChoices::Summary() const {
  if (scenario_ == nullptr) return "";
  std::string out = scenario_->file + ": ";
  for (std::size_t i = 0; i < used_.size(); ++i) out += (i ? "; " : "") + used_[i];
  if (used_.empty()) out += "no analysis options apply to this command";
  std::string unused;
  for (const std::string& k : KeysSet(scenario_->analysis)) {
    bool consumed = false;
    for (const std::string& c : consumed_keys_) consumed = consumed || c == k;
    if (!consumed) unused += (unused.empty() ? "analysis." : ", analysis.") + k;
  }
  if (!unused.empty()) out += "; not used by this command: " + unused;
  return out;
}

void AnalysisChoices::Report() const {
  const std::string s = Summary();
  if (!s.empty()) std::cerr << "locus: analysis: " << s << "\n";
}

}  // namespace locus::cli
