#include "arrays.hpp"

#include <cstddef>
#include <stdexcept>

#include "events/labelled_event.hpp"
#include "events/object_track.hpp"

namespace imd::python {

namespace {

py::dtype make_dtype(const std::vector<std::pair<const char*, std::pair<const char*, std::size_t>>>& fields, std::size_t itemsize) {
  py::list names, formats, offsets;
  for (const auto& [name, format_offset] : fields) {
    names.append(name);
    formats.append(format_offset.first);
    offsets.append(format_offset.second);
  }
  py::dict spec;
  spec["names"] = names;
  spec["formats"] = formats;
  spec["offsets"] = offsets;
  spec["itemsize"] = itemsize;
  return py::dtype::from_args(spec);
}

// The event's fields at `base` (the flow and labelled records start with the event).
std::vector<std::pair<const char*, std::pair<const char*, std::size_t>>> event_fields(std::size_t base) {
  return {{"t", {"<i8", base + offsetof(Event, t)}},
          {"x", {"<u2", base + offsetof(Event, x)}},
          {"y", {"<u2", base + offsetof(Event, y)}},
          {"p", {"u1", base + offsetof(Event, p)}}};
}

std::vector<std::pair<const char*, std::pair<const char*, std::size_t>>> flow_fields(std::size_t base) {
  auto f = event_fields(base + offsetof(FlowEvent, event));
  f.push_back({"vx", {"<f4", base + offsetof(FlowEvent, vx)}});
  f.push_back({"vy", {"<f4", base + offsetof(FlowEvent, vy)}});
  f.push_back({"cluster", {"<u4", base + offsetof(FlowEvent, cluster)}});
  f.push_back({"cluster_events", {"<u4", base + offsetof(FlowEvent, cluster_events)}});
  f.push_back({"span_s", {"<f4", base + offsetof(FlowEvent, span_s)}});
  f.push_back({"var_vx", {"<f4", base + offsetof(FlowEvent, var_vx)}});
  f.push_back({"cov_vxvy", {"<f4", base + offsetof(FlowEvent, cov_vxvy)}});
  f.push_back({"var_vy", {"<f4", base + offsetof(FlowEvent, var_vy)}});
  f.push_back({"fit_events", {"<u4", base + offsetof(FlowEvent, fit_events)}});
  return f;
}

}  // namespace

// Each dtype is made once and never released: a static py::object would be released after the
// interpreter has gone.
py::dtype event_dtype() {
  static const auto* d = new py::dtype(make_dtype(event_fields(0), sizeof(Event)));
  return *d;
}

py::dtype flow_dtype() {
  static const auto* d = new py::dtype(make_dtype(flow_fields(0), sizeof(FlowEvent)));
  return *d;
}

py::dtype labelled_dtype() {
  static const auto* d = [] {
    auto f = flow_fields(offsetof(LabelledEvent, flow));
    f.push_back({"distance", {"<f4", offsetof(LabelledEvent, distance)}});
    f.push_back({"independent", {"<u4", offsetof(LabelledEvent, independent)}});
    return new py::dtype(make_dtype(f, sizeof(LabelledEvent)));
  }();
  return *d;
}

py::dtype track_dtype() {
  static const auto* d = new py::dtype(make_dtype({{"t", {"<i8", offsetof(ObjectTrack, t)}},
                                                   {"id", {"<u4", offsetof(ObjectTrack, id)}},
                                                   {"state", {"u1", offsetof(ObjectTrack, state)}},
                                                   {"x_min", {"<i4", offsetof(ObjectTrack, x_min)}},
                                                   {"y_min", {"<i4", offsetof(ObjectTrack, y_min)}},
                                                   {"x_max", {"<i4", offsetof(ObjectTrack, x_max)}},
                                                   {"y_max", {"<i4", offsetof(ObjectTrack, y_max)}},
                                                   {"cx", {"<f4", offsetof(ObjectTrack, cx)}},
                                                   {"cy", {"<f4", offsetof(ObjectTrack, cy)}},
                                                   {"vx", {"<f4", offsetof(ObjectTrack, vx)}},
                                                   {"vy", {"<f4", offsetof(ObjectTrack, vy)}},
                                                   {"events", {"<u4", offsetof(ObjectTrack, events)}},
                                                   {"confidence", {"<f4", offsetof(ObjectTrack, confidence)}}},
                                                  sizeof(ObjectTrack)));
  return *d;
}

EventSpan event_span(const py::array& events) {
  if (events.ndim() != 1) throw std::invalid_argument("events: a 1-D array expected, got " + std::to_string(events.ndim()) + " dimensions");
  if (!events.dtype().equal(event_dtype()))
    throw std::invalid_argument("events: dtype " + py::str(events.dtype()).cast<std::string>() + ", expected imd.EVENT_DTYPE");
  if (!(events.flags() & py::array::c_style) || reinterpret_cast<std::uintptr_t>(events.data()) % alignof(Event) != 0)
    throw std::invalid_argument("events: the array must be contiguous and aligned (np.ascontiguousarray)");
  return {static_cast<const Event*>(events.data()), static_cast<std::size_t>(events.size())};
}

std::int64_t check_events(EventSpan events, SensorGeometry geometry, std::int64_t last_t, const char* what) {
  // One branch-free pass first (it costs about 1 % of the pipeline's time on a packet); the
  // slow pass below only runs to name the first bad event.
  bool ok = true;
  std::int64_t previous = last_t;
  for (const Event& e : events) {
    ok &= (e.t >= previous) & (e.x < geometry.width) & (e.y < geometry.height) & (e.p <= 1);
    previous = e.t;
  }
  if (ok) return events.empty() ? last_t : events.back().t;
  for (std::size_t i = 0; i < events.size(); ++i) {
    const Event& e = events[i];
    if (e.t < last_t)
      throw std::invalid_argument(std::string(what) + ": t goes back in time at index " + std::to_string(i) + " (" +
                                  std::to_string(e.t) + " µs after " + std::to_string(last_t) + " µs): events must be sorted by t");
    if (!geometry.contains(e.x, e.y))
      throw std::invalid_argument(std::string(what) + ": event " + std::to_string(i) + " at (" + std::to_string(e.x) + ", " +
                                  std::to_string(e.y) + ") lies outside the " + geometry.to_string() + " sensor");
    if (e.p > 1)
      throw std::invalid_argument(std::string(what) + ": event " + std::to_string(i) + " has polarity " + std::to_string(e.p) +
                                  ", expected 0 or 1");
    last_t = e.t;
  }
  return last_t;
}

}  // namespace imd::python
