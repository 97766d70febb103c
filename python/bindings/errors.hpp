#pragma once
// C++ errors as the Python exceptions a user expects, with the C++ message (file, byte or line,
// what was expected): a call that reads or writes files raises OSError for what goes wrong
// there; impossible parameters and bad arrays raise ValueError everywhere.

#include <stdexcept>
#include <utility>

#include <pybind11/pybind11.h>

namespace imd::python {

namespace py = pybind11;

// Runs f; a std::runtime_error (a FormatError, a missing or corrupt file) becomes OSError.
template <typename F>
auto with_files(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const py::error_already_set&) {
    throw;
  } catch (const py::builtin_exception&) {
    throw;
  } catch (const std::runtime_error& e) {
    PyErr_SetString(PyExc_OSError, e.what());
    throw py::error_already_set();
  }
}

}  // namespace imd::python
