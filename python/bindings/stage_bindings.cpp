// The corner and tracking stages on their own, state kept across calls exactly as in C++.

#include <mutex>

#include "arrays.hpp"
#include "bindings.hpp"
#include "conversions.hpp"
#include "corner_backend.hpp"
#include "keywords.hpp"
#include "tracking/corner_tracker.hpp"

namespace imd::python {

namespace {

class PyCornerDetector {
 public:
  PyCornerDetector(std::uint32_t width, std::uint32_t height, const std::string& backend, std::optional<unsigned> threads,
                   const std::string& preset, const py::kwargs& kwargs)
      : geometry_(sensor(width, height)) {
    Keywords k(kwargs);
    parameters_ = harris_from(k, is_paper_preset(preset));
    k.finish("CornerDetector");
    backend_ = vk::open_corner_backend(vk::parse_corner_backend(backend), geometry_, parameters_, 65536, threads.value_or(all_cores()));
  }
  py::tuple process(const py::array& events) {
    const EventSpan span = event_span(events);
    std::vector<std::int64_t> scores(span.size());
    std::vector<std::uint8_t> corner(span.size());
    {
      py::gil_scoped_release release;
      const std::lock_guard lock(mutex_);
      last_t_ = check_events(span, geometry_, last_t_, "CornerDetector.process");
      corner_events_.clear();
      backend_.detector->process(span, corner_events_);
      for (std::size_t i = 0; i < span.size(); ++i) {
        scores[i] = corner_events_[i].score;
        corner[i] = corner_events_[i].corner;
      }
    }
    py::array mask = owning_vector(std::move(corner)).attr("view")("bool");
    return py::make_tuple(owning_vector(std::move(scores)), mask);
  }
  py::dict backend() const { return backend_dict(backend_); }

 private:
  SensorGeometry geometry_;
  HarrisParameters parameters_;
  vk::CornerBackend backend_;
  std::mutex mutex_;
  std::int64_t last_t_ = INT64_MIN;
  std::vector<CornerEvent> corner_events_;
};

class PyTracker {
 public:
  PyTracker(std::uint32_t width, std::uint32_t height, const std::string& preset, const py::kwargs& kwargs)
      : geometry_(sensor(width, height)), tracker_(geometry_, [&] {
          Keywords k(kwargs);
          const TrackerParameters p = tracker_from(k, is_paper_preset(preset));
          k.finish("Tracker");
          return p;
        }()) {}
  py::array process(const py::array& events, const py::array_t<bool, py::array::c_style | py::array::forcecast>& corner) {
    const EventSpan span = event_span(events);
    if (corner.ndim() != 1 || static_cast<std::size_t>(corner.size()) != span.size())
      throw std::invalid_argument("corner: one flag per event expected (" + std::to_string(span.size()) + "), got shape of " +
                                  std::to_string(corner.size()));
    const bool* flags = corner.data();
    std::vector<FlowEvent> flow;
    {
      py::gil_scoped_release release;
      const std::lock_guard lock(mutex_);
      last_t_ = check_events(span, geometry_, last_t_, "Tracker.process");
      corner_events_.resize(span.size());
      for (std::size_t i = 0; i < span.size(); ++i) corner_events_[i] = CornerEvent{span[i], 0, flags[i]};
      tracker_.process(corner_events_, flow);
    }
    return owning_array(std::move(flow), flow_dtype());
  }
  std::size_t active_clusters() const { return tracker_.active_count(); }

 private:
  SensorGeometry geometry_;
  CornerTracker tracker_;
  std::mutex mutex_;
  std::int64_t last_t_ = INT64_MIN;
  std::vector<CornerEvent> corner_events_;
};

}  // namespace

void bind_stages(py::module_& m) {
  py::class_<PyCornerDetector>(m, "_CornerDetector")
      .def(py::init<std::uint32_t, std::uint32_t, const std::string&, std::optional<unsigned>, const std::string&, const py::kwargs&>(),
           py::arg("width"), py::arg("height"), py::arg("backend") = "auto", py::arg("threads") = py::none(), py::arg("preset") = "imd")
      .def("process", &PyCornerDetector::process, py::arg("events"))
      .def_property_readonly("backend", &PyCornerDetector::backend);
  py::class_<PyTracker>(m, "_Tracker")
      .def(py::init<std::uint32_t, std::uint32_t, const std::string&, const py::kwargs&>(), py::arg("width"), py::arg("height"),
           py::arg("preset") = "imd")
      .def("process", &PyTracker::process, py::arg("events"), py::arg("corner"))
      .def_property_readonly("active_clusters", &PyTracker::active_clusters);
}

}  // namespace imd::python
