// Grids, shards, the measure list and the study target (study.hpp).
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <set>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/delay/tolerances.hpp"
#include "locus/pilot/scenarios.hpp"
#include "locus/scenario/resolve.hpp"
#include "locus/scenario/scenario.hpp"
#include "locus/scenario/sparse_model.hpp"
#include "locus/study/study.hpp"
#include "locus/study/tolerances.hpp"

namespace locus::study {
namespace {

constexpr int kMaxAxisCount = 100000000;

bool ParseDouble(const std::string& text, double* out) {
  if (text.empty()) return false;
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  *out = std::strtod(begin, &end);
  return end == begin + text.size() && errno != ERANGE;
}

std::vector<std::string> Split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t at = text.find(sep, start);
    parts.push_back(text.substr(start, at == std::string::npos ? std::string::npos : at - start));
    if (at == std::string::npos) break;
    start = at + 1;
  }
  return parts;
}

std::string Join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

/// "_s" or "_rad_s" when a parameter description documents that unit (", s", ", rad/s").
std::string UnitSuffix(const std::string& description) {
  for (const auto& [unit, suffix] :
       std::vector<std::pair<std::string, std::string>>{{", rad/s", "_rad_s"}, {", s", "_s"}}) {
    std::size_t at = 0;
    while ((at = description.find(unit, at)) != std::string::npos) {
      const std::size_t after = at + unit.size();
      if (after == description.size() || description[after] == ' ' || description[after] == ';' ||
          description[after] == '(') {
        return suffix;
      }
      at = after;
    }
  }
  return "";
}

}  // namespace

// --- Grid ------------------------------------------------------------------------------------

std::vector<double> ParameterAxis::Values() const {
  std::vector<double> v(static_cast<std::size_t>(count));
  if (count == 1) {
    v[0] = start;
    return v;
  }
  const double n = static_cast<double>(count - 1);
  const double span = stop - start;
  const double ratio = stop / start;
  for (int i = 0; i < count; ++i) {
    const double t = static_cast<double>(i) / n;
    // The plain forms, unless stop - start or stop / start overflows (1e308 to -1e308 is
    // 2e308, 1e300 to 1e-300 a ratio of 1e600): then blends, which cannot.
    double x = log ? start * std::pow(ratio, t) : start + span * t;
    if (!std::isfinite(x) || (log && !(ratio > 0.0 && std::isfinite(ratio)))) {
      x = log ? std::exp((1.0 - t) * std::log(start) + t * std::log(stop))
              : (1.0 - t) * start + t * stop;
    }
    v[static_cast<std::size_t>(i)] = x;
  }
  v.back() = stop;
  return v;
}

ParameterAxis ParseParameterAxis(const std::string& spec, const std::string& input_name) {
  const auto fail = [&](std::size_t position, const std::string& message) {
    throw InputError({.input = input_name, .position = position, .text = spec},
                     message + " (expected NAME=START:STOP:COUNT[:log], e.g. T1=5:0.2:25)");
  };
  const std::size_t eq = spec.find('=');
  if (eq == std::string::npos) fail(0, "no '=' after the parameter name");
  ParameterAxis axis;
  axis.spec = spec;
  axis.name = spec.substr(0, eq);
  if (axis.name.empty()) fail(0, "the parameter name is empty");
  for (char c : axis.name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) {
      fail(0, "'" + axis.name + "' is not a parameter name (letters, digits, _)");
    }
  }
  const std::vector<std::string> parts = Split(spec.substr(eq + 1), ':');
  if (parts.size() < 3 || parts.size() > 4) {
    fail(eq + 1,
         "expected 3 or 4 ':'-separated fields after '=', got " + std::to_string(parts.size()));
  }
  std::size_t pos = eq + 1;
  std::vector<std::size_t> starts;
  for (const auto& p : parts) {
    starts.push_back(pos);
    pos += p.size() + 1;
  }
  if (!ParseDouble(parts[0], &axis.start) || !std::isfinite(axis.start)) {
    fail(starts[0], "START '" + parts[0] + "' is not a finite number");
  }
  if (!ParseDouble(parts[1], &axis.stop) || !std::isfinite(axis.stop)) {
    fail(starts[1], "STOP '" + parts[1] + "' is not a finite number");
  }
  const std::string& c = parts[2];
  const bool digits =
      !c.empty() && c.size() <= 9 && c.find_first_not_of("0123456789") == std::string::npos;
  const long count = digits ? std::stol(c) : -1;
  if (count < 1 || count > kMaxAxisCount) {
    fail(starts[2],
         "COUNT '" + c + "' is not an integer from 1 to " + std::to_string(kMaxAxisCount));
  }
  axis.count = static_cast<int>(count);
  if (parts.size() == 4) {
    if (parts[3] != "log" && parts[3] != "lin") {
      fail(starts[3], "the spacing '" + parts[3] + "' is neither 'log' nor 'lin'");
    }
    axis.log = parts[3] == "log";
    if (axis.log && !(axis.start > 0.0 && axis.stop > 0.0)) {
      fail(starts[0], "log spacing needs START > 0 and STOP > 0");
    }
  }
  if (axis.count > 1 && axis.start == axis.stop) {
    fail(starts[0], "START equals STOP with COUNT > 1: every value would be the same");
  }
  if (axis.count > 1) {
    // The step, computed so that it cannot overflow, must be resolvable next to the values.
    const double n = static_cast<double>(axis.count - 1);
    const double step = axis.log ? (std::log(axis.stop) - std::log(axis.start)) / n
                                 : (0.5 * axis.stop - 0.5 * axis.start) / n * 2.0;
    const double scale = axis.log ? 1.0 : std::max(std::abs(axis.start), std::abs(axis.stop));
    if (!(std::abs(step) > 4.0 * std::numeric_limits<double>::epsilon() * scale)) {
      fail(starts[2], "COUNT " + c + " makes the step " + std::string(axis.log ? "ratio" : "") +
                          " smaller than double precision resolves between START and STOP");
    }
  }
  return axis;
}

std::size_t Grid::Size() const {
  std::size_t n = axes.empty() ? 0 : 1;
  for (const auto& a : axes) n *= static_cast<std::size_t>(a.count);
  return n;
}

std::vector<double> Grid::Point(std::size_t index) const {
  std::vector<double> p(axes.size());
  for (std::size_t a = axes.size(); a-- > 0;) {
    const auto n = static_cast<std::size_t>(axes[a].count);
    p[a] = values[a][index % n];
    index /= n;
  }
  return p;
}

Grid MakeGrid(std::vector<ParameterAxis> axes) {
  if (axes.empty()) throw InputError({.input = "--param"}, "give at least one --param axis");
  std::set<std::string> seen;
  double total = 1.0;
  for (const auto& a : axes) {
    if (!seen.insert(a.name).second) {
      throw InputError({.input = "--param", .key = a.name, .text = a.spec},
                       "the parameter '" + a.name + "' has two axes");
    }
    total *= a.count;
  }
  if (total > tol::kStudyMaxGridPoints) {
    throw InputError({.input = "--param"},
                     "the grid has " + locus::Format(total) + " points, more than " +
                         locus::Format(tol::kStudyMaxGridPoints) + "; split the study");
  }
  Grid g;
  g.axes = std::move(axes);
  for (const auto& a : g.axes) g.values.push_back(a.Values());
  return g;
}

std::pair<std::size_t, std::size_t> ShardRange(std::size_t total, int index, int count) {
  LOCUS_ASSERT(count >= 1 && index >= 1 && index <= count, "shard index in 1..count");
  // total < 1e8 and count <= 1e6: the products fit in 64 bits.
  const auto n = static_cast<unsigned long long>(total);
  const auto first = n * static_cast<unsigned long long>(index - 1) / static_cast<unsigned>(count);
  const auto end = n * static_cast<unsigned long long>(index) / static_cast<unsigned>(count);
  return {static_cast<std::size_t>(first), static_cast<std::size_t>(end)};
}

std::pair<int, int> ParseShard(const std::string& text, const std::string& input_name) {
  const auto parts = Split(text, '/');
  const auto number = [](const std::string& s) -> long {
    const bool ok =
        !s.empty() && s.size() <= 7 && s.find_first_not_of("0123456789") == std::string::npos;
    return ok ? std::stol(s) : -1;
  };
  const long i = parts.size() == 2 ? number(parts[0]) : -1;
  const long n = parts.size() == 2 ? number(parts[1]) : -1;
  if (i < 1 || n < 1 || i > n || n > 1000000) {
    throw InputError({.input = input_name, .text = text},
                     "expected I/N with 1 <= I <= N <= 1000000 (shard I of N), e.g. 3/8");
  }
  return {static_cast<int>(i), static_cast<int>(n)};
}

// --- Measures --------------------------------------------------------------------------------

const std::vector<MeasureInfo>& ListMeasures() {
  static const std::vector<MeasureInfo> kList = {
      {"gain_margin", {"gain_margin"}, "headline gain margin 1/|L(j w_p)| (margins.hpp)"},
      {"gain_margin_db", {"gain_margin_db"}, "headline gain margin, dB"},
      {"phase_margin_deg", {"phase_margin_deg"}, "headline phase margin, deg"},
      {"delay_margin_s", {"delay_margin_s"}, "smallest delay margin, s"},
      {"crossover_rad_s", {"crossover_rad_s"}, "gain crossover of the headline phase margin"},
      {"phase_crossover_rad_s",
       {"phase_crossover_rad_s"},
       "phase crossover of the headline gain margin"},
      {"closed_loop_stable",
       {"closed_loop_stable"},
       "closed-loop stability of 1 + L (Nyquist)",
       false,
       true},
      {"dominant_pole",
       {"dominant_pole_re_1_s", "dominant_pole_im_rad_s"},
       "rightmost closed-loop pole (Im >= 0 of a pair)"},
      {"dominant_damping", {"dominant_damping"}, "damping ratio -Re s/|s| of the dominant pole"},
      {"jw_crossing",
       {"jw_crossing_rad_s", "jw_crossing_gain"},
       "lowest j omega crossing of the root locus in the model's gain, and that gain"},
      {"inner_real_root",
       {"inner_real_root_1_s"},
       "rightmost real root of the inner loop at K2 (Fig. 11)",
       true},
  };
  return kList;
}

std::vector<std::string> DefaultMeasures(bool pilot_target) {
  std::vector<std::string> out;
  for (const auto& m : ListMeasures()) {
    if (!m.pilot_only || pilot_target) out.push_back(m.name);
  }
  return out;
}

std::vector<std::string> ParseMeasureList(const std::string& list, bool pilot_target,
                                          const std::string& input_name) {
  if (list == "all") return DefaultMeasures(pilot_target);
  std::vector<std::string> out;
  std::size_t position = 0;
  for (std::string item : Split(list, ',')) {
    const std::size_t here = position;
    position += item.size() + 1;
    while (!item.empty() && item.front() == ' ') item.erase(item.begin());
    while (!item.empty() && item.back() == ' ') item.pop_back();
    const MeasureInfo* found = nullptr;
    for (const auto& m : ListMeasures()) {
      if (m.name == item) found = &m;
      for (const auto& c : m.columns) {
        if (c == item) found = &m;
      }
    }
    if (found == nullptr) {
      std::vector<std::string> names;
      for (const auto& m : ListMeasures()) names.push_back(m.name);
      throw InputError(
          {.input = input_name, .position = here, .text = list},
          "unknown measure '" + item + "'; the measures are " + Join(names) + " (or 'all')");
    }
    if (found->pilot_only && !pilot_target) {
      throw InputError(
          {.input = input_name, .position = here, .text = list},
          "the measure '" + item + "' needs a structural-model (pilot) scenario such as hess-row6");
    }
    bool dup = false;
    for (const auto& o : out) dup = dup || o == found->name;
    if (!dup) out.push_back(found->name);
  }
  return out;
}

std::vector<std::string> MeasureColumns(const std::vector<std::string>& measures) {
  std::vector<std::string> cols;
  for (const auto& name : measures) {
    for (const auto& m : ListMeasures()) {
      if (m.name == name) cols.insert(cols.end(), m.columns.begin(), m.columns.end());
    }
  }
  return cols;
}

bool IsBooleanColumn(const std::string& column) {
  return column == "closed_loop_stable";
}

bool MeasureOptions::IsValid(std::string* why) const {
  if (pade_order < 0 || pade_order > tol::kPadeMaxOrder) {
    if (why) *why = "pade_order must be 0 (exact) to " + std::to_string(tol::kPadeMaxOrder);
    return false;
  }
  return true;
}

// --- Target ----------------------------------------------------------------------------------

struct StudyTarget::Impl {
  std::string spec;
  std::string input_name;
  const pilot::BuiltinScenario* builtin = nullptr;  ///< the built-in (directly or via a file)
  ModelSpec model;                                  ///< the MODEL, parsed once
  const Scenario* file = nullptr;                   ///< model.scenario when a scenario file
  /// A sparse model (mass-chain spec or a state_space / mass_chain scenario file): its
  /// parameters (SparseModelParameters), the chain's options as given and the pilot in series.
  bool sparse = false;
  std::map<std::string, std::string> sparse_parameters;
  std::optional<MassChainOptions> chain;
  const pilot::BuiltinScenario* sparse_pilot = nullptr;
  /// The built-in values with `values` applied (for a file: its [parameters] first).
  Parameters PilotValues(const Parameters& values) const {
    Parameters merged;
    if (file) merged = file->parameters;
    for (const auto& [k, v] : values) merged[k] = v;
    return merged;
  }
};

StudyTarget StudyTarget::Load(const std::string& spec, const std::string& input_name) {
  auto impl = std::make_shared<Impl>();
  impl->spec = spec;
  impl->input_name = input_name;
  impl->model = ParseModelSpec(spec, input_name);  // the one resolver: MODEL parsed once
  const ModelSpec& m = impl->model;
  impl->builtin = m.builtin;
  if (m.scenario) impl->file = &*m.scenario;
  if (m.IsSparse()) {
    impl->sparse = true;
    impl->chain = m.chain;
    impl->sparse_parameters = SparseModelParameters(
        m.chain.has_value(), m.sparse_pilot, m.scenario ? m.scenario->parameters : Parameters{});
  }
  if (!m.sparse_pilot.empty()) impl->sparse_pilot = pilot::FindBuiltinScenario(m.sparse_pilot);
  StudyTarget t;
  t.impl_ = std::move(impl);
  return t;
}

const std::string& StudyTarget::Spec() const {
  return impl_->spec;
}

bool StudyTarget::IsPilot() const {
  return impl_->builtin != nullptr;
}

bool StudyTarget::IsSparse() const {
  return impl_->sparse;
}

void StudyTarget::CheckParameters(const Parameters& probe) const {
  const Impl& m = *impl_;
  if (m.sparse) {
    std::vector<std::string> known;
    for (const auto& [name, part] : m.sparse_parameters) {
      if (part.find('+') == std::string::npos) known.push_back(name);
    }
    for (const auto& [name, value] : probe) {
      const auto it = m.sparse_parameters.find(name);
      if (it == m.sparse_parameters.end()) {
        throw InputError({.input = m.input_name, .key = name, .text = m.spec},
                         "not a parameter of this sparse model (its parameters: " +
                             (known.empty() ? std::string("none") : Join(known)) +
                             "; see `locus sweep --help`)");
      }
      if (it->second.find('+') != std::string::npos) {
        throw InputError({.input = m.input_name, .key = name, .text = m.spec},
                         "the name is used by two parts of the model (" + it->second +
                             "): rename the [parameters] entry");
      }
    }
    return;
  }
  if (m.builtin != nullptr) {
    for (const auto& [name, value] : probe) {
      if (m.file && m.file->parameters.contains(name)) continue;
      (void)m.builtin->Resolve({{name, value}}, m.input_name);  // unknown key: InputError
    }
    return;
  }
  if (m.file) {
    std::vector<std::string> known;
    for (const auto& [k, v] : m.file->parameters) known.push_back(k);
    for (const auto& [name, value] : probe) {
      if (!m.file->parameters.contains(name)) {
        throw InputError({.input = m.spec, .key = name},
                         "not a parameter of this scenario (its parameters: " +
                             (known.empty() ? std::string("none") : Join(known)) + ")");
      }
    }
    return;
  }
  // The names the expression uses (identifiers other than s and exp): a name that is not among
  // them is reported as such, not as the expression's own names being unknown without it.
  std::set<std::string> used;
  for (std::size_t i = 0; i < m.spec.size();) {
    const auto c = static_cast<unsigned char>(m.spec[i]);
    if (std::isalpha(c) || c == '_') {
      std::size_t j = i;
      while (j < m.spec.size() &&
             (std::isalnum(static_cast<unsigned char>(m.spec[j])) || m.spec[j] == '_')) {
        ++j;
      }
      const std::string word = m.spec.substr(i, j - i);
      if (word != "s" && word != "exp") used.insert(word);
      i = j;
    } else if (std::isdigit(c) || c == '.') {
      // A number, with its exponent or hex digits (1e-3, 0x1.8p1): not a name.
      while (i < m.spec.size() &&
             (std::isalnum(static_cast<unsigned char>(m.spec[i])) || m.spec[i] == '.')) {
        ++i;
      }
    } else {
      ++i;
    }
  }
  for (const auto& [name, value] : probe) {
    if (!used.contains(name)) {
      throw InputError({.input = m.input_name, .key = name, .text = m.spec},
                       "'" + name + "' is not a parameter of the expression (its names: " +
                           (used.empty() ? std::string("none") : Join({used.begin(), used.end()})) +
                           ")");
    }
  }
  (void)LoadModel(m.spec, m.input_name, probe);
  for (const auto& [name, value] : probe) {
    Parameters without = probe;
    without.erase(name);
    bool builds = true;
    try {
      (void)LoadModel(m.spec, m.input_name, without);
    } catch (const InputError&) {
      builds = false;
    }
    if (builds) {
      throw InputError({.input = m.input_name, .key = name, .text = m.spec},
                       "the expression does not use the parameter '" + name +
                           "': varying it would change nothing");
    }
  }
}

std::optional<double> StudyTarget::NominalValue(const std::string& name) const {
  const Impl& m = *impl_;
  if (m.sparse) {
    const auto it = m.sparse_parameters.find(name);
    if (it == m.sparse_parameters.end()) return std::nullopt;
    if (it->second == "chain" && m.chain) {
      const MassChainOptions& o = *m.chain;
      if (name == "n") return static_cast<double>(o.masses);
      if (name == "m") return o.mass_kg;
      if (name == "k") return o.stiffness_n_m;
      if (name == "c") return o.damping_n_s_m;
      if (name == "mu") return o.mass_coupling;
      if (name == "gain") return o.gain;
    }
    if (it->second == "pilot" && m.sparse_pilot != nullptr) {
      for (const auto& p : m.sparse_pilot->parameters) {
        if (p.name == name) return p.default_value;
      }
    }
    if (it->second == "series" && m.file) return m.file->parameters.at(name);
    return std::nullopt;
  }
  if (m.file) {
    if (const auto it = m.file->parameters.find(name); it != m.file->parameters.end()) {
      return it->second;
    }
  }
  if (m.builtin != nullptr) {
    for (const auto& p : m.builtin->parameters) {
      if (p.name == name) return p.default_value;
    }
  }
  return std::nullopt;
}

std::string StudyTarget::ParameterColumn(const std::string& name) const {
  const pilot::BuiltinScenario* b = impl_->builtin;
  if (impl_->sparse) {
    const auto it = impl_->sparse_parameters.find(name);
    b = it != impl_->sparse_parameters.end() && it->second == "pilot" ? impl_->sparse_pilot
                                                                      : nullptr;
  }
  if (b != nullptr) {
    for (const auto& p : b->parameters) {
      if (p.name == name) return name + UnitSuffix(p.description);
    }
  }
  return name;
}

ModelSource StudyTarget::Build(const Parameters& values) const {
  return BuildModel(impl_->model, values);
}

Polynomial StudyTarget::InnerCharacteristicPolynomial(const Parameters& values) const {
  const Impl& m = *impl_;
  if (m.builtin == nullptr) {
    throw InputError({.input = m.input_name, .text = m.spec},
                     "the inner loop needs a structural-model (pilot) scenario");
  }
  const pilot::PilotVehicleModel model = m.builtin->Build(m.PilotValues(values), m.input_name);
  return model.pilot.InnerCharacteristicPolynomial(model.pilot.K2);
}

}  // namespace locus::study
