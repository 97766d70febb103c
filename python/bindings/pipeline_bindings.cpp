// The whole method as one streaming object, as a robot runs it: velocities pushed as they
// arrive, event packets processed into labelled flow events.

#include <cmath>
#include <mutex>

#include <pybind11/stl.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "conversions.hpp"
#include "corner_backend.hpp"
#include "keywords.hpp"
#include "model.hpp"
#include "pipeline/independent_motion_pipeline.hpp"

namespace imd::python {

namespace {

class PyPipeline {
 public:
  PyPipeline(std::shared_ptr<Model> model, std::uint32_t width, std::uint32_t height, const std::string& backend,
             std::optional<unsigned> threads, std::optional<bool> overlap, bool deferred, const std::string& preset, bool objects,
             const py::kwargs& kwargs)
      : geometry_(sensor(width, height)) {
    const bool paper = is_paper_preset(preset);
    Keywords k(kwargs);
    const HarrisParameters harris = harris_from(k, paper);
    const TrackerParameters tracker = tracker_from(k, paper);
    const ClassifierOptions classifier = classifier_from(k, paper);
    k.finish("Pipeline");
    backend_ = vk::open_corner_backend(vk::parse_corner_backend(backend), geometry_, harris, 65536, threads.value_or(all_cores()));
    pipeline_ = std::make_unique<IndependentMotionPipeline>(std::move(backend_.detector), geometry_, tracker,
                                                            std::make_unique<SharedPredictor>(std::shared_ptr<const Model>(std::move(model))), classifier);
    pipeline_->set_overlap(overlap.value_or(true));  // as `imd run`
    pipeline_->set_deferred(deferred);
    if (objects) pipeline_->set_objects(ObjectParameters{}.scaled_to(geometry_));  // as `imd run` on this sensor
    objects_ = objects;
  }

  void push_velocity(std::int64_t t, const std::vector<double>& v) {
    check_width(v.size(), "push_velocity");
    check_finite(v.data(), v.size(), "push_velocity", 0);
    const std::lock_guard lock(mutex_);
    check_time(t, last_velocity_t_, "push_velocity", 0);
    pipeline_->push_velocity({t, v});
    last_velocity_t_ = t;
  }

  void push_velocities(const py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>& t,
                       const py::array_t<double, py::array::c_style | py::array::forcecast>& v) {
    if (t.ndim() != 1 || v.ndim() != 2 || v.shape(0) != t.shape(0))
      throw std::invalid_argument("push_velocities: t of shape (N,) and v of shape (N, dims) expected");
    check_width(static_cast<std::size_t>(v.shape(1)), "push_velocities");
    const auto tv = t.unchecked<1>();
    const auto vv = v.unchecked<2>();
    const std::lock_guard lock(mutex_);
    // All checked before any is pushed, so that a refused call leaves the pipeline as it was.
    std::int64_t last = last_velocity_t_;
    for (py::ssize_t i = 0; i < t.shape(0); ++i) {
      check_finite(vv.data(i, 0), static_cast<std::size_t>(v.shape(1)), "push_velocities", i);
      check_time(tv(i), last, "push_velocities", i);
      last = tv(i);
    }
    last_velocity_t_ = last;
    for (py::ssize_t i = 0; i < t.shape(0); ++i) {
      VelocitySample s{tv(i), std::vector<double>(static_cast<std::size_t>(v.shape(1)))};
      for (py::ssize_t j = 0; j < v.shape(1); ++j) s.v[static_cast<std::size_t>(j)] = vv(i, j);
      pipeline_->push_velocity(std::move(s));
    }
  }

  // With the object stage: (flow labels, every event's label uint8, its object uint32, the
  // objects' rows), and the same from finish_objects().
  py::tuple process_objects(const py::array& events) {
    const EventSpan span = event_span(events);
    PipelineOutput out;
    {
      py::gil_scoped_release release;
      const std::lock_guard lock(mutex_);
      if (!objects_) throw std::logic_error("Pipeline: made without objects=True");
      last_t_ = check_events(span, geometry_, last_t_, "Pipeline.process");
      pipeline_->process(span, out);
    }
    return objects_tuple(std::move(out));
  }
  py::tuple finish_objects() {
    PipelineOutput out;
    {
      py::gil_scoped_release release;
      const std::lock_guard lock(mutex_);
      if (!objects_) throw std::logic_error("Pipeline: made without objects=True");
      pipeline_->finish(out);
    }
    return objects_tuple(std::move(out));
  }

  py::array process(const py::array& events) {
    const EventSpan span = event_span(events);
    std::vector<LabelledEvent> labelled;
    {
      py::gil_scoped_release release;
      const std::lock_guard lock(mutex_);
      last_t_ = check_events(span, geometry_, last_t_, "Pipeline.process");
      // Room for about as many labels as the last packet gave, so the vector seldom regrows.
      labelled.reserve(last_labelled_ + last_labelled_ / 2);
      pipeline_->process(span, labelled);
      last_labelled_ = labelled.size();
    }
    return owning_array(std::move(labelled), labelled_dtype());
  }

  // The held-back chunk's labels (deferred), and the velocity samples after the last event.
  py::array finish() {
    std::vector<LabelledEvent> labelled;
    {
      py::gil_scoped_release release;
      const std::lock_guard lock(mutex_);
      pipeline_->finish(labelled);
    }
    return owning_array(std::move(labelled), labelled_dtype());
  }

  static py::tuple objects_tuple(PipelineOutput&& out) {
    std::vector<std::uint8_t> labels(out.events.size());
    std::vector<std::uint32_t> ids(out.events.size());
    for (std::size_t i = 0; i < out.events.size(); ++i) {
      labels[i] = out.events[i].independent;
      ids[i] = static_cast<std::uint32_t>(out.events[i].object);
    }
    return py::make_tuple(owning_array(std::move(out.flow), labelled_dtype()), owning_vector(std::move(labels)),
                          owning_vector(std::move(ids)), owning_array(std::move(out.objects), track_dtype()));
  }

  py::dict statistics() const {
    const PipelineStatistics& s = pipeline_->statistics();
    py::dict d;
    d["events"] = s.events;
    d["corner_events"] = s.corner_events;
    d["flow_events"] = s.flow_events;
    d["independent_events"] = s.independent_events;
    d["velocity_samples"] = s.velocity_samples;
    d["corner_seconds"] = s.corner_seconds;
    d["tracking_seconds"] = s.tracking_seconds;
    d["classification_seconds"] = s.classification_seconds;
    d["object_seconds"] = s.object_seconds;
    return d;
  }

  py::dict backend() const { return backend_dict(backend_); }

 private:
  void check_width(std::size_t width, const char* what) const {
    if (static_cast<int>(width) != pipeline_->input_dimensions())
      throw std::invalid_argument(std::string(what) + ": " + std::to_string(width) + " velocity values, the model takes " +
                                  std::to_string(pipeline_->input_dimensions()));
  }
  // A NaN or an infinity would pass into every prediction; ValueError naming the row.
  static void check_finite(const double* v, std::size_t n, const char* what, py::ssize_t row) {
    for (std::size_t j = 0; j < n; ++j)
      if (!std::isfinite(v[j]))
        throw std::invalid_argument(std::string(what) + ": row " + std::to_string(row) + ", value " + std::to_string(j) + " is " +
                                    std::to_string(v[j]) + ", not a finite number");
  }
  // Velocities in time order (a repeated time is allowed, as the velocity history takes it).
  static void check_time(std::int64_t t, std::int64_t last, const char* what, py::ssize_t row) {
    if (t < last)
      throw std::invalid_argument(std::string(what) + ": row " + std::to_string(row) + ": time goes back from " + std::to_string(last) +
                                  " to " + std::to_string(t) + " us");
  }
  SensorGeometry geometry_;
  vk::CornerBackend backend_;  // its detector moved into the pipeline
  std::unique_ptr<IndependentMotionPipeline> pipeline_;
  std::mutex mutex_;
  std::int64_t last_t_ = INT64_MIN;
  std::int64_t last_velocity_t_ = INT64_MIN;  // the newest velocity pushed
  std::size_t last_labelled_ = 0;
  bool objects_ = false;  // the object stage runs
};

}  // namespace

void bind_pipeline(py::module_& m) {
  py::class_<PyPipeline>(m, "_Pipeline")
      .def(py::init<std::shared_ptr<Model>, std::uint32_t, std::uint32_t, const std::string&, std::optional<unsigned>, std::optional<bool>,
                    bool, const std::string&, bool, const py::kwargs&>(),
           py::arg("model"), py::arg("width"), py::arg("height"), py::arg("backend") = "auto", py::arg("threads") = py::none(),
           py::arg("overlap") = py::none(), py::arg("deferred") = false, py::arg("preset") = "imd", py::arg("objects") = false)
      .def("push_velocity", &PyPipeline::push_velocity, py::arg("t"), py::arg("v"))
      .def("push_velocities", &PyPipeline::push_velocities, py::arg("t"), py::arg("v"))
      .def("process", &PyPipeline::process, py::arg("events"))
      .def("finish", &PyPipeline::finish)
      .def("process_objects", &PyPipeline::process_objects, py::arg("events"))
      .def("finish_objects", &PyPipeline::finish_objects)
      .def_property_readonly("statistics", &PyPipeline::statistics)
      .def_property_readonly("backend", &PyPipeline::backend);
}

}  // namespace imd::python
