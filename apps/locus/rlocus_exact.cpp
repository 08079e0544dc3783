// `locus rlocus` for an exact-delay loop (rlocus_exact.hpp).
#include "rlocus_exact.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <vector>

#include "delay_locus.hpp"
#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/delay/pade.hpp"
#include "locus/io/root_locus_io.hpp"
#include "locus/rootlocus/delay_root_locus.hpp"
#include "staged_outputs.hpp"

namespace locus::cli {
namespace {

double WindowNumber(const std::string& item, const std::string& text) {
  const char* begin = item.c_str();
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(begin, &end);
  if (item.empty() || end != begin + item.size() || errno == ERANGE || !std::isfinite(x)) {
    throw InputError({.input = "--window", .position = text.find(item), .text = text},
                     "'" + item + "' is not a finite number");
  }
  return x;
}

// "RE_MIN:RE_MAX,IM_MIN:IM_MAX".
SPlaneWindow ParseWindow(const std::string& text) {
  const std::size_t comma = text.find(',');
  const auto pair = [&](const std::string& part, std::size_t offset, double* lo, double* hi) {
    const std::size_t colon = part.find(':');
    if (colon == std::string::npos || part.find(':', colon + 1) != std::string::npos) {
      throw InputError({.input = "--window", .position = offset, .text = text},
                       "expected RE_MIN:RE_MAX,IM_MIN:IM_MAX, e.g. -4:1,-10:10");
    }
    *lo = WindowNumber(part.substr(0, colon), text);
    *hi = WindowNumber(part.substr(colon + 1), text);
  };
  if (comma == std::string::npos || text.find(',', comma + 1) != std::string::npos) {
    throw InputError({.input = "--window", .text = text},
                     "expected RE_MIN:RE_MAX,IM_MIN:IM_MAX, e.g. -4:1,-10:10");
  }
  SPlaneWindow w;
  pair(text.substr(0, comma), 0, &w.re_min, &w.re_max);
  pair(text.substr(comma + 1), comma + 1, &w.im_min, &w.im_max);
  if (!(w.re_min < w.re_max) || !(w.im_min < w.im_max)) {
    throw InputError({.input = "--window", .text = text},
                     "needs RE_MIN < RE_MAX and IM_MIN < IM_MAX");
  }
  return w;
}

std::string Join(const std::vector<Complex>& zs) {
  if (zs.empty()) return "none";
  std::string out;
  for (Complex z : zs) out += (out.empty() ? "" : ", ") + locus::Format(z);
  return out;
}

std::string Crossing(const WindowCrossing& c, const std::string& k) {
  return locus::Format(c.s, 8) + " (" + WindowEdgeName(c.edge) + " edge, " + k + " = " +
         locus::Format(c.gain, 8) + ")";
}

void PrintTable(const ExactLocusRequest& rq, const DelayRootLocusResult& res,
                const std::optional<GainAtPoint>& point, const RootLocusResult* pade) {
  const ModelSource& model = rq.input->model;
  const RootLocusResult& r = res.locus;
  const RootLocusDiagnostics& d = r.diagnostics;
  const std::string& k = model.gain_name;
  const SPlaneWindow& w = res.window;
  std::cout << "model         " << model.name << "  (" << model.kind << ")\n"
            << "G(s)          " << rq.g.ToString() << "   [L = " << k << " G, nominal " << k
            << " = " << locus::Format(model.nominal_gain) << "]\n"
            << "delay         exp(-" << locus::Format(rq.g.Delay())
            << " s) exact: the roots of D(s) + " << k << " N(s) exp(-"
            << locus::Format(rq.g.Delay()) << " s) inside the window\n";
  for (const std::string& a : model.assumptions) std::cout << "assumes       " << a << "\n";
  std::cout << "locus         1 + " << k << " G(s) = 0, " << k
            << (r.negative ? " <= 0 (0 deg)" : " >= 0 (180 deg)") << "\n"
            << "window        Re s in [" << locus::Format(w.re_min) << ", "
            << locus::Format(w.re_max) << "], Im s in [" << locus::Format(w.im_min) << ", "
            << locus::Format(w.im_max) << "]"
            << (res.window_automatic ? " (automatic: the dominant region)" : "") << "\n"
            << "gain range    |" << k << "| in [" << locus::Format(d.gain_min) << ", "
            << locus::Format(d.gain_max) << "]"
            << (d.gain_max_automatic ? " (automatic: a decade past the last event in the window)"
                                     : "")
            << "\n\n";
  std::vector<Complex> poles, zeros;
  for (Complex p : r.poles)
    if (w.Contains(p)) poles.push_back(p);
  for (Complex z : r.zeros)
    if (w.Contains(z)) zeros.push_back(z);
  std::cout << "poles         " << Join(poles) << "\n"
            << "zeros         " << Join(zeros) << "\n";
  if (r.breakaway.empty()) std::cout << "breakaway     none in the window\n";
  for (std::size_t i = 0; i < r.breakaway.size(); ++i) {
    const BreakawayPoint& b = r.breakaway[i];
    std::cout << (i ? "              " : "breakaway     ") << "s = " << locus::Format(b.s, 12)
              << "   " << k << " = " << locus::Format(b.gain, 12) << "   (" << b.multiplicity
              << " branches)\n";
  }
  for (std::size_t i = 0; i < r.departure.size(); ++i) {
    if (!w.Contains(r.departure[i].pole)) continue;
    std::cout << (i ? "              " : "departure     ") << "from "
              << locus::Format(r.departure[i].pole, 10) << ": "
              << locus::Format(r.departure[i].angle_deg, 10) << " deg\n";
  }
  const char* title = "jw crossings  ";
  if (r.jw_crossings.empty()) std::cout << title << "none in the window\n";
  for (const JwCrossing& x : r.jw_crossings) {
    std::cout << title << "omega = " << locus::Format(x.omega_rad_s, 12) << " rad/s   " << k
              << " = " << locus::Format(x.gain, 12) << "\n";
    title = "              ";
  }
  if (pade != nullptr) {
    title = "jw (Pade)     ";
    for (const JwCrossing& x : pade->jw_crossings) {
      if (x.omega_rad_s > w.im_max) continue;
      std::cout << title << "omega = " << locus::Format(x.omega_rad_s, 12) << " rad/s   " << k
                << " = " << locus::Format(x.gain, 12) << "\n";
      title = "              ";
    }
  }
  if (r.at_gain) {
    std::cout << "at " << k << " = " << locus::Format(r.at_gain->gain) << "  closed-loop poles in "
              << "the window (" << r.at_gain->poles.size()
              << (r.at_gain->converged ? ", all of them by the boundary count" : ", NOT certified")
              << "): " << Join(r.at_gain->poles) << "\n";
    if (!r.at_gain->converged) std::cout << "              " << r.at_gain->message << "\n";
  }
  if (point) {
    std::cout << "at s = " << locus::Format(point->s) << "   " << k << " = "
              << locus::Format(point->gain, 12) << " (imaginary part "
              << locus::Format(point->gain_imag + 0.0, 3) << ": "
              << (point->on_locus ? "on the locus" : "not on the locus") << ")\n";
  }
  std::cout << "\n";
  int entered = 0, left = 0;
  for (const auto& e : res.entries) entered += e.has_value();
  for (const auto& e : res.exits) left += e.has_value();
  std::cout << "branches      " << r.branches.size() << " traced (" << entered << " entering and "
            << left << " leaving through the boundary), " << d.points << " points, "
            << d.checkpoints << " checkpoints (" << d.certified
            << " certified by the boundary count, " << d.resolves << " with a re-solve), "
            << (d.jumps_detected + d.discontinuities == 0
                    ? std::string("no jump")
                    : std::to_string(d.jumps_detected + d.discontinuities) + " repair(s)")
            << "\n";
  if (!d.complete) std::cout << "INCOMPLETE    " << d.why_incomplete << "\n";
  for (std::size_t i = 0; i < r.branches.size(); ++i) {
    const std::string from = res.entries[i] ? "boundary " + Crossing(*res.entries[i], k)
                                            : locus::Format(r.branches[i].front().s, 8);
    const std::string to =
        res.exits[i] ? "boundary " + Crossing(*res.exits[i], k) : r.branch_ends[i].Describe();
    std::cout << "              " << i << ": from " << from << " to " << to << "\n";
  }
  if (pade != nullptr) {
    std::cout << "Pade model    " << pade->branches.size() << " branches traced (the ["
              << *rq.compare_pade << "/" << *rq.compare_pade
              << "] approximant in place of the delay)\n";
  }
  for (const std::string& n : d.notes) std::cout << "note          " << n << "\n";
}

}  // namespace

int RunExactDelayLocus(const ExactLocusRequest& rq) {
  std::optional<SPlaneWindow> window;
  if (!rq.window.empty()) window = ParseWindow(rq.window);
  const DelayRootLocusResult res =
      TraceExactDelayLocus(rq.g, rq.options, window, {.input = "--window", .text = rq.window});
  std::optional<RootLocusResult> pade;
  std::optional<TransferFunction> pade_g;
  if (rq.compare_pade) {
    pade_g = SubstitutePade(rq.g, *rq.compare_pade);
    pade = TracePadeBeside(rq.g, rq.options, res, *rq.compare_pade);
  }
  std::optional<GainAtPoint> point;
  if (rq.point) point = GainForPoint(rq.g, *rq.point, rq.options.negative);
  StagedOutputs out;
  if (!rq.csv.empty()) out.WriteText(rq.csv, io::RootLocusCsv(res.locus));
#if LOCUS_HAVE_PLOTS
  if (rq.plot.Requested()) {
    const ModelInput& input = *rq.input;
    const std::string name = input.scenario && !input.scenario->description.empty()
                                 ? input.scenario->description
                                 : input.model.name;
    std::string title = "Root locus of " + name + " in " + input.model.gain_name + ", exact delay";
    if (pade) title += ", Padé(" + std::to_string(*rq.compare_pade) + ") dashed";
    LocusFigureExtras extras = rq.extras;
    extras.gain_name = input.model.gain_name;
    const plots::RootLocusPlot fig =
        ExactLocusFigure(res, title, extras, pade ? &*pade : nullptr, rq.compare_pade.value_or(0));
    out.Plot(rq.plot, fig);
  }
#endif
  out.Commit();
  if (rq.json) {
    std::cout << io::DelayRootLocusToJson(res, rq.input->model, rq.g, point,
                                          pade ? &*pade : nullptr, rq.compare_pade.value_or(0),
                                          pade_g ? &*pade_g : nullptr)
                     .dump(1)
              << "\n";
  } else {
    PrintTable(rq, res, point, pade ? &*pade : nullptr);
    if (!rq.csv.empty()) std::cout << "wrote " << rq.csv << "\n";
    if (!rq.plot.path.empty()) std::cout << "wrote " << rq.plot.path << "\n";
  }
  return res.locus.diagnostics.complete ? 0 : 1;
}

}  // namespace locus::cli
