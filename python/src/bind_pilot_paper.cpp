// The pilot model and the paper: Hess's structural model and its parameters, the built-in
// scenarios (locus.pilot.scenario), any MODEL as the commands resolve it (locus.load_model),
// and the reproduction of the paper (locus.paper.reproduce: the summary of `locus paper`).
#include <cmath>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "locus/core/error.hpp"
#include "locus/io/io.hpp"
#include "locus/io/paper_io.hpp"
#include "locus/paper/paper_study.hpp"
#include "locus/pilot/scenarios.hpp"
#include "locus/pilot/structural_model.hpp"
#include "locus/scenario/model_source.hpp"

namespace locus::python {
namespace {

using pilot::StructuralModel;

/// A built-in scenario built with overrides: the structural model and vehicle, and the loop as
/// every command analyses it (LoadModel).
struct BuiltScenario {
  std::string name;
  Parameters values;  ///< every parameter with a value (defaults, then the overrides)
  pilot::PilotVehicleModel model;
  ModelSource source;
};

const pilot::BuiltinScenario& RequireScenario(const std::string& name) {
  if (const pilot::BuiltinScenario* s = pilot::FindBuiltinScenario(name)) return *s;
  std::string known;
  for (const auto& s : pilot::ListBuiltinScenarios()) known += (known.empty() ? "" : ", ") + s.name;
  throw InputError({.input = "scenario", .text = name},
                   "not a built-in scenario; the built-in scenarios are " + known);
}

py::dict ModelParameters(const StructuralModel& p) {
  const Parameters values = {{"k", static_cast<double>(p.k)},
                             {"K_e", p.K_e},
                             {"K_edot", p.K_edot},
                             {"K2", p.K2},
                             {"P1", p.P1},
                             {"T1", p.T1},
                             {"T2", p.T2},
                             {"K1", p.K1},
                             {"tau0", p.tau0},
                             {"tau1", p.tau1},
                             {"zeta_n", p.zeta_n},
                             {"omega_n", p.omega_n}};
  py::dict d;
  for (const std::string& name : pilot::StructuralModelParameterNames()) {
    const double v = values.at(name);
    if (name == "k") {
      d[py::str(name)] = py::int_(p.k);
    } else {
      d[py::str(name)] = std::isnan(v) ? py::object(py::none()) : py::object(py::float_(v));
    }
  }
  return d;
}

void BindStructuralModel(py::module_& m) {
  using S = StructuralModel;
  py::class_<S>(m, "StructuralModel", R"doc(
Hess's structural model of the pilot (Fig. 1 of Hess 1983). Attributes with the paper's
symbols: k (0, 1, 2), K_e, K_edot, K1, K2, P1, T1 (s), T2 (s), tau0 (s), tau1 (s), zeta_n,
omega_n (rad/s); nan where Table 1 has "-" (not used). parameters gives them as a dict (None
for unset), in Table 1's order.
)doc")
      .def_readonly("k", &S::k)
      .def_readonly("K_e", &S::K_e)
      .def_readonly("K_edot", &S::K_edot)
      .def_readonly("K1", &S::K1)
      .def_readonly("K2", &S::K2)
      .def_readonly("P1", &S::P1)
      .def_readonly("T1", &S::T1)
      .def_readonly("T2", &S::T2)
      .def_readonly("tau0", &S::tau0)
      .def_readonly("tau1", &S::tau1)
      .def_readonly("zeta_n", &S::zeta_n)
      .def_readonly("omega_n", &S::omega_n)
      .def_readonly("display", &S::display, "Y_de")
      .def_property_readonly("parameters", &ModelParameters)
      .def("neuromuscular", &S::Neuromuscular,
           "Y_pn = omega_n^2/(s^2 + 2 zeta_n omega_n s + omega_n^2)")
      .def("spindle_feedback", &S::SpindleFeedback, "Y_f = K1 s/(s + 1/T1)")
      .def("internal_model", &S::InternalModel, "Y_m for the model's k")
      .def("proprioceptive_feedback", &S::ProprioceptiveFeedback, "Y_f Y_m")
      .def("central_delay", &S::CentralDelay, "exp(-tau0 s)")
      .def("inner_closed_loop", &S::InnerClosedLoop, "Y_pn/(1 + Y_pn Y_f Y_m)")
      .def("inner_loop_gain_function", &S::InnerLoopGainFunction,
           "G_inner = Y_pn Y_f Y_m / K2: the inner locus is 1 + K2 G_inner = 0 (Fig. 11)")
      .def(
          "inner_characteristic_polynomial",
          [](const S& s, double K2) {
            return ToArray(s.InnerCharacteristicPolynomial(K2).Descending());
          },
          py::arg("K2"), "Den(G_inner) + K2 Num(G_inner), highest power first.")
      .def("outer_loop_exact", &S::OuterLoopExact, py::arg("vehicle"),
           "L = Y_de Y_p Y_c with its exact delay (one delay only; else InputError).")
      .def("outer_loop_pade", &S::OuterLoopPade, py::arg("vehicle"), py::arg("order"),
           "L with every delay replaced by its [order/order] Pade approximant.")
      .def_property_readonly("outer_gain_name", &S::OuterGainName)
      .def_property_readonly("outer_gain", &S::OuterGain)
      .def("has_single_delay", &S::OuterLoopHasSingleDelay)
      .def("validate", &S::Validate, py::arg("input_name") = "structural model");
  m.def(
      "structural_model",
      [](const Parameters& values) {
        return pilot::StructuralModelFromParameters(values, "structural model");
      },
      py::arg("values"));
  m.def("table1_model", &pilot::HessTable1Model, py::arg("row"));
  m.def("structural_model_parameter_names", &pilot::StructuralModelParameterNames);
}

void BindScenarios(py::module_& m) {
  py::class_<pilot::ScenarioParameter>(m, "ScenarioParameter")
      .def_readonly("name", &pilot::ScenarioParameter::name)
      .def_readonly("default", &pilot::ScenarioParameter::default_value, "None for '-'")
      .def_readonly("description", &pilot::ScenarioParameter::description, "meaning and unit")
      .def("__repr__",
           [](const pilot::ScenarioParameter& p) { return "ScenarioParameter(" + p.name + ")"; });
  m.def("scenario_list", []() {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& s : pilot::ListBuiltinScenarios()) out.emplace_back(s.name, s.description);
    return out;
  });
  m.def(
      "scenario_parameters",
      [](const std::string& name) { return RequireScenario(name).parameters; }, py::arg("name"));

  py::class_<ModelSource>(m, "ModelSource",
                          "A MODEL as every command resolves it: the loop L at its nominal gain.")
      .def_readonly("loop", &ModelSource::loop, "L(s), exact delays kept")
      .def_readonly("kind", &ModelSource::kind, "'expression', 'builtin' or 'scenario-file'")
      .def_readonly("name", &ModelSource::name)
      .def_readonly("description", &ModelSource::description)
      .def_readonly("gain_name", &ModelSource::gain_name, "the root-locus gain variable")
      .def_readonly("nominal_gain", &ModelSource::nominal_gain, "its value in loop")
      .def_readonly("assumptions", &ModelSource::assumptions);
  m.def(
      "load_model",
      [](const std::string& spec, const Parameters& parameters) {
        py::gil_scoped_release unlocked;
        return LoadModel(spec, "MODEL", parameters);
      },
      py::arg("spec"), py::arg("parameters") = Parameters{});

  py::class_<BuiltScenario>(m, "Scenario", R"doc(
A built-in scenario with its parameters (locus.pilot.scenario). pilot is the StructuralModel,
vehicle the controlled element Y_c, loop the open loop L = Y_de Y_p Y_c as the commands analyse
it (exact delay; rows 1-3 with the relative delay tau1 as Pade, see assumptions), gain_name and
nominal_gain the root-locus gain (K_e for row 6), values every parameter's value.
)doc")
      .def_readonly("name", &BuiltScenario::name)
      .def_readonly("values", &BuiltScenario::values)
      .def_property_readonly("pilot", [](const BuiltScenario& s) { return s.model.pilot; })
      .def_property_readonly("vehicle", [](const BuiltScenario& s) { return s.model.vehicle; })
      .def_property_readonly("vehicle_description",
                             [](const BuiltScenario& s) { return s.model.vehicle_description; })
      .def_property_readonly("loop", [](const BuiltScenario& s) { return s.source.loop; })
      .def_property_readonly("gain_name", [](const BuiltScenario& s) { return s.source.gain_name; })
      .def_property_readonly("nominal_gain",
                             [](const BuiltScenario& s) { return s.source.nominal_gain; })
      .def_property_readonly("description",
                             [](const BuiltScenario& s) { return s.source.description; })
      .def_property_readonly("assumptions",
                             [](const BuiltScenario& s) { return s.source.assumptions; })
      .def_property_readonly(
          "gain_function",
          [](const BuiltScenario& s) { return s.source.loop.Scaled(1.0 / s.source.nominal_gain); },
          "G = loop / nominal_gain: the root locus 1 + K G = 0 in the gain.");
  m.def(
      "scenario",
      [](const std::string& name, const Parameters& overrides) {
        const pilot::BuiltinScenario& b = RequireScenario(name);
        py::gil_scoped_release unlocked;
        BuiltScenario s;
        s.name = name;
        s.values = b.Resolve(overrides, name);
        s.model = b.Build(overrides, name);
        s.source = LoadModel(name, name, overrides);
        return s;
      },
      py::arg("name"), py::arg("overrides") = Parameters{});
}

void BindPaper(py::module_& m) {
  m.def(
      "paper_summary",
      [](double fig7_gain, const std::string& summary_path) {
        pilot::PaperStudyOptions options;
        options.fig7_vehicle_gain = fig7_gain;
        std::string why;
        if (!options.IsValid(&why)) {
          throw InputError({.input = "fig7_gain", .text = py::repr(py::float_(fig7_gain))}, why);
        }
        nlohmann::ordered_json j;
        {
          py::gil_scoped_release unlocked;
          j = io::PaperSummaryToJson(pilot::RunPaperStudy(options));
          if (!summary_path.empty()) io::WriteFileAtomic(summary_path, j.dump(2) + "\n");
        }
        return JsonToPython(j);
      },
      py::arg("fig7_gain") = 1.0, py::arg("summary_path") = "");
}

}  // namespace

void BindPilotPaper(py::module_& m) {
  BindStructuralModel(m);
  BindScenarios(m);
  BindPaper(m);
}

}  // namespace locus::python
