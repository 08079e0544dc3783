// Studies: sweeps over a grid of parameter values (every point the single-point analysis of the
// commands; threads as `locus sweep --jobs`) and inverse questions (Brent, `locus solve`). The
// Python package turns a sweep into a NumPy structured array (locus.sweep).
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "locus/core/error.hpp"
#include "locus/study/study.hpp"

namespace locus::python {
namespace {

using Axes = std::vector<std::pair<std::string, std::vector<double>>>;

study::Grid MakeValueGrid(const Axes& axes) {
  std::vector<study::ParameterAxis> specs;
  for (const auto& [name, values] : axes) {
    if (values.empty()) {
      throw InputError({.input = "sweep", .key = name}, "the axis '" + name + "' has no values");
    }
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (!std::isfinite(values[i])) {
        throw InputError(
            {.input = "sweep", .position = i, .key = name},
            "the value " + std::to_string(i) + " of the axis '" + name + "' is not finite");
      }
    }
    study::ParameterAxis a;
    a.name = name;
    a.start = values.front();
    a.stop = values.back();
    a.count = static_cast<int>(std::min<std::size_t>(values.size(), 1u << 30));
    a.spec = name + "=<" + std::to_string(values.size()) + " values>";
    specs.push_back(std::move(a));
  }
  study::Grid grid = study::MakeGrid(std::move(specs));  // names distinct, size bounded
  for (std::size_t a = 0; a < axes.size(); ++a) grid.values[a] = axes[a].second;
  return grid;
}

std::vector<std::string> Measures(const std::vector<std::string>& requested, bool pilot) {
  if (requested.empty()) return study::DefaultMeasures(pilot);
  std::string list;
  for (const auto& r : requested) list += (list.empty() ? "" : ",") + r;
  return study::ParseMeasureList(list, pilot, "measures");
}

}  // namespace

void BindStudies(py::module_& m) {
  m.def(
      "sweep",
      [](const std::string& model, const Axes& axes, const std::vector<std::string>& measures,
         int jobs, int pade_order, const Parameters& fixed) {
        study::SweepResult r;
        {
          py::gil_scoped_release unlocked;
          const study::StudyTarget target = study::StudyTarget::Load(model, "model");
          const study::Grid grid = MakeValueGrid(axes);
          study::SweepOptions options;
          options.jobs = jobs;
          options.measure.pade_order = pade_order;
          options.fixed = fixed;
          r = study::RunSweep(target, grid, Measures(measures, target.IsPilot()), options);
        }
        const auto rows = static_cast<py::ssize_t>(r.rows.size());
        const auto np = static_cast<py::ssize_t>(r.parameter_columns.size());
        const auto nm = static_cast<py::ssize_t>(r.measure_columns.size());
        py::array_t<double> parameters({rows, np});
        py::array_t<double> values({rows, nm});
        py::array_t<long long> points(rows);
        auto p = parameters.mutable_unchecked<2>();
        auto v = values.mutable_unchecked<2>();
        auto pt = points.mutable_unchecked<1>();
        py::list errors;
        for (py::ssize_t i = 0; i < rows; ++i) {
          const study::PointResult& row = r.rows[static_cast<std::size_t>(i)];
          pt(i) = static_cast<long long>(row.point);
          for (py::ssize_t j = 0; j < np; ++j)
            p(i, j) = row.parameters[static_cast<std::size_t>(j)];
          for (py::ssize_t j = 0; j < nm; ++j) v(i, j) = row.values[static_cast<std::size_t>(j)];
          errors.append(row.error);
        }
        std::vector<bool> boolean;
        for (const auto& c : r.measure_columns) boolean.push_back(study::IsBooleanColumn(c));
        py::dict out;
        out["parameter_columns"] = r.parameter_columns;
        out["measure_columns"] = r.measure_columns;
        out["boolean_columns"] = boolean;
        out["measures"] = r.measures;
        out["delay_model"] = r.delay_model;
        out["point"] = points;
        out["parameters"] = parameters;
        out["values"] = values;
        out["errors"] = errors;
        return out;
      },
      py::arg("model"), py::arg("axes"), py::arg("measures") = std::vector<std::string>{},
      py::arg("jobs") = 0, py::arg("pade_order") = 0, py::arg("fixed") = Parameters{});

  m.def("measure_list", []() {
    std::vector<std::pair<std::string, std::vector<std::string>>> out;
    for (const auto& info : study::ListMeasures()) out.emplace_back(info.name, info.columns);
    return out;
  });

  using S = study::SolveResult;
  py::class_<S>(m, "SolveResult", "The answer of locus.solve: value with measure(value) = target.")
      .def_readonly("parameter", &S::parameter)
      .def_readonly("measure", &S::measure, "the measure column")
      .def_readonly("target", &S::target)
      .def_readonly("value", &S::value, "the parameter value found")
      .def_readonly("measure_value", &S::measure_value, "the measure there")
      .def_readonly("residual", &S::residual, "measure_value - target")
      .def_property_readonly("bracket",
                             [](const S& s) { return std::make_pair(s.bracket_lo, s.bracket_hi); })
      .def_property_readonly(
          "bracket_residuals",
          [](const S& s) { return std::make_pair(s.residual_lo, s.residual_hi); })
      .def_readonly("bracket_automatic", &S::bracket_automatic)
      .def_readonly("tolerance", &S::tolerance, "absolute, in the parameter's unit")
      .def_readonly("residual_tolerance", &S::residual_tolerance, "absolute, the measure's unit")
      .def_readonly("evaluations", &S::evaluations)
      .def_readonly("iterations", &S::iterations)
      .def_readonly("assumptions", &S::assumptions)
      .def("__repr__", [](const S& s) {
        return "SolveResult(" + s.parameter + "=" +
               py::repr(py::float_(s.value)).cast<std::string>() + ", " + s.measure + "=" +
               py::repr(py::float_(s.measure_value)).cast<std::string>() + ")";
      });
  m.def(
      "solve",
      [](const std::string& model, const std::string& parameter, const std::string& measure,
         double target, std::optional<std::pair<double, double>> bracket, const Parameters& fixed,
         int pade_order, double relative_tolerance, int max_evaluations) {
        py::gil_scoped_release unlocked;
        if (fixed.contains(parameter)) {
          throw InputError({.input = "fixed", .key = parameter},
                           "'" + parameter + "' is the unknown and cannot also be fixed");
        }
        study::SolveOptions options;
        options.measure.pade_order = pade_order;
        options.relative_tolerance = relative_tolerance;
        options.max_evaluations = max_evaluations;
        const study::StudyTarget t = study::StudyTarget::Load(model, "model");
        return study::Solve(t, parameter, measure, target, bracket, fixed, options);
      },
      py::arg("model"), py::arg("parameter"), py::arg("measure"), py::arg("target"),
      py::arg("bracket") = std::nullopt, py::arg("fixed") = Parameters{}, py::arg("pade_order") = 0,
      py::arg("relative_tolerance") = 0.0, py::arg("max_evaluations") = 0);
}

}  // namespace locus::python
