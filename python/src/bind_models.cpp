// Models: locus.TransferFunction (coefficients highest power first, as NumPy and python-control
// write them), the expression parser, interconnections, Pade approximants, poles and zeros.
#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "locus/core/error.hpp"
#include "locus/core/polynomial.hpp"
#include "locus/core/transfer_function.hpp"
#include "locus/delay/pade.hpp"
#include "locus/model/expression.hpp"

namespace locus::python {
namespace {

using TF = TransferFunction;
using Coefficients = py::array_t<double, py::array::c_style | py::array::forcecast>;
using ComplexArray = py::array_t<std::complex<double>, py::array::c_style | py::array::forcecast>;

Polynomial Descending(const Coefficients& c, const std::string& what) {
  const std::vector<double> v = ToVector(c, what);
  return Polynomial::FromDescending(v);
}

/// G at every element of s (any shape); a complex scalar for a 0-d s.
py::object EvaluateAt(const TF& g, const ComplexArray& s, bool jomega) {
  std::vector<py::ssize_t> shape(s.shape(), s.shape() + s.ndim());
  py::array_t<std::complex<double>> out(shape);
  const std::complex<double>* in = s.data();
  std::complex<double>* o = out.mutable_data();
  const py::ssize_t n = s.size();
  {
    py::gil_scoped_release unlocked;
    for (py::ssize_t i = 0; i < n; ++i) {
      o[i] = jomega ? g.FrequencyResponse(in[i].real()) : g.Evaluate(in[i]);
    }
  }
  if (s.ndim() == 0) return py::cast(o[0]);
  return out;
}

std::string Repr(const TF& g) {
  const auto list = [](const std::vector<double>& c) {
    std::string out = "[";
    for (std::size_t i = 0; i < c.size(); ++i) {
      out += (i ? ", " : "") + py::repr(py::float_(c[i])).cast<std::string>();
    }
    return out + "]";
  };
  std::string out =
      "TransferFunction(" + list(g.Num().Descending()) + ", " + list(g.Den().Descending());
  if (g.HasDelay()) out += ", delay=" + py::repr(py::float_(g.Delay())).cast<std::string>();
  return out + ")";
}

}  // namespace

void BindModels(py::module_& m) {
  py::class_<TF> tf(m, "TransferFunction", R"doc(
A SISO transfer function with an exact input delay, G(s) = N(s)/D(s) exp(-T s).

Parameters
----------
num, den : array_like of float
    Coefficients of N and D, highest power of s first (as numpy.polyval and python-control
    write them): [1, 2] is s + 2.
delay : float, optional
    T >= 0, in seconds (default 0).

Notes
-----
Improper functions (deg N > deg D) are allowed (they occur inside proper loops). Products
(``*``) add delays; sums (``+``) need equal delays; see locus.series, locus.parallel,
locus.feedback. Raises locus.InputError for a zero denominator or a negative or non-finite
delay.
)doc");
  tf.def(py::init([](const Coefficients& num, const Coefficients& den, double delay) {
           return TF(Descending(num, "num"), Descending(den, "den"), delay);
         }),
         py::arg("num"), py::arg("den"), py::arg("delay") = 0.0)
      .def_property_readonly(
          "num", [](const TF& g) { return ToArray(g.Num().Descending()); },
          "Numerator coefficients, highest power first (float64 array).")
      .def_property_readonly(
          "den", [](const TF& g) { return ToArray(g.Den().Descending()); },
          "Denominator coefficients, highest power first (float64 array).")
      .def_property_readonly("delay", &TF::Delay, "The input delay T, s.")
      .def_property_readonly("dc_gain", &TF::DcGain, "N(0)/D(0) (inf for a pole at 0).")
      .def_property_readonly("zpk_gain", &TF::ZpkGain, "lead(N)/lead(D).")
      .def_property_readonly("relative_degree", &TF::RelativeDegree,
                             "deg D - deg N (negative for an improper function).")
      .def("is_proper", &TF::IsProper)
      .def("is_strictly_proper", &TF::IsStrictlyProper)
      .def(
          "poles",
          [](const TF& g) {
            std::vector<Complex> p;
            {
              py::gil_scoped_release unlocked;
              p = g.Poles();
            }
            return ToArray(p);
          },
          "Roots of D (complex128 array, rad/s), repeated by multiplicity.")
      .def(
          "zeros",
          [](const TF& g) {
            std::vector<Complex> z;
            {
              py::gil_scoped_release unlocked;
              z = g.Zeros();
            }
            return ToArray(z);
          },
          "Roots of N (complex128 array, rad/s), repeated by multiplicity.")
      .def(
          "__call__", [](const TF& g, const ComplexArray& s) { return EvaluateAt(g, s, false); },
          py::arg("s"), "G(s) with the exact delay, for a complex scalar or array s.")
      .def(
          "frequency_response",
          [](const TF& g, const ComplexArray& omega) { return EvaluateAt(g, omega, true); },
          py::arg("omega"), "G(j omega), omega in rad/s (scalar or array).")
      .def("with_delay", &TF::WithDelay, py::arg("delay"), "The same N/D with delay T (s).")
      .def("scaled", &TF::Scaled, py::arg("k"), "k G.")
      .def("__str__", &TF::ToString)
      .def("__repr__", &Repr)
      .def("__mul__", [](const TF& a, const TF& b) { return Series(a, b); })
      .def("__mul__", [](const TF& a, double k) { return a.Scaled(k); })
      .def("__rmul__", [](const TF& a, double k) { return a.Scaled(k); })
      .def("__truediv__", [](const TF& a, double k) { return a.Scaled(1.0 / k); })
      .def("__truediv__", [](const TF& a, const TF& b) { return Series(a, Inverse(b)); })
      .def("__rtruediv__", [](const TF& a, double k) { return Inverse(a).Scaled(k); })
      .def("__add__", [](const TF& a, const TF& b) { return Parallel(a, b); })
      .def("__add__", [](const TF& a, double k) { return Parallel(a, TF::Gain(k)); })
      .def("__radd__", [](const TF& a, double k) { return Parallel(a, TF::Gain(k)); })
      .def("__sub__", [](const TF& a, const TF& b) { return Parallel(a, b.Scaled(-1.0)); })
      .def("__sub__", [](const TF& a, double k) { return Parallel(a, TF::Gain(-k)); })
      .def("__rsub__", [](const TF& a, double k) { return Parallel(a.Scaled(-1.0), TF::Gain(k)); })
      .def("__neg__", [](const TF& a) { return a.Scaled(-1.0); });

  m.def(
      "parse",
      [](const std::string& text, const Parameters& parameters, const std::string& input_name) {
        return ParseTransferFunction(text, parameters, input_name);
      },
      py::arg("text"), py::arg("parameters") = Parameters{}, py::arg("input_name") = "expression");
  m.def("series", &Series, py::arg("a"), py::arg("b"));
  m.def("parallel", &Parallel, py::arg("a"), py::arg("b"));
  m.def("feedback", &Feedback, py::arg("g"), py::arg("h") = TF::Gain(1.0), py::arg("sign") = -1);
  m.def(
      "minreal",
      [](const TF& g, double tolerance) {
        std::vector<Complex> cancelled;
        TF r;
        {
          py::gil_scoped_release unlocked;
          r = g.Minimal(tolerance, &cancelled);
        }
        return std::make_pair(r, ToArray(cancelled));
      },
      py::arg("g"), py::arg("tolerance") = 0.0);
  m.def(
      "substitute_pade",
      [](const TF& g, int order) {
        py::gil_scoped_release unlocked;
        return SubstitutePade(g, order);
      },
      py::arg("g"), py::arg("order"));

  py::class_<PadeApproximant>(m, "PadeApproximant",
                              "The [M/N] Pade approximant of exp(-T s) (locus.pade_approximant).")
      .def_readonly("delay", &PadeApproximant::delay_s, "T, s.")
      .def_readonly("num_order", &PadeApproximant::num_order)
      .def_readonly("den_order", &PadeApproximant::den_order)
      .def_property_readonly(
          "num", [](const PadeApproximant& p) { return ToArray(p.num.Descending()); },
          "Numerator in s, highest power first; the denominator's constant term is 1.")
      .def_property_readonly("den",
                             [](const PadeApproximant& p) { return ToArray(p.den.Descending()); })
      .def_property_readonly("zeros", [](const PadeApproximant& p) { return ToArray(p.zeros); })
      .def_property_readonly("poles", [](const PadeApproximant& p) { return ToArray(p.poles); })
      .def_readonly("band_rad_s", &PadeApproximant::band_rad_s,
                    "Largest omega (rad/s) with phase error <= phase_error_deg.")
      .def_readonly("phase_error_deg", &PadeApproximant::phase_error_deg)
      .def("as_tf", &PadeApproximant::AsTransferFunction);
  m.def(
      "pade_approximant",
      [](double delay, int num_order, int den_order) {
        py::gil_scoped_release unlocked;
        return Pade(delay, num_order, den_order);
      },
      py::arg("delay"), py::arg("num_order"), py::arg("den_order"));
}

}  // namespace locus::python
