// locus.InputError (a ValueError) and locus.NumericalError (an ArithmeticError), and the
// conversions of bindings.hpp.
#include <algorithm>
#include <optional>
#include <string>

#include "bindings.hpp"
#include "locus/core/error.hpp"

namespace locus::python {

py::array_t<double> ToArray(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::array_t<std::complex<double>> ToArray(const std::vector<std::complex<double>>& v) {
  py::array_t<std::complex<double>> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

std::vector<double> ToVector(
    const py::array_t<double, py::array::c_style | py::array::forcecast>& a,
    const std::string& what) {
  if (a.ndim() != 1) {
    throw InputError({.input = what}, "expected a one-dimensional sequence of numbers, got " +
                                          std::to_string(a.ndim()) + " dimensions");
  }
  return std::vector<double>(a.data(), a.data() + a.size());
}

namespace {
template <class Json>
py::object Convert(const Json& j) {
  if (j.is_null()) return py::none();
  if (j.is_boolean()) return py::bool_(j.template get<bool>());
  if (j.is_number_integer()) return py::int_(j.template get<long long>());
  if (j.is_number()) return py::float_(j.template get<double>());
  if (j.is_string()) return py::str(j.template get<std::string>());
  if (j.is_array()) {
    py::list l;
    for (const auto& e : j) l.append(Convert(e));
    return l;
  }
  py::dict d;
  for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = Convert(it.value());
  return d;
}
}  // namespace

py::object JsonToPython(const nlohmann::ordered_json& j) {
  return Convert(j);
}
py::object JsonToPython(const nlohmann::json& j) {
  return Convert(j);
}

namespace {
// Never destroyed: the classes must outlive every module object (static destructors run after
// the interpreter has finalised).
py::exception<InputError>* g_input_error = nullptr;
py::exception<NumericalError>* g_numerical_error = nullptr;

py::object OptionalIndex(const std::optional<std::size_t>& v) {
  return v ? py::object(py::int_(*v)) : py::object(py::none());
}
}  // namespace

void BindErrors(py::module_& m) {
  g_input_error = new py::exception<InputError>(m, "InputError", PyExc_ValueError);
  g_numerical_error = new py::exception<NumericalError>(m, "NumericalError", PyExc_ArithmeticError);
  g_input_error->doc() =
      "Bad input (a ValueError). str(e) is the message the command line prints: "
      "'<location>: <message>'. Attributes: message (without the location), input (the name "
      "of the input), position (0-based character offset or None), line, column (1-based or "
      "None), key (the parameter or key, or ''), text (the offending text, or '').";
  g_numerical_error->doc() =
      "A computation that did not reach its stated accuracy (an ArithmeticError): "
      "non-convergence, or an order that cannot be computed accurately.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      const InputLocation& w = e.where();
      py::object inst = py::handle(g_input_error->ptr())(e.what());
      inst.attr("message") = e.message();
      inst.attr("input") = w.input;
      inst.attr("position") = OptionalIndex(w.position);
      inst.attr("line") = OptionalIndex(w.line);
      inst.attr("column") = OptionalIndex(w.column);
      inst.attr("key") = w.key;
      inst.attr("text") = w.text;
      PyErr_SetObject(g_input_error->ptr(), inst.ptr());
    } catch (const NumericalError& e) {
      PyErr_SetString(g_numerical_error->ptr(), e.what());
    }
  });
}

}  // namespace locus::python
