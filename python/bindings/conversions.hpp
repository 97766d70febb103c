#pragma once
// Small C++ → Python conversions several parts of the module share.

#include <cstdint>

#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

#include "corner_backend.hpp"
#include "events/sensor_geometry.hpp"

namespace imd::python {

namespace py = pybind11;

// A sensor size from Python; throws std::invalid_argument naming it if a side is 0 or over 65536.
SensorGeometry sensor(std::uint32_t width, std::uint32_t height);
// name, device, threads, reason, fallback_reason.
py::dict backend_dict(const vk::CornerBackend& backend);
// Through Python's json module, so a report arrives as plain dicts and lists.
py::object json_to_python(const nlohmann::json& j);

}  // namespace imd::python
