// Shared declarations of the binding files: one Bind* function per topic, and the conversions
// between the library's vectors and NumPy arrays.
#pragma once

#include <pybind11/complex.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <complex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace locus::python {

namespace py = pybind11;

/// A float64 vector as a new 1-D NumPy array (a copy).
py::array_t<double> ToArray(const std::vector<double>& v);
/// A complex vector as a new 1-D complex128 array.
py::array_t<std::complex<double>> ToArray(const std::vector<std::complex<double>>& v);
/// A 1-D array-like of numbers as a vector; TypeError (via pybind11) when it is not numeric,
/// InputError naming `what` when it is not one-dimensional.
std::vector<double> ToVector(
    const py::array_t<double, py::array::c_style | py::array::forcecast>& a,
    const std::string& what);
/// One field of each item as a new float64 array.
template <class T, class F>
inline py::array_t<double> Column(const std::vector<T>& items, F field) {
  std::vector<double> v;
  v.reserve(items.size());
  for (const auto& x : items) v.push_back(field(x));
  return ToArray(v);
}
/// JSON (null -> None, numbers, strings, arrays -> lists, objects -> dicts in key order).
py::object JsonToPython(const nlohmann::ordered_json& j);
py::object JsonToPython(const nlohmann::json& j);

void BindErrors(py::module_& m);      // bind_errors.cpp
void BindModels(py::module_& m);      // bind_models.cpp
void BindAnalyses(py::module_& m);    // bind_analyses.cpp
void BindRootLocus(py::module_& m);   // bind_root_locus.cpp
void BindPilotPaper(py::module_& m);  // bind_pilot_paper.cpp
void BindStudies(py::module_& m);     // bind_studies.cpp

}  // namespace locus::python
