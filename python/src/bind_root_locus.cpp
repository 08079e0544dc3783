// The root locus from Python: the rational locus (continuous branches, exact special points), the
// exact-delay locus inside a window, closed-loop poles and j omega crossings. Each call runs in
// C++ with the GIL released.
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "locus/core/error.hpp"
#include "locus/core/transfer_function.hpp"
#include "locus/io/root_locus_io.hpp"
#include "locus/rootlocus/delay_root_locus.hpp"
#include "locus/rootlocus/root_locus.hpp"

namespace locus::python {
namespace {

using TF = TransferFunction;
using Values = py::array_t<double, py::array::c_style | py::array::forcecast>;

void BindLocusTypes(py::module_& m) {
  py::class_<BreakawayPoint>(m, "BreakawayPoint")
      .def_readonly("s", &BreakawayPoint::s)
      .def_readonly("gain", &BreakawayPoint::gain)
      .def_readonly("multiplicity", &BreakawayPoint::multiplicity);
  py::class_<DepartureAngle>(m, "DepartureAngle")
      .def_readonly("pole", &DepartureAngle::pole)
      .def_readonly("angle_deg", &DepartureAngle::angle_deg)
      .def_readonly("multiplicity", &DepartureAngle::multiplicity);
  py::class_<ArrivalAngle>(m, "ArrivalAngle")
      .def_readonly("zero", &ArrivalAngle::zero)
      .def_readonly("angle_deg", &ArrivalAngle::angle_deg)
      .def_readonly("multiplicity", &ArrivalAngle::multiplicity);
  py::class_<JwCrossing>(m, "JwCrossing", "A j omega axis crossing: omega_rad_s >= 0, gain K.")
      .def_readonly("omega_rad_s", &JwCrossing::omega_rad_s)
      .def_readonly("gain", &JwCrossing::gain)
      .def("__repr__", [](const JwCrossing& c) {
        return "JwCrossing(omega_rad_s=" + py::repr(py::float_(c.omega_rad_s)).cast<std::string>() +
               ", gain=" + py::repr(py::float_(c.gain)).cast<std::string>() + ")";
      });
  py::class_<ClosedLoopPolesAtGain>(m, "ClosedLoopPolesAtGain")
      .def_readonly("gain", &ClosedLoopPolesAtGain::gain)
      .def_property_readonly("poles",
                             [](const ClosedLoopPolesAtGain& c) { return ToArray(c.poles); })
      .def_readonly("converged", &ClosedLoopPolesAtGain::converged)
      .def_readonly("message", &ClosedLoopPolesAtGain::message);
  py::class_<BranchEnd>(m, "BranchEnd")
      .def_property_readonly("kind",
                             [](const BranchEnd& e) { return io::BranchEndKindName(e.kind); })
      .def_readonly("target", &BranchEnd::target)
      .def_readonly("angle_deg", &BranchEnd::angle_deg)
      .def("__str__", &BranchEnd::Describe);
  py::class_<SPlaneWindow>(
      m, "SPlaneWindow", "A rectangle of the s-plane: re_min, re_max, im_min, im_max (1/s, rad/s).")
      .def_readonly("re_min", &SPlaneWindow::re_min)
      .def_readonly("re_max", &SPlaneWindow::re_max)
      .def_readonly("im_min", &SPlaneWindow::im_min)
      .def_readonly("im_max", &SPlaneWindow::im_max)
      .def("__iter__",
           [](const SPlaneWindow& w) {
             return py::iter(py::make_tuple(w.re_min, w.re_max, w.im_min, w.im_max));
           })
      .def("__str__", &SPlaneWindow::ToString)
      .def("__repr__", [](const SPlaneWindow& w) { return "SPlaneWindow(" + w.ToString() + ")"; });
  py::class_<WindowCrossing>(m, "WindowCrossing",
                             "Where a branch of the exact-delay locus crosses the window's "
                             "boundary: s, the signed gain K, the edge and the direction.")
      .def_readonly("s", &WindowCrossing::s)
      .def_readonly("gain", &WindowCrossing::gain)
      .def_property_readonly("edge", [](const WindowCrossing& c) { return WindowEdgeName(c.edge); })
      .def_readonly("entering", &WindowCrossing::entering)
      .def("__repr__", [](const WindowCrossing& c) {
        return std::string("WindowCrossing(s=") + py::repr(py::cast(c.s)).cast<std::string>() +
               ", gain=" + py::repr(py::float_(c.gain)).cast<std::string>() + ", edge='" +
               WindowEdgeName(c.edge) + "', entering=" + (c.entering ? "True" : "False") + ")";
      });
  using D = RootLocusDiagnostics;
  py::class_<D>(m, "RootLocusDiagnostics")
      .def_readonly("traced", &D::traced)
      .def_readonly("why_not_traced", &D::why_not_traced)
      .def_readonly("gain_min", &D::gain_min)
      .def_readonly("gain_max", &D::gain_max)
      .def_readonly("gain_max_automatic", &D::gain_max_automatic)
      .def_readonly("points", &D::points)
      .def_readonly("checkpoints", &D::checkpoints)
      .def_readonly("certified", &D::certified)
      .def_readonly("resolves", &D::resolves)
      .def_readonly("jumps_detected", &D::jumps_detected)
      .def_readonly("discontinuities", &D::discontinuities)
      .def_readonly("complete", &D::complete)
      .def_readonly("why_incomplete", &D::why_incomplete)
      .def_readonly("max_match_distance", &D::max_match_distance)
      .def_readonly("max_residual", &D::max_residual)
      .def_readonly("rounding_limited", &D::rounding_limited)
      .def_property_readonly("cancelled", [](const D& d) { return ToArray(d.cancelled); })
      .def_readonly("notes", &D::notes);
  using R = RootLocusResult;
  const auto points_s = [](const std::vector<std::vector<LocusPoint>>& bs) {
    py::list out;
    for (const auto& b : bs) {
      std::vector<Complex> s;
      s.reserve(b.size());
      for (const auto& p : b) s.push_back(p.s);
      out.append(ToArray(s));
    }
    return out;
  };
  const auto points_k = [](const std::vector<std::vector<LocusPoint>>& bs) {
    py::list out;
    for (const auto& b : bs) out.append(Column(b, [](const LocusPoint& p) { return p.gain; }));
    return out;
  };
  py::class_<R>(m, "RootLocus", py::dynamic_attr(), R"doc(
The root locus of 1 + K G(s) = 0 (locus.root_locus): continuous branches and exact special points.
branches[i] (complex128, s in 1/s + j rad/s) and branch_gains[i] (float64, the signed K of each
point) have equal lengths; each branch starts at an open-loop pole (K = 0).
)doc")
      .def_property_readonly("poles", [](const R& r) { return ToArray(r.poles); })
      .def_property_readonly("zeros", [](const R& r) { return ToArray(r.zeros); })
      .def_readonly("delay", &R::delay_s)
      .def_readonly("negative", &R::negative)
      .def_property_readonly("asymptote_centroid", [](const R& r) { return r.asymptotes.centroid; })
      .def_property_readonly("asymptote_angles_deg",
                             [](const R& r) { return ToArray(r.asymptotes.angles_deg); })
      .def_readonly("breakaway", &R::breakaway)
      .def_readonly("departure", &R::departure)
      .def_readonly("arrival", &R::arrival)
      .def_readonly("jw_crossings", &R::jw_crossings)
      .def_property_readonly("branches", [points_s](const R& r) { return points_s(r.branches); })
      .def_property_readonly("branch_gains",
                             [points_k](const R& r) { return points_k(r.branches); })
      .def_readonly("branch_ends", &R::branch_ends)
      .def_property_readonly("gain_marks",
                             [points_s](const R& r) { return points_s(r.gain_marks); })
      .def_property_readonly("gain_mark_gains",
                             [points_k](const R& r) { return points_k(r.gain_marks); })
      .def_readonly("at_gain", &R::at_gain)
      .def_readonly("diagnostics", &R::diagnostics);
}

}  // namespace

void BindRootLocus(py::module_& m) {
  BindLocusTypes(m);

  m.def(
      "root_locus",
      [](const TF& g, double gain_min, double gain_max, bool negative,
         std::optional<double> at_gain, bool keep_all_points) {
        RootLocusOptions o;
        o.gain_min = gain_min;
        o.gain_max = gain_max;
        o.negative = negative;
        o.at_gain = at_gain;
        o.keep_all_points = keep_all_points;
        py::gil_scoped_release unlocked;
        return RootLocus(g, o);
      },
      py::arg("g"), py::arg("gain_min") = 0.0, py::arg("gain_max") = 0.0,
      py::arg("negative") = false, py::arg("at_gain") = std::nullopt,
      py::arg("keep_all_points") = false);
  m.def(
      "delay_root_locus",
      [](const TF& g, std::optional<std::vector<double>> window, double gain_min, double gain_max,
         bool negative, std::optional<double> at_gain) {
        DelayRootLocusOptions o;
        if (window) {
          if (window->size() != 4) {
            throw InputError({.input = "window"}, "give (re_min, re_max, im_min, im_max)");
          }
          o.window = SPlaneWindow{(*window)[0], (*window)[1], (*window)[2], (*window)[3]};
        }
        o.gain_min = gain_min;
        o.gain_max = gain_max;
        o.negative = negative;
        o.at_gain = at_gain;
        DelayRootLocusResult r;
        {
          py::gil_scoped_release unlocked;
          r = DelayRootLocus(g, o);
        }
        py::object out = py::cast(std::move(r.locus));
        out.attr("window") = py::cast(r.window);
        out.attr("window_automatic") = py::bool_(r.window_automatic);
        out.attr("crossings") = py::cast(r.crossings);
        out.attr("entries") = py::cast(r.entries);
        out.attr("exits") = py::cast(r.exits);
        return out;
      },
      py::arg("g"), py::arg("window") = std::nullopt, py::arg("gain_min") = 0.0,
      py::arg("gain_max") = 0.0, py::arg("negative") = false, py::arg("at_gain") = std::nullopt);
  m.def(
      "closed_loop_poles_in_window",
      [](const TF& g, double gain, const std::vector<double>& window) {
        if (window.size() != 4) {
          throw InputError({.input = "window"}, "give (re_min, re_max, im_min, im_max)");
        }
        const SPlaneWindow w{window[0], window[1], window[2], window[3]};
        py::gil_scoped_release unlocked;
        return ClosedLoopPolesInWindow(g, gain, w);
      },
      py::arg("g"), py::arg("gain"), py::arg("window"));
  m.def(
      "closed_loop_poles",
      [](const TF& g, const Values& gains) {
        const std::vector<double> k = ToVector(gains, "K");
        std::vector<std::vector<Complex>> rows;
        {
          py::gil_scoped_release unlocked;
          for (double x : k) rows.push_back(ClosedLoopPoles(g, x).poles);
        }
        const std::size_t n = rows.empty() ? 0 : rows.front().size();
        py::array_t<std::complex<double>> out(
            {static_cast<py::ssize_t>(rows.size()), static_cast<py::ssize_t>(n)});
        auto o = out.mutable_unchecked<2>();
        for (std::size_t i = 0; i < rows.size(); ++i) {
          for (std::size_t j = 0; j < n; ++j) {
            o(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(j)) = rows[i][j];
          }
        }
        return out;
      },
      py::arg("g"), py::arg("gains"));
  m.def(
      "jw_crossings",
      [](const TF& g, double gain_max, bool negative) {
        RootLocusOptions o;
        o.gain_max = gain_max;
        o.negative = negative;
        py::gil_scoped_release unlocked;
        return JwCrossings(g, o);
      },
      py::arg("g"), py::arg("gain_max") = 0.0, py::arg("negative") = false);
}

}  // namespace locus::python
