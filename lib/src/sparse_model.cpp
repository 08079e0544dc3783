// Sparse models as MODEL arguments: Matrix Market reader, mass-chain specs, pilot factors,
// LoadAnyModel and the Bode/Margins dispatch.
#include "locus/sparse_model.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "locus/error.hpp"
#include "locus/expression.hpp"
#include "locus/io.hpp"
#include "locus/pade.hpp"
#include "locus/pilot/scenarios.hpp"
#include "locus/tolerances.hpp"

namespace locus {

namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

struct Token {
  std::string text;
  std::size_t column = 0;  // 1-based
};

std::vector<Token> Split(const std::string& line) {
  std::vector<Token> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i >= line.size()) break;
    const std::size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    out.push_back({line.substr(start, i - start), start + 1});
  }
  return out;
}

class MarketParser {
 public:
  MarketParser(const std::string& text, const std::string& name, long max_dimension)
      : in_(text), name_(name), max_dimension_(max_dimension) {}

  SparseMatrixD Parse() {
    std::string line;
    if (!Next(&line, false)) Fail(1, 1, "", "empty file: expected the %%MatrixMarket banner");
    const std::vector<Token> banner = Split(line);
    if (banner.size() != 5 || Lower(banner[0].text) != "%%matrixmarket" ||
        Lower(banner[1].text) != "matrix") {
      Fail(line_, 1, line,
           "expected the banner '%%MatrixMarket matrix coordinate|array real|integer|pattern "
           "general|symmetric|skew-symmetric'");
    }
    const std::string format = Lower(banner[2].text), field = Lower(banner[3].text),
                      symmetry = Lower(banner[4].text);
    if (format != "coordinate" && format != "array") {
      Fail(line_, banner[2].column, banner[2].text, "format must be coordinate or array");
    }
    if (field != "real" && field != "integer" && field != "pattern" && field != "double") {
      Fail(line_, banner[3].column, banner[3].text,
           "field must be real, integer or pattern (a complex model is not supported)");
    }
    if (symmetry != "general" && symmetry != "symmetric" && symmetry != "skew-symmetric") {
      Fail(line_, banner[4].column, banner[4].text,
           "symmetry must be general, symmetric or skew-symmetric");
    }
    if (format == "array" && field == "pattern") {
      Fail(line_, banner[3].column, banner[3].text, "an array file cannot be a pattern");
    }
    const bool pattern = field == "pattern";
    const bool integer = field == "integer";
    const int sym = symmetry == "general" ? 0 : (symmetry == "symmetric" ? 1 : -1);
    if (!Next(&line, true)) Fail(line_ + 1, 1, "", "missing the size line");
    const std::vector<Token> size = Split(line);
    const std::size_t want = format == "coordinate" ? 3 : 2;
    if (size.size() != want) {
      Fail(line_, 1, line,
           format == "coordinate" ? "expected the size line 'rows columns entries'"
                                  : "expected the size line 'rows columns'");
    }
    const long rows = Index(size[0], 0, max_dimension_, "rows");
    const long cols = Index(size[1], 0, max_dimension_, "columns");
    if (sym != 0 && rows != cols) {
      Fail(line_, 1, line, "a symmetric or skew-symmetric matrix must be square");
    }
    std::vector<Entry> t;
    if (format == "coordinate") {
      const long entries = Index(size[2], 0, 1L << 40, "entries");
      for (long e = 0; e < entries; ++e) {
        if (!Next(&line, true)) {
          Fail(line_ + 1, 1, "",
               "expected " + std::to_string(entries) + " entries, found " + std::to_string(e));
        }
        const std::vector<Token> tok = Split(line);
        if (tok.size() != (pattern ? 2u : 3u)) {
          Fail(line_, 1, line, pattern ? "expected 'row column'" : "expected 'row column value'");
        }
        const long i = Index(tok[0], 1, rows, "row index");
        const long j = Index(tok[1], 1, cols, "column index");
        const double v = pattern ? 1.0 : Value(tok[2], integer);
        if (sym != 0 && j > i) {
          Fail(line_, tok[1].column, tok[1].text,
               "a symmetric file lists the lower triangle only (row >= column)");
        }
        if (sym == -1 && i == j) {
          Fail(line_, tok[0].column, tok[0].text, "a skew-symmetric matrix has a zero diagonal");
        }
        Add(&t, i - 1, j - 1, v, tok[0].column, false);
        if (sym != 0 && i != j) Add(&t, j - 1, i - 1, sym * v, tok[0].column, true);
      }
    } else {
      const long total = rows * cols;
      long k = 0;
      for (long j = 0; j < cols; ++j) {
        for (long i = 0; i < rows; ++i) {
          if (sym != 0 && i < j) continue;
          if (sym == -1 && i == j) continue;
          if (!Next(&line, true)) {
            Fail(line_ + 1, 1, "",
                 "expected " + std::to_string(total) + " values, found " + std::to_string(k));
          }
          const std::vector<Token> tok = Split(line);
          if (tok.size() != 1) Fail(line_, 1, line, "expected one value per line");
          const double v = Value(tok[0], integer);
          ++k;
          if (v != 0.0) {
            Add(&t, i, j, v, 1, false);
            if (sym != 0 && i != j) Add(&t, j, i, sym * v, 1, true);
          }
        }
      }
    }
    if (Next(&line, true)) Fail(line_, 1, line, "more entries than the size line announces");
    return Assemble(rows, cols, &t);
  }

 private:
  /// One stored value: 0-based position, the file line and column it came from, and whether it
  /// is the mirror image of a listed entry (symmetric and skew-symmetric files). 32 bytes: rows
  /// and columns fit an int (at most tol::kMatrixMarketMaxDimension, 1e8).
  struct Entry {
    int row = 0, col = 0;
    double value = 0.0;
    std::size_t line = 0;
    std::uint32_t column = 0;
    bool mirror = false;
  };
  // Appends an entry read on the current line.
  void Add(std::vector<Entry>* t, long row, long col, double value, std::size_t column,
           bool mirror) const {
    t->push_back({static_cast<int>(row), static_cast<int>(col), value, line_,
                  static_cast<std::uint32_t>(column), mirror});
  }

  /// The compressed column-major matrix of `t`, built directly: one pass of counts over the
  /// columns, so the cost is O(entries log entries + columns), with no row-sized temporary (a
  /// column vector with 1e8 rows costs no more than one with 3). A position listed twice is an
  /// InputError at the earliest line that repeats one.
  SparseMatrixD Assemble(long rows, long cols, std::vector<Entry>* t) const {
    if (t->size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
      Fail(t->back().line, 1, "", "more stored values than a sparse matrix indexes (2^31 - 1)");
    }
    std::sort(t->begin(), t->end(), [](const Entry& a, const Entry& b) {
      if (a.col != b.col) return a.col < b.col;
      if (a.row != b.row) return a.row < b.row;
      return a.line < b.line;
    });
    const Entry* repeat = nullptr;
    for (std::size_t k = 1; k < t->size(); ++k) {
      const Entry& a = (*t)[k - 1];
      const Entry& b = (*t)[k];
      if (a.row == b.row && a.col == b.col && !b.mirror && (!repeat || b.line < repeat->line)) {
        repeat = &b;
      }
    }
    if (repeat) {
      const std::string i = std::to_string(repeat->row + 1), j = std::to_string(repeat->col + 1);
      Fail(repeat->line, repeat->column, i, "duplicate entry (" + i + ", " + j + ")");
    }
    SparseMatrixD m(rows, cols);  // compressed, every column empty
    m.resizeNonZeros(static_cast<Eigen::Index>(t->size()));
    int* outer = m.outerIndexPtr();
    int* inner = m.innerIndexPtr();
    double* values = m.valuePtr();
    for (std::size_t k = 0; k < t->size(); ++k) {
      const Entry& e = (*t)[k];
      ++outer[e.col + 1];
      inner[k] = e.row;
      values[k] = e.value;
    }
    for (long j = 0; j < cols; ++j) outer[j + 1] += outer[j];
    return m;
  }

  // Next line; with skip_comments, comment (%) and blank lines are skipped.
  bool Next(std::string* line, bool skip_comments) {
    while (std::getline(in_, *line)) {
      ++line_;
      if (!line->empty() && line->back() == '\r') line->pop_back();
      if (!skip_comments) return true;
      const std::vector<Token> tok = Split(*line);
      if (tok.empty() || tok[0].text[0] == '%') continue;
      return true;
    }
    return false;
  }

  [[noreturn]] void Fail(std::size_t line, std::size_t column, const std::string& text,
                         const std::string& message) const {
    throw InputError({.input = name_, .line = line, .column = column, .text = text}, message);
  }

  long Index(const Token& tok, long lo, long hi, const std::string& what) const {
    const bool digits = !tok.text.empty() && tok.text.size() <= 12 &&
                        tok.text.find_first_not_of("0123456789") == std::string::npos;
    const long v = digits ? std::stol(tok.text) : -1;
    if (!digits || v < lo || v > hi) {
      Fail(line_, tok.column, tok.text,
           what + " must be an integer from " + std::to_string(lo) + " to " + std::to_string(hi));
    }
    return v;
  }

  double Value(const Token& tok, bool integer) const {
    const char* begin = tok.text.c_str();
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(begin, &end);
    if (end != begin + tok.text.size() || errno == ERANGE || !std::isfinite(v)) {
      Fail(line_, tok.column, tok.text, "not a finite number");
    }
    if (integer && v != std::floor(v)) Fail(line_, tok.column, tok.text, "not an integer");
    return v;
  }

  std::istringstream in_;
  std::string name_;
  long max_dimension_;
  std::size_t line_ = 0;
};

void RequireShape(const SparseMatrixD& m, long rows, long cols, const std::string& file,
                  const std::string& what) {
  if (m.rows() != rows || m.cols() != cols) {
    throw InputError({.input = file, .line = 1}, what + " must be " + std::to_string(rows) + "x" +
                                                     std::to_string(cols) + ", the file holds " +
                                                     std::to_string(m.rows()) + "x" +
                                                     std::to_string(m.cols()));
  }
}

double ParseValue(const std::string& text, const std::string& key, const std::string& input) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (text.empty() || end != begin + text.size() || errno == ERANGE || !std::isfinite(v)) {
    throw InputError({.input = input, .key = key, .text = text}, "'" + text + "' is not a number");
  }
  return v;
}

SparseLoop MakeLoop(const SparseStateSpace& plant, const std::string& series,
                    const std::string& pilot, const Parameters& values,
                    const Parameters& pilot_values, const std::string& input_name,
                    std::vector<std::string>* assumptions) {
  TransferFunction factor = TransferFunction::Gain(1.0);
  if (!pilot.empty()) factor = factor * PilotFactor(pilot, input_name, assumptions, pilot_values);
  if (!series.empty()) {
    const TransferFunction s = ParseTransferFunction(series, values, input_name + ", key 'series'");
    factor = factor * s;
    assumptions->push_back("in series: " + s.ToString());
  }
  return SparseLoop(plant, factor);
}

const std::vector<std::string>& ChainKeys() {
  static const std::vector<std::string> kKeys = {"n", "m", "k", "c", "mu", "gain"};
  return kKeys;
}

/// The parameter table of a sparse model (see SparseModelParameters).
std::map<std::string, std::string> ParameterTable(bool chain, const std::string& pilot,
                                                  const Parameters& file_parameters) {
  std::map<std::string, std::string> out;
  for (const auto& [name, value] : file_parameters) out[name] = "series";
  const auto add = [&](const std::string& name, const std::string& part) {
    const auto [it, fresh] = out.emplace(name, part);
    if (!fresh && it->second != part) it->second = it->second + "+" + part;
  };
  if (chain) {
    for (const auto& key : ChainKeys()) add(key, "chain");
  }
  if (!pilot.empty()) {
    for (const auto& name : pilot::StructuralModelParameterNames()) {
      if (name != "k" || !chain) add(name, "pilot");
    }
  }
  return out;
}

struct SplitValues {
  Parameters chain, pilot, series;
};

/// Sorts `overrides` into the parts of the model they change; InputError for a name that is no
/// parameter or that two parts use.
SplitValues SplitOverrides(const Parameters& overrides, bool chain, const std::string& pilot,
                           const Parameters& file_parameters, const std::string& input_name) {
  const std::map<std::string, std::string> table = ParameterTable(chain, pilot, file_parameters);
  SplitValues out;
  for (const auto& [name, value] : overrides) {
    const auto it = table.find(name);
    if (it == table.end()) {
      std::string known;
      for (const auto& [k, part] : table) known += (known.empty() ? "" : ", ") + k;
      throw InputError({.input = input_name, .key = name},
                       "not a parameter of this sparse model (its parameters: " +
                           (known.empty() ? std::string("none") : known) + ")");
    }
    if (it->second == "chain")
      out.chain[name] = value;
    else if (it->second == "pilot")
      out.pilot[name] = value;
    else if (it->second == "series")
      out.series[name] = value;
    else {
      throw InputError({.input = input_name, .key = name},
                       "the name is used by two parts of the model (" + it->second +
                           "): rename the [parameters] entry");
    }
  }
  return out;
}

}  // namespace

std::map<std::string, std::string> SparseModelParameters(bool mass_chain, const std::string& pilot,
                                                         const Parameters& file_parameters) {
  return ParameterTable(mass_chain, pilot, file_parameters);
}

MassChainOptions ApplyMassChainOverrides(MassChainOptions o, const Parameters& values,
                                         const std::string& input_name) {
  for (const auto& [key, v] : values) {
    if (key == "n") {
      if (!(v >= 1.0 && v <= 50'000'000.0 && v == std::floor(v))) {
        throw InputError({.input = input_name, .key = key, .text = io::Format(v)},
                         "n (the number of masses) must be an integer from 1 to 50000000");
      }
      o.masses = static_cast<int>(v);
    } else if (key == "m") {
      o.mass_kg = v;
    } else if (key == "k") {
      o.stiffness_n_m = v;
    } else if (key == "c") {
      o.damping_n_s_m = v;
    } else if (key == "mu") {
      o.mass_coupling = v;
    } else if (key == "gain") {
      o.gain = v;
    } else {
      throw InputError({.input = input_name, .key = key},
                       "not a mass-chain parameter (n, m, k, c, mu, gain)");
    }
  }
  std::string why;
  if (!o.IsValid(&why)) throw InputError({.input = input_name}, why);
  return o;
}

SparseMatrixD ParseMatrixMarket(const std::string& text, const std::string& name,
                                long max_dimension) {
  if (!(max_dimension >= 0 && max_dimension <= tol::kMatrixMarketMaxDimension)) {
    throw std::invalid_argument("ParseMatrixMarket: max_dimension must be from 0 to " +
                                std::to_string(tol::kMatrixMarketMaxDimension));
  }
  return MarketParser(text, name, max_dimension).Parse();
}

SparseMatrixD ReadMatrixMarket(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError({.input = path}, "is a folder, not a Matrix Market file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({.input = path}, "cannot open the Matrix Market file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError({.input = path}, "cannot read the Matrix Market file");
  return ParseMatrixMarket(text.str(), path);
}

MassChainOptions ParseMassChainSpec(const std::string& text, const std::string& input_name,
                                    std::string* pilot) {
  MassChainOptions o;
  std::vector<std::string> parts;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) parts.push_back(part);
  if (parts.empty() || parts[0].empty() ||
      parts[0].find_first_not_of("0123456789") != std::string::npos || parts[0].size() > 8) {
    throw InputError({.input = input_name, .text = text},
                     "expected mass-chain:N[,key=value...] with N the number of masses");
  }
  o.masses = std::stoi(parts[0]);
  const std::set<std::string> keys = {"m", "k", "c", "mu", "ends", "output", "gain", "pilot"};
  for (std::size_t i = 1; i < parts.size(); ++i) {
    const std::size_t eq = parts[i].find('=');
    const std::string key = parts[i].substr(0, eq);
    const std::string value = eq == std::string::npos ? "" : parts[i].substr(eq + 1);
    if (eq == std::string::npos || !keys.contains(key)) {
      throw InputError({.input = input_name, .key = key, .text = parts[i]},
                       "expected key=value with key one of m, k, c, mu, ends, output, gain, pilot");
    }
    if (key == "ends") {
      if (value != "fixed" && value != "free") {
        throw InputError({.input = input_name, .key = key, .text = value},
                         "ends must be fixed or free");
      }
      o.free_ends = value == "free";
    } else if (key == "output") {
      if (value != "position" && value != "velocity") {
        throw InputError({.input = input_name, .key = key, .text = value},
                         "output must be position or velocity");
      }
      o.velocity_output = value == "velocity";
    } else if (key == "pilot") {
      if (pilot == nullptr) {
        throw InputError({.input = input_name, .key = key}, "pilot= is not accepted here");
      }
      *pilot = value;
    } else {
      const double v = ParseValue(value, key, input_name);
      if (key == "m") o.mass_kg = v;
      if (key == "k") o.stiffness_n_m = v;
      if (key == "c") o.damping_n_s_m = v;
      if (key == "mu") o.mass_coupling = v;
      if (key == "gain") o.gain = v;
    }
  }
  std::string why;
  if (!o.IsValid(&why)) throw InputError({.input = input_name, .text = text}, why);
  return o;
}

TransferFunction PilotFactor(const std::string& name, const std::string& input_name,
                             std::vector<std::string>* assumptions, const Parameters& overrides) {
  const pilot::BuiltinScenario* scenario = pilot::FindBuiltinScenario(name);
  if (scenario == nullptr) {
    std::string names;
    for (const auto& s : pilot::ListBuiltinScenarios())
      names += (names.empty() ? "" : ", ") + s.name;
    throw InputError({.input = input_name, .key = "pilot", .text = name},
                     "not a built-in scenario (" + names + ")");
  }
  const pilot::PilotVehicleModel model = scenario->Build(overrides, input_name);
  const DelaySum y = model.pilot.OuterLoop(TransferFunction::Gain(1.0));
  TransferFunction out;
  if (y.HasSingleDelay()) {
    out = y.ToTransferFunction();
  } else {
    out = y.ToPadeKeepingCommonDelay(tol::kScenarioRelativeDelayPadeOrder);
    assumptions->push_back("pilot " + name + ": the relative delay tau1 is replaced by its [" +
                           std::to_string(tol::kScenarioRelativeDelayPadeOrder) + "/" +
                           std::to_string(tol::kScenarioRelativeDelayPadeOrder) +
                           "] Pade approximant");
  }
  std::string changed;
  for (const auto& [k, v] : overrides) {
    changed += (changed.empty() ? " except " : ", ") + k + " = " + io::Format(v);
  }
  assumptions->push_back("pilot Y_de Y_p of built-in scenario " + name +
                         " at its default parameters" + changed +
                         " (its vehicle left out): " + out.ToString());
  return out;
}

ModelSource BuildSparseModelSource(const ScenarioSparseModel& r, const Parameters& values,
                                   const std::string& file) {
  return BuildSparseModelSource(r, values, {}, file);
}

ModelSource BuildSparseModelSource(const ScenarioSparseModel& r, const Parameters& file_parameters,
                                   const Parameters& overrides, const std::string& file) {
  ModelSource out;
  SparseStateSpace plant;
  const bool chain = !r.mass_chain.empty() || r.a.empty();
  const SplitValues split = SplitOverrides(overrides, chain, r.pilot, file_parameters, file);
  Parameters values = file_parameters;
  for (const auto& [k, v] : split.series) values[k] = v;
  if (chain) {
    std::string pilot;
    const MassChainOptions o = ApplyMassChainOverrides(
        ParseMassChainSpec(r.mass_chain, file + ", key 'model.mass_chain'", &pilot), split.chain,
        file + ", key 'model.mass_chain'");
    if (!pilot.empty()) {
      throw InputError({.input = file, .key = "model.mass_chain"},
                       "give the pilot as [model] pilot = \"...\"");
    }
    plant = MassChain(o);
    out.description = "mass chain of " + std::to_string(o.masses) + " masses (" +
                      std::to_string(2 * o.masses) + " states)";
  } else {
    const SparseMatrixD a = ReadMatrixMarket(r.a);
    const long n = a.rows();
    if (n == 0) throw InputError({.input = r.a, .line = 2}, "A has no states (0 rows)");
    RequireShape(a, n, n, r.a, "A");
    const SparseMatrixD b = ReadMatrixMarket(r.b);
    RequireShape(b, n, 1, r.b, "B");
    const SparseMatrixD c = ReadMatrixMarket(r.c);
    RequireShape(c, 1, n, r.c, "C");
    double d = 0.0;
    if (!r.d.empty()) {
      const SparseMatrixD dm = ReadMatrixMarket(r.d);
      RequireShape(dm, 1, 1, r.d, "D");
      d = dm.coeff(0, 0);
    }
    SparseMatrixD e(0, 0);
    if (!r.e.empty()) {
      e = ReadMatrixMarket(r.e);
      RequireShape(e, n, n, r.e, "E");
    }
    plant = SparseStateSpace(a, e, Eigen::VectorXd(b.col(0)), Eigen::RowVectorXd(c.row(0)), d,
                             r.delay_s);
    if (r.open_loop_rhp_poles) {
      PoleFacts f;
      f.rhp_poles = *r.open_loop_rhp_poles;
      f.source = "stated in " + file +
                 " (open_loop_rhp_poles = " + std::to_string(*r.open_loop_rhp_poles) + ")";
      plant = plant.WithPoleFacts(f);
      out.assumptions.push_back("open-loop right-half-plane poles of the state-space model: " +
                                std::to_string(*r.open_loop_rhp_poles) + " (stated, not checked)");
    }
    out.description = std::to_string(n) + "-state sparse model from " + r.a;
  }
  out.sparse = std::make_shared<const SparseLoop>(
      MakeLoop(plant, r.series, r.pilot, values, split.pilot, file, &out.assumptions));
  out.loop = TransferFunction();
  out.kind = "scenario-file";
  out.name = file;
  return out;
}

ModelSource LoadAnyModel(const std::string& spec, const std::string& input_name,
                         const Parameters& parameters) {
  const std::string prefix = "mass-chain:";
  if (spec.rfind(prefix, 0) == 0) {
    std::string pilot;
    MassChainOptions o = ParseMassChainSpec(spec.substr(prefix.size()), input_name, &pilot);
    const SplitValues split = SplitOverrides(parameters, true, pilot, {}, input_name);
    o = ApplyMassChainOverrides(o, split.chain, input_name);
    ModelSource out;
    out.kind = "mass-chain";
    out.name = spec;
    out.description = "mass chain of " + std::to_string(o.masses) + " masses (" +
                      std::to_string(2 * o.masses) + " states)";
    const SparseStateSpace chain = MassChain(o);
    out.assumptions.push_back(chain.Facts().source);
    out.sparse = std::make_shared<const SparseLoop>(
        MakeLoop(chain, "", pilot, {}, split.pilot, input_name, &out.assumptions));
    for (const auto& [k, v] : parameters) out.assumptions.push_back(k + " = " + io::Format(v));
    return out;
  }
  if (spec.size() >= 5 && spec.compare(spec.size() - 5, 5, ".toml") == 0) {
    return LoadScenarioFile(spec).Build(parameters);
  }
  return LoadModel(spec, input_name, parameters);
}

BodeData Bode(const ModelSource& model, const BodeOptions& options) {
  return model.sparse ? Bode(*model.sparse, options) : Bode(model.loop, options);
}

MarginReport Margins(const ModelSource& model, const MarginOptions& options) {
  return model.sparse ? Margins(*model.sparse, options) : Margins(model.loop, options);
}

}  // namespace locus
