// A MODEL argument with the [analysis] options of a scenario file, and the choice between those
// and the command line.
//
// When MODEL is a scenario file (*.toml), every command takes the [analysis] keys it uses
// (delay, range_rad_s, points, gains, at_gain) from the file unless its own option is given on
// the command line; AnalysisChoices records which value came from where and says it in one line
// ("locus: analysis: ..." on stderr), with the keys of the file that this command does not use.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "locus/model/expression.hpp"
#include "locus/scenario/model_source.hpp"
#include "locus/scenario/resolve.hpp"
#include "locus/scenario/scenario.hpp"

namespace locus::cli {

struct ModelInput {
  ModelSource model;
  std::optional<Scenario> scenario;  ///< set when MODEL is a scenario file
};

/// The model of a MODEL already parsed (locus/scenario/resolve.hpp), keeping the parsed scenario
/// of a scenario file; a sparse model is refused, naming the commands that accept one (bode,
/// margins). Throws like BuildModel.
ModelInput LoadModelInput(const ModelSpec& spec, const Parameters& parameters = {});
/// ParseModelSpec(spec), then the above: MODEL text is parsed once.
ModelInput LoadModelInput(const std::string& spec, const Parameters& parameters = {});

/// Picks each analysis option: the command line when given, else the scenario's [analysis] key,
/// else the command's default; remembers the source of each for Summary().
class AnalysisChoices {
 public:
  explicit AnalysisChoices(const std::optional<Scenario>& scenario);

  /// "exact" or "pade:N" from --delay (`cli`, empty when not given) or analysis.delay.
  /// Returns the Pade order, 0 for exact.
  int Delay(const std::string& cli, const std::string& option = "--delay");
  /// The same choice when the command's option is an order (rlocus --pade N).
  std::optional<int> PadeOrder(std::optional<int> cli, const std::string& option = "--pade");
  /// --range WMIN:WMAX or analysis.range_rad_s; empty: the default range.
  std::optional<std::pair<double, double>> Range(const std::string& cli);
  /// --points N or analysis.points; empty: the default.
  std::optional<int> Points(const std::string& cli, int max_points);
  /// --gains KMIN:KMAX (already parsed by the caller, `cli_given`) or analysis.gains.
  std::optional<std::pair<double, double>> Gains(bool cli_given);
  /// --at-gain K or analysis.at_gain.
  std::optional<double> AtGain(std::optional<double> cli);

  /// One line saying which value each option took and where from, and which [analysis] keys
  /// this command does not use; empty when MODEL is not a scenario file.
  std::string Summary() const;
  /// Prints Summary() to stderr as "locus: analysis: ..." when not empty.
  void Report() const;

 private:
  void Note(const std::string& key, const std::string& value, const std::string& source);
  const Scenario* scenario_ = nullptr;
  std::vector<std::string> used_;  ///< "delay = pade:4 (file)"
  std::vector<std::string> consumed_keys_;
};

}  // namespace locus::cli
