// imd._imd: the C++ side of the Python package (python/imd); the package documents the API.

#include "bindings.hpp"
#include "arrays.hpp"
#include "io/format_error.hpp"
#include "version.hpp"

PYBIND11_MODULE(_imd, m) {
  namespace py = pybind11;
  m.doc() = "imd's C++ stages; use the imd package, which documents and checks what it passes here.";
  // Corrupt or unreadable files are OSError wherever they surface.
  py::register_exception<imd::FormatError>(m, "FormatError", PyExc_OSError);
  m.attr("EVENT_DTYPE") = imd::python::event_dtype();
  m.attr("FLOW_DTYPE") = imd::python::flow_dtype();
  m.attr("LABELLED_DTYPE") = imd::python::labelled_dtype();
  m.attr("TRACK_DTYPE") = imd::python::track_dtype();
  m.attr("__version__") = imd::kImdVersion;
  m.def("_event_address", [](const py::array& events) { return reinterpret_cast<std::uintptr_t>(imd::python::event_span(events).data()); },
        "The address the stages read an event array at (the array's own memory: no copy).");
  imd::python::bind_io(m);
  imd::python::bind_stages(m);
  imd::python::bind_model(m);
  imd::python::bind_pipeline(m);
  imd::python::bind_tools(m);
}
