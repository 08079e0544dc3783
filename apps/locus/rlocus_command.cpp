// `locus rlocus MODEL [--delay exact|pade:N] [--pade N] [--window RE_MIN:RE_MAX,IM_MIN:IM_MAX]
//  [--compare-pade N] [--gains KMIN:KMAX] [--negative] [--at-gain K]
//  [--at-point RE,IM] [--json] [--csv FILE] [-p NAME=VALUE]... [--plot FILE] [--show]
//  [--zeta Z,...] [--wn W,...] [--no-gain-ticks] [--all-points]`: the root locus of 1 + K G = 0.
//
// The model's loop L is taken at its nominal gain: G = L / nominal_gain, K is the model's gain
// variable (K for an expression, the visual gain of a scenario), and the closed-loop poles at the
// nominal gain are reported (or at --at-gain). A loop with a delay is traced with the exact delay
// by default: the branches of the quasi-polynomial inside a window of the s-plane (--window, by
// default the dominant region; rlocus_exact.cpp, locus/rootlocus/delay_root_locus.hpp), with
// every closed-loop pole inside the window at --at-gain; --compare-pade N traces the Pade model
// beside it. With --delay pade:N (or --pade N) the delay is replaced by the [N/N] approximant
// and traced; the exact crossings are reported beside those of the approximant.
//
// JSON: {"poles", "zeros", "asymptotes": {"centroid", "angles_deg"}, "breakaway": [{"s", "gain",
// "multiplicity"}], "departure": [{"pole", "angle_deg"}], "arrival": [{"zero", "angle_deg"}],
// "jw_crossings": [{"omega_rad_s", "gain"}], "branches": [[{"gain", "re", "im"}, ...], ...],
// "gain_marks": [[{"gain", "re", "im"}, ...], ...] (each branch at K = 10^n), "at_gain":
// {"gain", "poles"}} plus the model, gain variable, range, ends of the branches,
// exact delay crossings, --at-point and the diagnostics. Complex numbers are {"re", "im"}.
// CSV (--csv): one row per traced point, branch,gain,re,im (re in 1/s, im in rad/s). A straight
// stretch along the real axis is given by its ends and special points (its other traced points
// are collinear); --all-points keeps every point the tracer accepted.
// The JSON and the CSV are written by locus/io/root_locus_io.hpp (the full JSON schema is there).
//
// --plot FILE / --show draw the locus: branches coloured by branch, open-loop poles x and zeros
// o, asymptotes, breakaway points, j omega crossings labelled with their gains, the closed-loop
// poles at --at-gain (default the nominal gain), gain ticks at K = 10^n (--no-gain-ticks: none),
// constant-damping lines (--zeta 0.2,0.5,0.7) and constant-omega_n circles (--wn 1,2). An
// exact-delay locus is drawn in its window. A scenario file's [analysis] delay (pade:N as --pade
// N), gains and at_gain apply unless given here. Bad options exit 2 naming the option; no file is
// written when the command fails.
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "command.hpp"
#include "figures.hpp"
#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/core/limits.hpp"
#include "locus/delay/pade.hpp"
#include "locus/delay/tolerances.hpp"
#include "locus/io/root_locus_io.hpp"
#include "locus/model/expression.hpp"
#include "locus/rootlocus/root_locus.hpp"
#include "locus/scenario/model_source.hpp"
#include "model_input.hpp"
#include "param_option.hpp"
#include "rlocus_exact.hpp"
#include "staged_outputs.hpp"

namespace locus::cli::rlocus_command {
namespace {

struct State {
  std::string model;
  std::optional<int> pade;
  std::string delay;  // --delay exact|pade:N
  std::string window;
  std::optional<int> compare_pade;
  std::string gains;
  bool negative = false;
  std::optional<double> at_gain;
  std::string at_point;
  bool json = false;
  std::string csv;
  std::vector<std::string> parameters;
  std::string zeta;
  std::string wn;
  bool no_gain_ticks = false;
  bool all_points = false;
  PlotRequest plot;
};

// A whole-string floating-point number, or InputError naming the option.
double ParseNumber(const std::string& text, const std::string& option, const std::string& whole) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(begin, &end);
  if (text.empty() || end != begin + text.size() || errno == ERANGE || !std::isfinite(x)) {
    throw InputError(
        {.input = option, .position = static_cast<std::size_t>(whole.find(text)), .text = whole},
        "'" + text + "' is not a finite number");
  }
  return x;
}

void ParseGains(const std::string& text, RootLocusOptions* o) {
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos || text.find(':', colon + 1) != std::string::npos) {
    throw InputError({.input = "--gains", .text = text}, "expected KMIN:KMAX, e.g. 0:100");
  }
  const double lo = ParseNumber(text.substr(0, colon), "--gains", text);
  const double hi = ParseNumber(text.substr(colon + 1), "--gains", text);
  if (lo < 0.0 || hi <= lo) {
    throw InputError({.input = "--gains", .text = text},
                     "needs 0 <= KMIN < KMAX (magnitudes of K; --negative gives the K <= 0 locus)");
  }
  if (!limits::GainInLimits(lo) || !limits::GainInLimits(hi)) {
    throw InputError({.input = "--gains", .text = text},
                     "KMIN and KMAX must be 0 or from " + locus::Format(limits::kMinGain) + " to " +
                         locus::Format(limits::kMaxGain) + ", the limits of gains");
  }
  o->gain_min = lo;
  o->gain_max = hi;
}

// "A,B,C": numbers, each checked by `ok` (message `need`).
std::vector<double> ParseList(const std::string& text, const std::string& option,
                              bool (*ok)(double), const std::string& need) {
  std::vector<double> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string item =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const double x = ParseNumber(item, option, text);
    if (!ok(x)) {
      throw InputError({.input = option, .position = start, .text = text},
                       "'" + item + "': " + need);
    }
    out.push_back(x);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

Complex ParsePoint(const std::string& text) {
  const std::size_t comma = text.find(',');
  if (comma == std::string::npos || text.find(',', comma + 1) != std::string::npos) {
    throw InputError({.input = "--at-point", .text = text}, "expected RE,IM, e.g. -1,0.5");
  }
  return {ParseNumber(text.substr(0, comma), "--at-point", text),
          ParseNumber(text.substr(comma + 1), "--at-point", text)};
}

// What the table prints (PrintTable).
struct Report {
  const ModelSource* model = nullptr;
  const TransferFunction* g = nullptr;  // G = L / nominal gain, as traced
  const RootLocusResult* r = nullptr;
  std::optional<std::vector<JwCrossing>> exact;  // exact delay crossings (delay models)
  std::optional<GainAtPoint> point;
  int pade = 0;
};

std::string Join(const std::vector<Complex>& zs) {
  if (zs.empty()) return "none";
  std::string out;
  for (Complex z : zs) out += (out.empty() ? "" : ", ") + locus::Format(z);
  return out;
}

void PrintCrossings(const char* title, const std::vector<JwCrossing>& c, const std::string& k) {
  if (c.empty()) {
    std::cout << title << "none in the range\n";
    return;
  }
  for (const JwCrossing& x : c) {
    std::cout << title << "omega = " << locus::Format(x.omega_rad_s, 12) << " rad/s   " << k
              << " = " << locus::Format(x.gain, 12) << "\n";
    title = "              ";
  }
}

void PrintTable(const Report& rep) {
  const RootLocusResult& r = *rep.r;
  const std::string& k = rep.model->gain_name;
  const RootLocusDiagnostics& d = r.diagnostics;
  std::cout << "model         " << rep.model->name << "  (" << rep.model->kind << ")\n"
            << "G(s)          " << rep.g->ToString() << "   [L = " << k << " G, nominal " << k
            << " = " << locus::Format(rep.model->nominal_gain) << "]\n";
  if (rep.pade > 0)
    std::cout << "delay         exp(-" << locus::Format(rep.model->loop.Delay())
              << " s) replaced by its [" << rep.pade << "/" << rep.pade << "] Pade approximant\n";
  for (const std::string& a : rep.model->assumptions) std::cout << "assumes       " << a << "\n";
  std::cout << "locus         1 + " << k << " G(s) = 0, " << k
            << (r.negative ? " <= 0 (0 deg)" : " >= 0 (180 deg)") << "\n"
            << "gain range    |" << k << "| ";
  if (!d.traced && d.gain_max_automatic) {
    std::cout << ">= " << locus::Format(d.gain_min) << " (no upper limit: nothing was traced)\n\n";
  } else {
    std::cout << "in [" << locus::Format(d.gain_min) << ", " << locus::Format(d.gain_max) << "]"
              << (d.gain_max_automatic ? " (automatic: branches at their zeros or asymptotes)" : "")
              << "\n\n";
  }
  std::cout << "poles         " << Join(r.poles) << "\n"
            << "zeros         " << Join(r.zeros) << "\n";
  if (r.asymptotes.centroid) {
    std::cout << "asymptotes    centroid " << locus::Format(*r.asymptotes.centroid, 12)
              << ", angles";
    for (double a : r.asymptotes.angles_deg) std::cout << " " << locus::Format(a, 8);
    std::cout << " deg\n";
  } else {
    std::cout << "asymptotes    none\n";
  }
  if (r.breakaway.empty()) std::cout << "breakaway     none in the range\n";
  for (std::size_t i = 0; i < r.breakaway.size(); ++i) {
    const BreakawayPoint& b = r.breakaway[i];
    std::cout << (i ? "              " : "breakaway     ") << "s = " << locus::Format(b.s, 12)
              << "   " << k << " = " << locus::Format(b.gain, 12) << "   (" << b.multiplicity
              << " branches)\n";
  }
  for (std::size_t i = 0; i < r.departure.size(); ++i)
    std::cout << (i ? "              " : "departure     ") << "from "
              << locus::Format(r.departure[i].pole, 10) << ": "
              << locus::Format(r.departure[i].angle_deg, 10) << " deg\n";
  for (std::size_t i = 0; i < r.arrival.size(); ++i)
    std::cout << (i ? "              " : "arrival       ") << "at "
              << locus::Format(r.arrival[i].zero, 10) << ": "
              << locus::Format(r.arrival[i].angle_deg, 10) << " deg\n";
  PrintCrossings(rep.pade > 0 ? "jw (Pade)     " : "jw crossings  ", r.jw_crossings, k);
  if (rep.exact && rep.pade > 0) PrintCrossings("jw (exact)    ", *rep.exact, k);
  if (r.at_gain) {
    std::cout << "at " << k << " = " << locus::Format(r.at_gain->gain) << "  closed-loop poles "
              << Join(r.at_gain->poles) << "\n";
  }
  if (rep.point) {
    std::cout << "at s = " << locus::Format(rep.point->s) << "   " << k << " = "
              << locus::Format(rep.point->gain, 12) << " (imaginary part "
              << locus::Format(rep.point->gain_imag + 0.0, 3) << ": "
              << (rep.point->on_locus ? "on the locus" : "not on the locus") << ")\n";
  }
  std::cout << "\n";
  if (!d.traced) {
    std::cout << "branches      not traced: " << d.why_not_traced << "\n";
  } else {
    std::cout << "branches      " << r.branches.size() << " traced, " << d.points << " points";
    if (d.collinear_dropped > 0)
      std::cout << " (" << d.collinear_dropped << " collinear real-axis points left out)";
    std::cout << ", " << d.checkpoints << " checkpoints (" << d.certified << " certified, "
              << d.resolves << " with a full re-solve), "
              << (d.jumps_detected == 0 ? std::string("no jump")
                                        : std::to_string(d.jumps_detected) + " jump(s) repaired")
              << "\n";
    if (!d.complete) std::cout << "INCOMPLETE    " << d.why_incomplete << "\n";
    for (std::size_t i = 0; i < r.branches.size(); ++i) {
      // A branch the tracer gave up on before the gain range has no point to start from.
      const std::string from = r.branches[i].empty() ? std::string("(no point in the gain range)")
                                                     : locus::Format(r.branches[i].front().s, 8);
      std::cout << "              " << i << ": from " << from << " to "
                << r.branch_ends[i].Describe() << "\n";
    }
  }
  for (const std::string& n : d.notes) std::cout << "note          " << n << "\n";
}

int Run(const State& st) {
  Parameters parameters;
  parameters = ParseParamAssignments(st.parameters);
  RootLocusOptions options;
  if (!st.gains.empty()) ParseGains(st.gains, &options);
  std::optional<Complex> point;
  if (!st.at_point.empty()) point = ParsePoint(st.at_point);
  if (st.at_gain && !std::isfinite(*st.at_gain))
    throw InputError({.input = "--at-gain"}, "the gain must be finite");
  if (st.pade && (*st.pade < 1 || *st.pade > tol::kPadeMaxOrder)) {
    throw InputError({.input = "--pade", .text = std::to_string(*st.pade)},
                     "the Pade order must be in 1.." + std::to_string(tol::kPadeMaxOrder));
  }
  if (st.compare_pade && (*st.compare_pade < 1 || *st.compare_pade > tol::kPadeMaxOrder)) {
    throw InputError({.input = "--compare-pade", .text = std::to_string(*st.compare_pade)},
                     "the Pade order must be in 1.." + std::to_string(tol::kPadeMaxOrder));
  }
  if (st.pade && !st.delay.empty()) {
    throw InputError({.input = "--pade", .text = std::to_string(*st.pade)},
                     "give either --delay " + st.delay + " or --pade N (its alias), not both");
  }
  LocusFigureExtras extras;
  if (!st.zeta.empty())
    extras.damping_ratios = ParseList(
        st.zeta, "--zeta", [](double z) { return z > 0.0 && z < 1.0; },
        "a damping ratio must be in (0, 1)");
  if (!st.wn.empty())
    extras.natural_frequencies_rad_s = ParseList(
        st.wn, "--wn", [](double w) { return w > 0.0; }, "a natural frequency must be > 0 rad/s");
  extras.gain_ticks = !st.no_gain_ticks;
  const ModelInput input = LoadModelInput(st.model, parameters);
  const ModelSource& model = input.model;
  AnalysisChoices choices(input.scenario);
  std::optional<int> pade;
  if (!st.delay.empty()) {
    const int order = choices.Delay(st.delay);
    if (order > 0) pade = order;
  } else {
    pade = choices.PadeOrder(st.pade);
  }
  if (const auto g = choices.Gains(!st.gains.empty())) {
    options.gain_min = g->first;
    options.gain_max = g->second;
  }
  const std::optional<double> at_gain = choices.AtGain(st.at_gain);
  choices.Report();
  const TransferFunction g = model.loop.Scaled(1.0 / model.nominal_gain);
  options.negative = st.negative;
  options.keep_all_points = st.all_points;
  options.at_gain = at_gain ? *at_gain : model.nominal_gain;
  if (g.HasDelay() && !pade) {
    ExactLocusRequest rq;
    rq.input = &input;
    rq.g = g;
    rq.options = options;
    rq.window = st.window;
    rq.compare_pade = st.compare_pade;
    rq.point = point;
    rq.json = st.json;
    rq.csv = st.csv;
    rq.plot = st.plot;
#if LOCUS_HAVE_PLOTS
    rq.extras = extras;
#endif
    return RunExactDelayLocus(rq);
  }
  if (!st.window.empty()) {
    throw InputError({.input = "--window", .text = st.window},
                     "a window is for the exact-delay locus (a loop with a delay, without "
                     "--delay pade:N)");
  }
  if (st.compare_pade) {
    throw InputError({.input = "--compare-pade", .text = std::to_string(*st.compare_pade)},
                     "compares the exact-delay locus with a Pade one: needs a loop with a delay "
                     "traced exactly (no --delay pade:N)");
  }
  Report rep;
  rep.model = &model;
  TransferFunction traced = g;
  if (g.HasDelay()) {
    RootLocusOptions exact_options = options;
    exact_options.at_gain.reset();
    rep.exact = JwCrossings(g, exact_options);
    if (pade) {
      traced = SubstitutePade(g, *pade);
      rep.pade = *pade;
    }
  }
  rep.g = &traced;
  const RootLocusResult r = RootLocus(traced, options);
  rep.r = &r;
  if (point) rep.point = GainForPoint(g, *point, st.negative);
  StagedOutputs out;
  if (!st.csv.empty()) out.WriteText(st.csv, io::RootLocusCsv(r));
#if LOCUS_HAVE_PLOTS
  if (st.plot.Requested()) {
    if (!r.diagnostics.traced) {
      throw InputError({.input = "--plot"}, "nothing to draw: the branches were not traced (" +
                                                r.diagnostics.why_not_traced + ")");
    }
    const std::string name = input.scenario && !input.scenario->description.empty()
                                 ? input.scenario->description
                                 : model.name;
    std::string title = "Root locus of " + name + " in " + model.gain_name;
    if (rep.pade > 0)
      title +=
          ", delay as [" + std::to_string(rep.pade) + "/" + std::to_string(rep.pade) + "] Pade";
    LocusFigureExtras named = extras;
    named.gain_name = model.gain_name;
    out.Plot(st.plot, SmoothRootLocusFigure(traced, options, r, title, named));
  }
#endif
  out.Commit();
  if (st.json) {
    std::cout << io::RootLocusToJson(r, model, traced, rep.pade, rep.exact, rep.point).dump(1)
              << "\n";
  } else {
    PrintTable(rep);
    if (!st.csv.empty()) std::cout << "wrote " << st.csv << "\n";
    if (!st.plot.path.empty()) std::cout << "wrote " << st.plot.path << "\n";
  }
  return 0;
}

Runner Setup(CLI::App& sub) {
  auto state = std::make_shared<State>();
  sub.add_option("MODEL", state->model,
                 "transfer function of s (\"1/(s*(s+1)*(s+2))\"), built-in scenario or scenario "
                 "file; the locus is in its gain variable (K for an expression)")
      ->required();
  sub.add_option("--delay", state->delay,
                 "a delay loop's locus with the exact delay (default: the branches "
                 "of the quasi-polynomial inside a window) or with the delay replaced by its [N/N] "
                 "Pade approximant");
  sub.add_option("--pade", state->pade, "the same as --delay pade:N");
  sub.add_option("--window", state->window,
                 "the s-plane window of the exact-delay locus "
                 "(default: the dominant region: crossings, breakaway points, nearby poles and "
                 "zeros, the closed-loop poles at the nominal gain)");
  sub.add_option("--compare-pade", state->compare_pade,
                 "trace the [N/N] Pade model beside the exact-delay locus and list its "
                 "crossings too");
  sub.add_option("--gains", state->gains,
                 "the |K| range (default: from 0 until every branch is at its zero or "
                 "asymptote)");
  sub.add_flag("--negative", state->negative, "the 0-degree locus, K <= 0");
  sub.add_option("--at-gain", state->at_gain,
                 "closed-loop poles at this K (default: the model's nominal gain)");
  sub.add_option("--at-point", state->at_point,
                 "the gain that puts a closed-loop pole at s = RE + j IM");
  sub.add_flag("--json", state->json, "print everything as JSON");
  sub.add_option("--csv", state->csv, "write the traced points to FILE: branch,gain,re,im");
  sub.add_option("-p,--param", state->parameters, "a value for a name used in MODEL (repeatable)");
  AddPlotOptions(sub, &state->plot, LocusAxes());
  sub.add_option("--zeta", state->zeta,
                 "constant-damping lines on the plot, each in (0, 1), e.g. 0.2,0.5,0.7");
  sub.add_option("--wn", state->wn,
                 "constant natural-frequency circles on the plot, rad/s, e.g. 1,2");
  sub.add_flag("--no-gain-ticks", state->no_gain_ticks,
               "leave out the gain marks at K = 10^n along the branches");
  sub.add_flag("--all-points", state->all_points,
               "keep every traced point (default: a straight stretch along the real axis is given "
               "by its ends and special points)");
  return [state] { return Run(*state); };
}

}  // namespace

LOCUS_COMMAND(Command{.name = "rlocus",
                      .description = "root locus: continuous branches and exact special points",
                      .setup = Setup,
                      .order = 40});

}  // namespace locus::cli::rlocus_command
