// TOML scenario files (toml++): strict parsing with file, line and key in every error.
#include "locus/scenario/scenario.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "dense_state_space_toml.hpp"
#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/core/limits.hpp"
#include "locus/core/read_file.hpp"
#include "locus/delay/tolerances.hpp"
#include "locus/pilot/scenarios.hpp"
#include "locus/scenario/frd_csv.hpp"
#include "locus/scenario/resolve.hpp"
#include "locus/scenario/sparse_model.hpp"
#include "model_source_detail.hpp"

namespace locus {

namespace {

struct Context {
  std::string file;
  InputLocation At(const toml::node& node, const std::string& key) const {
    InputLocation loc{.input = file, .key = key};
    const auto& src = node.source();
    if (src.begin.line > 0) {
      loc.line = src.begin.line;
      loc.column = src.begin.column;
    }
    return loc;
  }
  [[noreturn]] void Fail(const toml::node& node, const std::string& key,
                         const std::string& msg) const {
    throw InputError(At(node, key), msg);
  }
};

std::string Join(const std::set<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

void RejectUnknownKeys(const Context& ctx, const toml::table& table, const std::string& prefix,
                       const std::set<std::string>& known) {
  for (const auto& [key, node] : table) {
    const std::string k(key.str());
    if (!known.contains(k)) {
      ctx.Fail(node, prefix + k, "unknown key (valid keys here: " + Join(known) + ")");
    }
  }
}

double Number(const Context& ctx, const toml::node& node, const std::string& key) {
  double v = 0.0;
  if (const auto* i = node.as_integer()) {
    v = static_cast<double>(i->get());
  } else if (const auto* f = node.as_floating_point()) {
    v = f->get();
  } else {
    ctx.Fail(node, key, "expected a number");
  }
  if (!std::isfinite(v)) ctx.Fail(node, key, "expected a finite number, got " + locus::Format(v));
  return v;
}

std::string String(const Context& ctx, const toml::node& node, const std::string& key) {
  const auto* s = node.as_string();
  if (!s) ctx.Fail(node, key, "expected a string");
  return s->get();
}

std::pair<double, double> Range(const Context& ctx, const toml::node& node, const std::string& key,
                                bool positive) {
  const auto* arr = node.as_array();
  if (!arr || arr->size() != 2) ctx.Fail(node, key, "expected [low, high]");
  const double lo = Number(ctx, *arr->get(0), key + "[0]");
  const double hi = Number(ctx, *arr->get(1), key + "[1]");
  if (positive && !(lo > 0.0)) ctx.Fail(*arr->get(0), key + "[0]", "must be > 0");
  if (!(hi > lo)) ctx.Fail(node, key, "needs low < high");
  if (positive) {
    // The same limits as the command-line options (--range, --gains): every grid and decade
    // derived from the ends stays a normal, finite double.
    const bool gains = key.find("gain") != std::string::npos;
    const double min = gains ? limits::kMinGain : limits::kMinFrequency_rad_s;
    const double max = gains ? limits::kMaxGain : limits::kMaxFrequency_rad_s;
    for (std::size_t i = 0; i < 2; ++i) {
      const double v = i == 0 ? lo : hi;
      if (v < min || v > max) {
        ctx.Fail(*arr->get(i), key + "[" + std::to_string(i) + "]",
                 locus::Format(v) + " is outside " + locus::Format(min) + " to " +
                     locus::Format(max) + ", the limits of " +
                     (gains ? "gains" : "frequencies (rad/s)"));
      }
    }
  }
  return {lo, hi};
}

std::vector<Complex> Roots(const Context& ctx, const toml::node& node, const std::string& key) {
  const auto* arr = node.as_array();
  if (!arr) ctx.Fail(node, key, "expected an array of roots (a number, or [re, im] for a pair)");
  std::vector<Complex> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::node& item = *arr->get(i);
    const std::string k = key + "[" + std::to_string(i) + "]";
    if (const auto* pair = item.as_array()) {
      if (pair->size() != 2) ctx.Fail(item, k, "a complex root is [re, im]");
      const double re = Number(ctx, *pair->get(0), k + "[0]");
      const double im = Number(ctx, *pair->get(1), k + "[1]");
      if (im == 0.0) {
        out.emplace_back(re, 0.0);
      } else {
        out.emplace_back(re, std::abs(im));
        out.emplace_back(re, -std::abs(im));
      }
    } else {
      out.emplace_back(Number(ctx, item, k), 0.0);
    }
  }
  return out;
}

// [model] state_space = {...} or mass_chain = "..." (sparse_model.hpp), with series / pilot.
void ParseSparseModel(const Context& ctx, const toml::table& model, const std::string& base_dir,
                      Scenario& sc) {
  ScenarioSparseModel& sp = sc.sparse;
  auto resolve = [&](const std::string& f) {
    const std::filesystem::path p(f);
    return p.is_absolute() ? p.string() : (std::filesystem::path(base_dir) / p).string();
  };
  if (const auto* node = model.get("state_space")) {
    sc.model_kind = "state_space";
    const auto* t = node->as_table();
    if (t == nullptr)
      ctx.Fail(*node, "model.state_space", "expected a table { a = \"A.mtx\", ... }");
    if (detail::IsDenseStateSpace(*t)) {  // inline A, B, C, D: a transfer function (zpk)
      for (const char* key : {"series", "pilot"}) {
        if (const auto* n = model.get(key)) {
          ctx.Fail(*n, std::string("model.") + key,
                   "not with an inline state space (a = [[...]]): only with Matrix Market files "
                   "or mass_chain");
        }
      }
      const detail::TomlFail fail = [&ctx](const toml::node& n, const std::string& k,
                                           const std::string& m) { ctx.Fail(n, k, m); };
      const StateSpace g = detail::ParseDenseStateSpace(*t, fail);
      Zpk zpk;
      const std::string problem = detail::DenseConversionProblem(g, &zpk);
      if (!problem.empty()) {  // the response path, as a sparse model
        sp.dense = std::make_shared<const StateSpace>(g);
        sp.dense_reason = problem;
        sp.delay_s = g.Delay();
        return;
      }
      sc.model_kind = "zpk";
      sc.zeros = zpk.zeros;
      sc.poles = zpk.poles;
      sc.gain = zpk.gain;
      sc.delay_s = zpk.delay_s;
      return;
    }
    RejectUnknownKeys(ctx, *t, "model.state_space.",
                      {"a", "b", "c", "d", "e", "delay_s", "open_loop_rhp_poles"});
    for (const char* key : {"a", "b", "c"}) {
      if (!t->contains(key)) {
        ctx.Fail(*node, std::string("model.state_space.") + key, "missing (A, B and C are needed)");
      }
    }
    auto file = [&](const char* key) {
      const auto* n = t->get(key);
      return n ? resolve(String(ctx, *n, std::string("model.state_space.") + key)) : std::string();
    };
    sp.a = file("a");
    sp.b = file("b");
    sp.c = file("c");
    sp.d = file("d");
    sp.e = file("e");
    if (const auto* n = t->get("delay_s")) {
      sp.delay_s = Number(ctx, *n, "model.state_space.delay_s");
      if (!(sp.delay_s >= 0.0) || !std::isfinite(sp.delay_s)) {
        ctx.Fail(*n, "model.state_space.delay_s", "a delay must be finite and >= 0");
      }
      if (!limits::DelayInLimits(sp.delay_s)) {
        ctx.Fail(*n, "model.state_space.delay_s", limits::DelayLimitMessage());
      }
    }
    if (const auto* n = t->get("open_loop_rhp_poles")) {
      const auto* i = n->as_integer();
      if (i == nullptr || i->get() < 0 || i->get() > 1000000000) {
        ctx.Fail(*n, "model.state_space.open_loop_rhp_poles", "expected an integer >= 0");
      }
      sp.open_loop_rhp_poles = static_cast<int>(i->get());
    }
  } else {
    sc.model_kind = "mass_chain";
    sp.mass_chain = String(ctx, *model.get("mass_chain"), "model.mass_chain");
  }
  if (const auto* n = model.get("series")) sp.series = String(ctx, *n, "model.series");
  if (const auto* n = model.get("pilot")) sp.pilot = String(ctx, *n, "model.pilot");
}

// [model] frd = "file.csv" with optional open_loop_rhp_poles and column (nothing else).
void ParseFrdModel(const Context& ctx, const toml::table& model, const std::string& base_dir,
                   Scenario& sc) {
  for (const auto& [k, node] : model) {
    const std::string key(k.str());
    if (key != "frd" && key != "open_loop_rhp_poles" && key != "column") {
      ctx.Fail(node, "model." + key,
               "not with frequency-response data (frd takes only open_loop_rhp_poles and "
               "column)");
    }
  }
  sc.model_kind = "frd";
  const std::filesystem::path p(String(ctx, *model.get("frd"), "model.frd"));
  sc.frd.file = p.is_absolute() ? p.string() : (std::filesystem::path(base_dir) / p).string();
  if (const auto* n = model.get("column")) sc.frd.column = String(ctx, *n, "model.column");
  if (const auto* n = model.get("open_loop_rhp_poles")) {
    const auto* i = n->as_integer();
    if (i == nullptr || i->get() < 0 || i->get() > 1000000000) {
      ctx.Fail(*n, "model.open_loop_rhp_poles", "expected an integer >= 0");
    }
    sc.frd.open_loop_rhp_poles = static_cast<int>(i->get());
  }
}

void ParseModel(const Context& ctx, const toml::table& model, const std::string& base_dir,
                Scenario& sc) {
  if (model.contains("frd")) {
    ParseFrdModel(ctx, model, base_dir, sc);
    return;
  }
  for (const char* key : {"open_loop_rhp_poles", "column"}) {
    if (const auto* n = model.get(key)) {
      ctx.Fail(*n, std::string("model.") + key, "only with frd = \"FILE.csv\"");
    }
  }
  RejectUnknownKeys(ctx, model, "model.",
                    {"expression", "zeros", "poles", "gain", "delay_s", "builtin", "gain_name",
                     "state_space", "mass_chain", "series", "pilot", "frd"});
  const bool has_expr = model.contains("expression");
  const bool has_zpk = model.contains("poles") || model.contains("zeros") || model.contains("gain");
  const bool has_builtin = model.contains("builtin");
  const bool has_sparse = model.contains("state_space") || model.contains("mass_chain");
  if (int(has_expr) + int(has_zpk) + int(has_builtin) + int(model.contains("state_space")) +
          int(model.contains("mass_chain")) !=
      1) {
    ctx.Fail(model, "model",
             "give exactly one of: expression, poles/zeros/gain, builtin, state_space, "
             "mass_chain");
  }
  for (const char* key : {"series", "pilot"}) {
    if (model.contains(key) && !has_sparse) {
      ctx.Fail(*model.get(key), std::string("model.") + key,
               "only with state_space or mass_chain (write the factor into the expression)");
    }
  }
  if (has_sparse) {
    if (model.contains("delay_s")) {
      ctx.Fail(*model.get("delay_s"), "model.delay_s",
               "give the delay inside state_space (delay_s) or in the series expression");
    }
    ParseSparseModel(ctx, model, base_dir, sc);
  } else if (has_expr) {
    sc.model_kind = "expression";
    sc.expression = String(ctx, *model.get("expression"), "model.expression");
    if (model.contains("delay_s"))
      ctx.Fail(*model.get("delay_s"), "model.delay_s",
               "write the delay as exp(-T*s) in the expression");
  } else if (has_zpk) {
    sc.model_kind = "zpk";
    if (!model.contains("poles"))
      ctx.Fail(model, "model.poles", "a zpk model needs poles (may be [])");
    sc.poles = Roots(ctx, *model.get("poles"), "model.poles");
    if (model.contains("zeros")) sc.zeros = Roots(ctx, *model.get("zeros"), "model.zeros");
    if (model.contains("gain")) sc.gain = Number(ctx, *model.get("gain"), "model.gain");
    if (model.contains("delay_s")) {
      sc.delay_s = Number(ctx, *model.get("delay_s"), "model.delay_s");
      if (sc.delay_s < 0.0)
        ctx.Fail(*model.get("delay_s"), "model.delay_s", "a delay must be >= 0");
      if (!limits::DelayInLimits(sc.delay_s))
        ctx.Fail(*model.get("delay_s"), "model.delay_s", limits::DelayLimitMessage());
    }
  } else {
    sc.model_kind = "builtin";
    sc.builtin = String(ctx, *model.get("builtin"), "model.builtin");
    if (model.contains("delay_s"))
      ctx.Fail(*model.get("delay_s"), "model.delay_s",
               "a built-in scenario has its own delays; set its parameters instead");
  }
  if (model.contains("gain_name")) {
    sc.gain_name = String(ctx, *model.get("gain_name"), "model.gain_name");
    if (!sc.parameters.contains(sc.gain_name) && sc.model_kind != "builtin") {
      ctx.Fail(*model.get("gain_name"), "model.gain_name",
               "'" + sc.gain_name + "' is not in [parameters]");
    }
  }
}

// "exact" or "pade:N" with 1 <= N <= tol::kPadeMaxOrder.
std::string DelayModel(const Context& ctx, const toml::node& node, const std::string& key) {
  const std::string delay = String(ctx, node, key);
  bool ok = delay == "exact";
  if (!ok && delay.rfind("pade:", 0) == 0) {
    const std::string digits = delay.substr(5);
    ok = !digits.empty() && digits.size() <= 2 &&
         digits.find_first_not_of("0123456789") == std::string::npos && std::stoi(digits) >= 1 &&
         std::stoi(digits) <= tol::kPadeMaxOrder;
  }
  if (!ok) {
    ctx.Fail(
        node, key,
        "expected \"exact\" or \"pade:N\" with 1 <= N <= " + std::to_string(tol::kPadeMaxOrder) +
            " (higher orders cannot be computed to the certified accuracy)");
  }
  return delay;
}

void ParseAnalysis(const Context& ctx, const toml::table& t, ScenarioAnalysis& a) {
  RejectUnknownKeys(ctx, t, "analysis.", {"delay", "range_rad_s", "points", "gains", "at_gain"});
  if (const auto* n = t.get("delay")) a.delay = DelayModel(ctx, *n, "analysis.delay");
  if (const auto* n = t.get("range_rad_s"))
    a.range_rad_s = Range(ctx, *n, "analysis.range_rad_s", true);
  if (const auto* n = t.get("gains")) a.gains = Range(ctx, *n, "analysis.gains", true);
  if (const auto* n = t.get("points")) {
    const auto* i = n->as_integer();
    if (!i || i->get() < 2 || i->get() > 1000000)
      ctx.Fail(*n, "analysis.points", "expected an integer in [2, 1000000]");
    a.points = static_cast<int>(i->get());
  }
  if (const auto* n = t.get("at_gain")) a.at_gain = Number(ctx, *n, "analysis.at_gain");
}

// One [[plot]] table (`k` is "plot[N]").
ScenarioPlot ParsePlot(const Context& ctx, const toml::table& t, const std::string& k,
                       const std::string& base_dir) {
  RejectUnknownKeys(ctx, t, k + ".",
                    {"type", "file", "title", "delay", "gains", "window", "xlim", "ylim"});
  ScenarioPlot plot;
  plot.scenario_file = ctx.file;
  for (const auto& [key, node] : t) {
    const std::string name(key.str());
    plot.where[name] = ctx.At(node, k + "." + name);
  }
  if (!t.contains("type")) ctx.Fail(t, k + ".type", "missing");
  if (!t.contains("file")) ctx.Fail(t, k + ".file", "missing");
  plot.type = String(ctx, *t.get("type"), k + ".type");
  static const std::set<std::string> kTypes{"bode", "nyquist", "nichols", "rlocus"};
  if (!kTypes.contains(plot.type))
    ctx.Fail(*t.get("type"), k + ".type", "expected one of " + Join(kTypes));
  plot.file = String(ctx, *t.get("file"), k + ".file");
  const std::filesystem::path f(plot.file);
  plot.file = f.is_absolute() ? f.string() : (std::filesystem::path(base_dir) / f).string();
  for (const char* key : {"gains", "window"}) {
    if (const auto* n = t.get(key); n != nullptr && plot.type != "rlocus") {
      ctx.Fail(*n, k + "." + key,
               "only for type = \"rlocus\" (this plot is \"" + plot.type + "\")");
    }
  }
  if (const auto* n = t.get("title")) plot.title = String(ctx, *n, k + ".title");
  if (const auto* n = t.get("delay")) plot.delay = DelayModel(ctx, *n, k + ".delay");
  if (const auto* n = t.get("gains")) plot.gains = Range(ctx, *n, k + ".gains", true);
  if (const auto* n = t.get("window")) {
    const std::string key = k + ".window";
    const auto* w = n->as_table();
    if (w == nullptr)
      ctx.Fail(*n, key, "expected { re = [RE_MIN, RE_MAX], im = [IM_MIN, IM_MAX] }");
    RejectUnknownKeys(ctx, *w, key + ".", {"re", "im"});
    for (const char* part : {"re", "im"}) {
      if (!w->contains(part)) {
        ctx.Fail(*n, key + "." + part,
                 "missing (expected { re = [RE_MIN, RE_MAX], im = [IM_MIN, IM_MAX] })");
      }
    }
    const auto re = Range(ctx, *w->get("re"), key + ".re", false);
    const auto im = Range(ctx, *w->get("im"), key + ".im", false);
    plot.window = SPlaneWindow{re.first, re.second, im.first, im.second};
  }
  if (const auto* n = t.get("xlim")) plot.xlim = Range(ctx, *n, k + ".xlim", false);
  if (const auto* n = t.get("ylim")) plot.ylim = Range(ctx, *n, k + ".ylim", false);
  return plot;
}

}  // namespace

InputLocation ScenarioPlot::Where(const std::string& key) const {
  if (const auto it = where.find(key); it != where.end()) return it->second;
  return {.input = scenario_file, .key = "plot[" + std::to_string(index) + "]." + key};
}

Scenario ParseScenario(const std::string& text, const std::string& name,
                       const std::string& base_dir) {
  Context ctx{name};
  toml::table root;
  try {
    root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    InputLocation loc{.input = name};
    if (e.source().begin.line > 0) {
      loc.line = e.source().begin.line;
      loc.column = e.source().begin.column;
    }
    throw InputError(loc, "TOML syntax: " + std::string(e.description()));
  }
  Scenario sc;
  sc.file = name;
  RejectUnknownKeys(ctx, root, "", {"description", "parameters", "model", "analysis", "plot"});
  if (const auto* d = root.get("description")) sc.description = String(ctx, *d, "description");
  if (const auto* p = root.get("parameters")) {
    const auto* table = p->as_table();
    if (!table) ctx.Fail(*p, "parameters", "expected a table of name = number");
    for (const auto& [key, node] : *table) {
      const std::string k(key.str());
      if (k == "s" || k == "exp")
        ctx.Fail(node, "parameters." + k, "'" + k + "' is reserved in expressions");
      sc.parameters[k] = Number(ctx, node, "parameters." + k);
    }
  }
  const auto* model = root.get("model");
  if (!model) throw InputError({.input = name, .key = "model"}, "missing [model] table");
  if (!model->as_table()) ctx.Fail(*model, "model", "expected a table");
  sc.model_line = model->source().begin.line;
  ParseModel(ctx, *model->as_table(), base_dir, sc);
  if (const auto* a = root.get("analysis")) {
    if (!a->as_table()) ctx.Fail(*a, "analysis", "expected a table");
    ParseAnalysis(ctx, *a->as_table(), sc.analysis);
  }
  if (const auto* plots = root.get("plot")) {
    const auto* arr = plots->as_array();
    if (!arr) ctx.Fail(*plots, "plot", "expected [[plot]] tables");
    for (std::size_t i = 0; i < arr->size(); ++i) {
      const std::string k = "plot[" + std::to_string(i) + "]";
      const auto* t = arr->get(i)->as_table();
      if (!t) ctx.Fail(*arr->get(i), k, "expected a table");
      ScenarioPlot plot = ParsePlot(ctx, *t, k, base_dir);
      plot.index = i;
      sc.plots.push_back(std::move(plot));
    }
  }
  // Build once now so that a model that does not parse is reported at load time. A mass chain
  // is checked without being built: its cost grows with N (a 1e6-mass chain takes seconds), and
  // every analysis builds it anyway (found by scenario_fuzz: mass_chain = "880892").
  if (sc.model_kind == "frd") {
    (void)LoadFrdCsv(sc.frd.file, sc.frd.column);  // names the data file, line and column
  } else if (sc.model_kind == "mass_chain") {
    std::string pilot;
    (void)ParseMassChainSpec(sc.sparse.mass_chain, sc.file + ", key 'model.mass_chain'", &pilot);
    if (!sc.sparse.series.empty()) {
      (void)ParseTransferFunction(sc.sparse.series, sc.parameters, sc.file + ", key 'series'");
    }
  } else {
    (void)sc.Build();
  }
  return sc;
}

Scenario LoadScenarioFile(const std::string& path) {
  const std::string text = ReadRegularFile(path, "scenario file");
  const std::string base = std::filesystem::path(path).parent_path().string();
  return ParseScenario(text, path, base.empty() ? "." : base);
}

ModelSource Scenario::Build(const Parameters& overrides) const {
  const bool sparse_model = model_kind == "state_space" || model_kind == "mass_chain";
  Parameters values = parameters;
  for (const auto& [k, v] : overrides) {
    if (sparse_model) break;  // BuildSparseModelSource sorts the overrides
    if (model_kind != "builtin" && !parameters.contains(k)) {
      std::set<std::string> known;
      for (const auto& [name, value] : parameters) known.insert(name);
      throw InputError({.input = file, .key = k},
                       "not a parameter of this scenario (its parameters: " +
                           (known.empty() ? std::string("none") : Join(known)) + ")");
    }
    values[k] = v;
  }
  const std::string where = file + ":" + std::to_string(model_line) + ", key 'model'";
  if (model_kind == "frd") RefuseFrdModel(where, frd.file);
  ModelSource out;
  if (model_kind == "expression") {
    out.loop = ParseTransferFunction(expression, values, file + ", key 'model.expression'");
  } else if (model_kind == "zpk") {
    out.loop = TransferFunction::FromZpk(zeros, poles, gain, delay_s);
  } else if (model_kind == "state_space" || model_kind == "mass_chain") {
    out = BuildSparseModelSource(sparse, parameters, overrides, file);
  } else {
    const pilot::BuiltinScenario* b = pilot::FindBuiltinScenario(builtin);
    if (b == nullptr)
      out = LoadModel(builtin, where, values);  // names the bad builtin
    else
      out = detail::BuiltinModel(*b, where, values);
  }
  out.kind = "scenario-file";
  out.name = file;
  out.description = description.empty() ? "scenario " + file : description;
  if (!gain_name.empty()) {
    out.gain_name = gain_name;
    const auto it = values.find(gain_name);
    if (it != values.end()) out.nominal_gain = it->second;
  }
  for (const auto& [k, v] : overrides) out.assumptions.push_back(k + " = " + locus::Format(v));
  return out;
}

}  // namespace locus
