#pragma once
// imd's records as numpy structured arrays. Each dtype has the record's own layout, so an
// array of them is the C++ buffer itself: arrays of the event dtype come in without a copy,
// and every array handed back owns the std::vector the stage filled (no copy out either).

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "events/event.hpp"
#include "events/sensor_geometry.hpp"

namespace imd::python {

namespace py = pybind11;

// t int64 µs, x, y uint16, p uint8 (16 bytes, as imd::Event; the 3 bytes after p are padding).
py::dtype event_dtype();
// The flow event's (56 bytes) and the labelled event's (64 bytes) fields, after t, x, y, p.
py::dtype flow_dtype();
py::dtype labelled_dtype();
// objects.csv's row (ObjectTrack): t, id, state (0 tentative, 1 confirmed, 2 lost), the box,
// centroid, velocity, events and confidence.
py::dtype track_dtype();

// The events of an array of the event dtype (C-contiguous), without copying. Throws
// std::invalid_argument for any other array: the Python layer converts those first.
EventSpan event_span(const py::array& events);
// Throws std::invalid_argument if t goes back, within the array or from `last_t` (the last
// time an earlier call saw), or if an event lies outside the sensor; returns the last t.
std::int64_t check_events(EventSpan events, SensorGeometry geometry, std::int64_t last_t, const char* what);

// An array that takes over `records`' buffer.
template <typename T>
py::array owning_array(std::vector<T>&& records, const py::dtype& dtype) {
  auto* owner = new std::vector<T>(std::move(records));
  py::capsule free_when_done(owner, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array(dtype, {static_cast<py::ssize_t>(owner->size())}, {static_cast<py::ssize_t>(sizeof(T))}, owner->data(),
                   free_when_done);
}

// A plain 1-D array of numbers that takes over `values`.
template <typename T>
py::array_t<T> owning_vector(std::vector<T>&& values) {
  return owning_array(std::move(values), py::dtype::of<T>());
}

}  // namespace imd::python
