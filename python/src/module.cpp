// The extension module locus._locus: one Bind* function per topic (bindings.hpp).
#include "bindings.hpp"

PYBIND11_MODULE(_locus, m) {
  m.doc() =
      "The compiled core of the Python package locus (use the package: import locus). Every "
      "analysis runs in C++ with the GIL released.";
  locus::python::BindErrors(m);
  locus::python::BindModels(m);
  locus::python::BindAnalyses(m);
  locus::python::BindRootLocus(m);
  locus::python::BindPilotPaper(m);
  locus::python::BindStudies(m);
}
