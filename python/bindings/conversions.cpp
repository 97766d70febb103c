#include "conversions.hpp"

#include <stdexcept>

namespace imd::python {

SensorGeometry sensor(std::uint32_t width, std::uint32_t height) {
  const SensorGeometry g{width, height};
  if (!g.valid()) throw std::invalid_argument("sensor " + g.to_string() + ": each side must be 1 to 65536");
  return g;
}

py::dict backend_dict(const vk::CornerBackend& b) {
  py::dict d;
  d["name"] = b.name;
  d["device"] = b.device;
  d["threads"] = b.threads;
  d["reason"] = b.reason;
  d["fallback_reason"] = b.fallback_reason;
  return d;
}

py::object json_to_python(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

}  // namespace imd::python
