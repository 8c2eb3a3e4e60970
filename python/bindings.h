#pragma once
// One function per group of bindings, each in its own file; module.cc calls them all.

#include <pybind11/pybind11.h>

namespace hydroservo::python {

void BindScenario(pybind11::module_& m);
void BindSimulate(pybind11::module_& m);
void BindLinear(pybind11::module_& m);
void BindIdentify(pybind11::module_& m);
void BindSweep(pybind11::module_& m);

}  // namespace hydroservo::python
