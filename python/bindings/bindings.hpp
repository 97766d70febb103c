#pragma once
// The module's parts, one per group of the API, each adding its functions and classes.

#include <pybind11/pybind11.h>

namespace imd::python {

void bind_io(pybind11::module_& m);
void bind_stages(pybind11::module_& m);
void bind_model(pybind11::module_& m);
void bind_pipeline(pybind11::module_& m);
void bind_tools(pybind11::module_& m);

}  // namespace imd::python
