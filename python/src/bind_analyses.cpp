// Analyses: stability margins (every crossover), Bode, Nyquist and Nichols data (the root locus
// is bind_root_locus.cpp). Each call runs in C++ with the
// GIL released; results are bound structs whose vectors are NumPy arrays.
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "locus/core/error.hpp"
#include "locus/core/transfer_function.hpp"
#include "locus/frequency/closed_loop.hpp"
#include "locus/frequency/disk_margins.hpp"
#include "locus/frequency/frequency.hpp"
#include "locus/frequency/frequency_curves.hpp"
#include "locus/frequency/margins.hpp"
#include "locus/io/closed_loop_io.hpp"
#include "locus/io/margins_io.hpp"

namespace locus::python {
namespace {

using TF = TransferFunction;
using Values = py::array_t<double, py::array::c_style | py::array::forcecast>;

MarginOptions MakeMarginOptions(int pade_order, double omega_min, double omega_max,
                                bool closed_loop_poles) {
  MarginOptions o;
  o.pade_order = pade_order;
  o.omega_min_rad_s = omega_min;
  o.omega_max_rad_s = omega_max;
  o.closed_loop_poles = closed_loop_poles;
  std::string why;
  if (!o.IsValid(&why)) throw InputError({.input = "margin options"}, why);
  return o;
}

BodeOptions MakeBodeOptions(double omega_min, double omega_max, int points, bool adaptive) {
  BodeOptions o;
  o.omega_min_rad_s = omega_min;
  o.omega_max_rad_s = omega_max;
  o.points = points;
  o.adaptive = adaptive;
  std::string why;
  if (!o.IsValid(&why)) throw InputError({.input = "frequency options"}, why);
  return o;
}

/// Frequencies given by the caller: finite and > 0.
std::vector<double> CheckedOmega(const Values& omega) {
  std::vector<double> w = ToVector(omega, "omega");
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (!(std::isfinite(w[i]) && w[i] > 0.0)) {
      throw InputError({.input = "omega", .position = i, .text = py::repr(py::float_(w[i]))},
                       "every frequency must be finite and > 0 (rad/s)");
    }
  }
  return w;
}

/// Magnitude (dB) and unwrapped phase (deg) at the caller's frequencies.
BodeData BodeAt(const TF& loop, const std::vector<double>& omega) {
  const FrequencyEvaluator ev(loop);
  BodeData b;
  b.omega_rad_s = omega;
  b.magnitude_db.reserve(omega.size());
  b.phase_deg.reserve(omega.size());
  for (double w : omega) {
    b.magnitude_db.push_back(ev.MagnitudeDb(w));
    b.phase_deg.push_back(ev.PhaseDeg(w));
  }
  b.range.lo_rad_s = omega.empty() ? 0.0 : omega.front();
  b.range.hi_rad_s = omega.empty() ? 0.0 : omega.back();
  b.range.rule = "the frequencies given";
  b.base_points = static_cast<int>(omega.size());
  return b;
}

NyquistData NyquistAt(const TF& loop, const std::vector<double>& omega) {
  const FrequencyEvaluator ev(loop);
  NyquistData n;
  n.omega_rad_s = omega;
  for (double w : omega) {
    const Complex l = ev.Response(w);
    n.real.push_back(l.real());
    n.imag.push_back(l.imag());
  }
  n.range.lo_rad_s = omega.empty() ? 0.0 : omega.front();
  n.range.hi_rad_s = omega.empty() ? 0.0 : omega.back();
  n.range.rule = "the frequencies given";
  n.base_points = static_cast<int>(omega.size());
  return n;
}

// What `locus margins` reports: the margins, then the closed-loop frequency quantities and the
// balanced disk margin over the same range, read with the margins' stability verdict.
struct StabilityMarginsResult : MarginReport {
  ClosedLoopFrequencyReport closed_loop;
  DiskMarginReport disk;
};

StabilityMarginsResult StabilityMarginsOf(const TF& loop, const MarginOptions& o) {
  StabilityMarginsResult r;
  static_cast<MarginReport&>(r) = Margins(loop, o);
  ClosedLoopOptions co;
  co.omega_min_rad_s = o.omega_min_rad_s;
  co.omega_max_rad_s = o.omega_max_rad_s;
  co.closed_loop_stable = r.closed_loop_stable;
  DiskMarginOptions dopt;
  dopt.omega_min_rad_s = o.omega_min_rad_s;
  dopt.omega_max_rad_s = o.omega_max_rad_s;
  dopt.closed_loop_stable = r.closed_loop_stable;
  r.closed_loop = ClosedLoopFrequency(loop, co);
  r.disk = DiskMargins(loop, dopt);
  return r;
}

void BindMarginTypes(py::module_& m) {
  py::class_<FrequencyRange>(m, "FrequencyRange", "A frequency interval, rad/s, and its rule.")
      .def_readonly("lo_rad_s", &FrequencyRange::lo_rad_s)
      .def_readonly("hi_rad_s", &FrequencyRange::hi_rad_s)
      .def_readonly("rule", &FrequencyRange::rule)
      .def_readonly("certified", &FrequencyRange::certified);
  py::class_<GainCrossover>(m, "GainCrossover", "|L(j omega)| = 1.")
      .def_readonly("omega_rad_s", &GainCrossover::omega_rad_s)
      .def_readonly("phase_deg", &GainCrossover::phase_deg, "unwrapped phase of L there, deg")
      .def_readonly("phase_margin_deg", &GainCrossover::phase_margin_deg, "in (-180, 180]")
      .def_readonly("delay_margin_s", &GainCrossover::delay_margin_s, ">= 0, s")
      .def_readonly("direction", &GainCrossover::direction, "sign of d|L|/d omega")
      .def_readonly("converged", &GainCrossover::converged)
      .def("__repr__", [](const GainCrossover& g) {
        return "GainCrossover(omega_rad_s=" +
               py::repr(py::float_(g.omega_rad_s)).cast<std::string>() + ", phase_margin_deg=" +
               py::repr(py::float_(g.phase_margin_deg)).cast<std::string>() + ")";
      });
  py::class_<PhaseCrossover>(m, "PhaseCrossover", "arg L(j omega) = -180 - 360 k deg.")
      .def_readonly("omega_rad_s", &PhaseCrossover::omega_rad_s)
      .def_readonly("magnitude", &PhaseCrossover::magnitude, "|L(j omega)|")
      .def_readonly("gain_margin", &PhaseCrossover::gain_margin, "1/|L| (ratio)")
      .def_readonly("gain_margin_db", &PhaseCrossover::gain_margin_db, "-20 log10 |L|")
      .def_readonly("phase_deg", &PhaseCrossover::phase_deg, "the level crossed, deg")
      .def_readonly("direction", &PhaseCrossover::direction)
      .def_readonly("converged", &PhaseCrossover::converged)
      .def("__repr__", [](const PhaseCrossover& p) {
        return "PhaseCrossover(omega_rad_s=" +
               py::repr(py::float_(p.omega_rad_s)).cast<std::string>() +
               ", gain_margin=" + py::repr(py::float_(p.gain_margin)).cast<std::string>() + ")";
      });
  py::class_<NyquistCount>(m, "NyquistCount", "Z = N + P (Nyquist's criterion).")
      .def_readonly("applied", &NyquistCount::applied)
      .def_readonly("open_loop_rhp_poles", &NyquistCount::open_loop_rhp_poles)
      .def_readonly("clockwise_encirclements", &NyquistCount::clockwise_encirclements)
      .def_readonly("closed_loop_rhp_poles", &NyquistCount::closed_loop_rhp_poles)
      .def_readonly("stable", &NyquistCount::stable)
      .def_readonly("detail", &NyquistCount::detail)
      .def_readonly("reason", &NyquistCount::reason);
  py::class_<ClosedLoopPoleCheck>(m, "ClosedLoopPoleCheck", "The closed-loop-pole second opinion.")
      .def_readonly("computed", &ClosedLoopPoleCheck::computed)
      .def_readonly("model", &ClosedLoopPoleCheck::model)
      .def_property_readonly("poles", [](const ClosedLoopPoleCheck& c) { return ToArray(c.poles); })
      .def_readonly("rhp", &ClosedLoopPoleCheck::rhp)
      .def_readonly("on_axis", &ClosedLoopPoleCheck::on_axis)
      .def_readonly("stable", &ClosedLoopPoleCheck::stable)
      .def_readonly("pade_band_rad_s", &ClosedLoopPoleCheck::pade_band_rad_s)
      .def_readonly("reason", &ClosedLoopPoleCheck::reason);
  using R = MarginReport;
  py::class_<StabilityMarginsResult>(m, "StabilityMargins", R"doc(
Every crossover of the unity negative-feedback loop around L, its margins and its stability
(locus.stability_margins). The attributes mirror ``locus margins --json`` (to_dict() gives
that JSON exactly, null as None); margins are inf and their frequencies nan when there is no
crossover of that kind.
)doc")
      .def_readonly("delay_model", &R::delay_model, "'exact' or 'pade:N'")
      .def_readonly("delay_s", &R::delay_s)
      .def_readonly("range", &R::range, "the range of the reported crossovers")
      .def_readonly("gain_crossovers", &R::gain_crossovers, "list of GainCrossover, ascending")
      .def_readonly("phase_crossovers", &R::phase_crossovers, "list of PhaseCrossover, ascending")
      .def_readonly("gain_margin", &R::gain_margin, "headline (smallest |dB|), ratio")
      .def_readonly("gain_margin_db", &R::gain_margin_db)
      .def_readonly("gain_margin_omega_rad_s", &R::gain_margin_omega_rad_s)
      .def_readonly("phase_margin_deg", &R::phase_margin_deg, "headline (smallest |PM|)")
      .def_readonly("phase_margin_omega_rad_s", &R::phase_margin_omega_rad_s)
      .def_readonly("delay_margin_s", &R::delay_margin_s, "the smallest delay margin, s")
      .def_readonly("delay_margin_omega_rad_s", &R::delay_margin_omega_rad_s)
      .def_readonly("closed_loop_stable", &R::closed_loop_stable, "True, False or None")
      .def_readonly("nyquist", &R::nyquist)
      .def_readonly("closed_loop_poles", &R::closed_loop_poles)
      .def_readonly("search_lo_rad_s", &R::search_lo_rad_s)
      .def_readonly("search_hi_rad_s", &R::search_hi_rad_s)
      .def_readonly("notes", &R::notes)
      .def_property_readonly("gain_crossover_frequencies",
                             [](const StabilityMarginsResult& r) {
                               return Column(r.gain_crossovers,
                                             [](const GainCrossover& g) { return g.omega_rad_s; });
                             })
      .def_property_readonly("phase_margins_deg",
                             [](const StabilityMarginsResult& r) {
                               return Column(r.gain_crossovers, [](const GainCrossover& g) {
                                 return g.phase_margin_deg;
                               });
                             })
      .def_property_readonly("delay_margins_s",
                             [](const StabilityMarginsResult& r) {
                               return Column(r.gain_crossovers, [](const GainCrossover& g) {
                                 return g.delay_margin_s;
                               });
                             })
      .def_property_readonly("phase_crossover_frequencies",
                             [](const StabilityMarginsResult& r) {
                               return Column(r.phase_crossovers,
                                             [](const PhaseCrossover& p) { return p.omega_rad_s; });
                             })
      .def_property_readonly("gain_margins",
                             [](const StabilityMarginsResult& r) {
                               return Column(r.phase_crossovers,
                                             [](const PhaseCrossover& p) { return p.gain_margin; });
                             })
      .def_property_readonly(
          "closed_loop",
          [](const StabilityMarginsResult& r) {
            nlohmann::ordered_json j = nlohmann::ordered_json::object();
            io::AppendClosedLoopJson(r.closed_loop, r.disk, &j);
            return JsonToPython(j);
          },
          "dict: sensitivity and complementary peaks, stability margin, bandwidth, DC gains "
          "and the balanced disk margin, as in `locus margins --json`")
      .def(
          "to_dict",
          [](const StabilityMarginsResult& r) {
            nlohmann::ordered_json j = io::MarginsToJson(r);
            io::AppendClosedLoopJson(r.closed_loop, r.disk, &j);
            return JsonToPython(j);
          },
          "The JSON of `locus margins --json` as a dict.");
}

void BindDiskMarginTypes(py::module_& m) {
  py::class_<DiskMarginValues>(m, "DiskMarginValues",
                               "alpha, the disk's gain interval [gain_lo, gain_hi] (ratios and "
                               "dB) and its phase margin (deg).")
      .def_readonly("alpha", &DiskMarginValues::alpha)
      .def_readonly("gain_lo", &DiskMarginValues::gain_lo)
      .def_readonly("gain_hi", &DiskMarginValues::gain_hi)
      .def_readonly("gain_lo_db", &DiskMarginValues::gain_lo_db)
      .def_readonly("gain_hi_db", &DiskMarginValues::gain_hi_db)
      .def_readonly("phase_deg", &DiskMarginValues::phase_deg);
  py::class_<DiskMarginReport>(m, "DiskMarginReport", R"doc(
The disk margin of the loop (locus.disk_margins(L, full=True)): ``margin`` (DiskMarginValues at
the smallest alpha), ``omega_rad_s`` where it is reached (0: DC, inf: infinity), ``skew``,
``closed_loop_stable``, ``converged``, ``range`` searched, ``notes``, and the curve over the
search frequencies (``curve_omega``, ``curve_alpha``).
)doc")
      .def_readonly("skew", &DiskMarginReport::skew)
      .def_readonly("margin", &DiskMarginReport::margin)
      .def_readonly("omega_rad_s", &DiskMarginReport::omega_rad_s)
      .def_readonly("where", &DiskMarginReport::where)
      .def_readonly("converged", &DiskMarginReport::converged)
      .def_readonly("range", &DiskMarginReport::range)
      .def_readonly("closed_loop_stable", &DiskMarginReport::closed_loop_stable)
      .def_readonly("notes", &DiskMarginReport::notes)
      .def_property_readonly("curve_omega",
                             [](const DiskMarginReport& r) { return ToArray(r.curve_omega_rad_s); })
      .def_property_readonly("curve_alpha", [](const DiskMarginReport& r) {
        return Column(r.curve, [](const DiskMarginValues& v) { return v.alpha; });
      });
}

void BindCurveTypes(py::module_& m) {
  py::class_<BodeData>(m, "FrequencyData",
                       "Bode or Nichols data: omega (rad/s), magnitude_db, phase_deg (unwrapped).")
      .def_property_readonly("omega", [](const BodeData& b) { return ToArray(b.omega_rad_s); })
      .def_property_readonly("magnitude_db",
                             [](const BodeData& b) { return ToArray(b.magnitude_db); })
      .def_property_readonly("phase_deg", [](const BodeData& b) { return ToArray(b.phase_deg); })
      .def_readonly("range", &BodeData::range)
      .def_readonly("base_points", &BodeData::base_points)
      .def_readonly("added_points", &BodeData::added_points)
      .def_readonly("notes", &BodeData::notes);
  py::class_<NyquistData>(m, "NyquistData", "L(j omega) for omega > 0: omega, real, imag.")
      .def_property_readonly("omega", [](const NyquistData& n) { return ToArray(n.omega_rad_s); })
      .def_property_readonly("real", [](const NyquistData& n) { return ToArray(n.real); })
      .def_property_readonly("imag", [](const NyquistData& n) { return ToArray(n.imag); })
      .def_readonly("range", &NyquistData::range)
      .def_readonly("notes", &NyquistData::notes);
}

}  // namespace

void BindAnalyses(py::module_& m) {
  BindMarginTypes(m);
  BindCurveTypes(m);
  BindDiskMarginTypes(m);

  m.def(
      "stability_margins",
      [](const TF& loop, int pade_order, double omega_min, double omega_max,
         bool closed_loop_poles) {
        const MarginOptions o =
            MakeMarginOptions(pade_order, omega_min, omega_max, closed_loop_poles);
        py::gil_scoped_release unlocked;
        return StabilityMarginsOf(loop, o);
      },
      py::arg("loop"), py::arg("pade_order") = 0, py::arg("omega_min") = 0.0,
      py::arg("omega_max") = 0.0, py::arg("closed_loop_poles") = true);
  m.def(
      "margin",
      [](const TF& loop) {
        MarginReport r;
        {
          py::gil_scoped_release unlocked;
          MarginOptions o;
          o.closed_loop_poles = false;
          r = Margins(loop, o);
        }
        return py::make_tuple(r.gain_margin, r.phase_margin_deg, r.gain_margin_omega_rad_s,
                              r.phase_margin_omega_rad_s);
      },
      py::arg("loop"));
  m.def(
      "disk_margins",
      [](const TF& loop, double skew, double omega_min, double omega_max) {
        DiskMarginOptions o;
        o.skew = skew;
        o.omega_min_rad_s = omega_min;
        o.omega_max_rad_s = omega_max;
        std::string why;
        if (!o.IsValid(&why)) throw InputError({.input = "disk margin options"}, why);
        py::gil_scoped_release unlocked;
        MarginOptions mo;
        mo.omega_min_rad_s = omega_min;
        mo.omega_max_rad_s = omega_max;
        mo.closed_loop_poles = false;
        o.closed_loop_stable = Margins(loop, mo).closed_loop_stable;
        return DiskMargins(loop, o);
      },
      py::arg("loop"), py::arg("skew") = 0.0, py::arg("omega_min") = 0.0,
      py::arg("omega_max") = 0.0);
  m.def(
      "bode",
      [](const TF& loop, double omega_min, double omega_max, int points, bool adaptive) {
        const BodeOptions o = MakeBodeOptions(omega_min, omega_max, points, adaptive);
        py::gil_scoped_release unlocked;
        return Bode(loop, o);
      },
      py::arg("loop"), py::arg("omega_min") = 0.0, py::arg("omega_max") = 0.0,
      py::arg("points") = 0, py::arg("adaptive") = true);
  m.def(
      "bode_at",
      [](const TF& loop, const Values& omega) {
        const std::vector<double> w = CheckedOmega(omega);
        py::gil_scoped_release unlocked;
        return BodeAt(loop, w);
      },
      py::arg("loop"), py::arg("omega"));
  m.def(
      "nyquist",
      [](const TF& loop, double omega_min, double omega_max, int points, bool adaptive) {
        const BodeOptions o = MakeBodeOptions(omega_min, omega_max, points, adaptive);
        py::gil_scoped_release unlocked;
        return NyquistCurve(loop, o);
      },
      py::arg("loop"), py::arg("omega_min") = 0.0, py::arg("omega_max") = 0.0,
      py::arg("points") = 0, py::arg("adaptive") = true);
  m.def(
      "nyquist_at",
      [](const TF& loop, const Values& omega) {
        const std::vector<double> w = CheckedOmega(omega);
        py::gil_scoped_release unlocked;
        return NyquistAt(loop, w);
      },
      py::arg("loop"), py::arg("omega"));
  m.def(
      "nichols",
      [](const TF& loop, double omega_min, double omega_max, int points, bool adaptive) {
        const BodeOptions o = MakeBodeOptions(omega_min, omega_max, points, adaptive);
        py::gil_scoped_release unlocked;
        return NicholsCurve(loop, o);
      },
      py::arg("loop"), py::arg("omega_min") = 0.0, py::arg("omega_max") = 0.0,
      py::arg("points") = 0, py::arg("adaptive") = true);
}

}  // namespace locus::python
