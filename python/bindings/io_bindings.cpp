// Readers and writers: any recording imd reads as an event array, streamed by count or by time;
// event arrays written in the writable formats; imd's per-event arrays (.imdarr, .imdlab) and
// the robot's motion logs as arrays.

#include <cstring>
#include <optional>
#include <stdexcept>

#include <pybind11/stl.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "errors.hpp"
#include "keywords.hpp"
#include "events/stream_slicer.hpp"
#include "io/bag/bag_motion_logs.hpp"
#include "io/bag/bag_reader.hpp"
#include "io/event_array_format.hpp"
#include "io/event_files.hpp"
#include "io/proprioception_logs.hpp"
#include "pipeline/recording_velocities.hpp"

namespace imd::python {

namespace {

// format, geometry and the command line's reader options: text_time ("auto", "us", "s"),
// yarp_layout ("2017", "24bit"), yarp_channel, yarp_tick_ns, yarp_timestamp_bits, a bag's events_topic and
// reorder_window (µs, an int; 0 strict order).
ReadOptions read_options(const std::optional<std::string>& format, const std::optional<std::pair<std::uint32_t, std::uint32_t>>& geometry,
                         const py::kwargs& kwargs) {
  ReadOptions o;
  if (format) o.format = parse_format_name(*format);
  if (geometry) {
    o.geometry = SensorGeometry{geometry->first, geometry->second};
    if (!o.geometry->valid()) throw std::invalid_argument("geometry " + o.geometry->to_string() + ": each side must be 1 to 65536");
  }
  Keywords k(kwargs);
  std::string text_time = "auto", layout = "2017";
  unsigned bits = 0;
  k.take("text_time", text_time);
  k.take("yarp_layout", layout);
  k.take("yarp_channel", o.yarp.channel);
  k.take("yarp_tick_ns", o.yarp.tick_ns);
  k.take("yarp_timestamp_bits", bits);
  k.take("events_topic", o.events_topic);
  k.take("reorder_window", o.reorder_window_us);
  k.finish("read");
  o.text_time = parse_text_time_unit(text_time);
  o.yarp.layout = parse_yarp_layout(layout);
  o.yarp.timestamp_bits = yarp_timestamp_bits(o.yarp.layout, bits);
  return o;
}

py::dict info_dict(const StreamInfo& info) {
  py::dict d;
  d["path"] = info.path;
  d["format"] = info.format;
  d["width"] = info.geometry.width;
  d["height"] = info.geometry.height;
  return d;
}

// A reader and the slicer that cuts it; what imd.open() streams from.
class EventReader {
 public:
  EventReader(const std::string& path, const ReadOptions& options) : stream_(open_event_reader(path, options)), slicer_(*stream_) {}
  const StreamInfo& info() const { return stream_->info(); }
  const ReorderCounts& reordered() const { return stream_->counts(); }  // as of the events read so far
  double fraction_done() const { return stream_->fraction_done(); }
  // None at the end.
  std::optional<py::array> next_by_count(std::size_t count) {
    if (count == 0) throw std::invalid_argument("count must be at least 1");
    return next([&](EventBuffer& slice) { return slicer_.next_by_count(count, slice); });
  }
  std::optional<py::array> next_by_time(std::int64_t duration_us) {
    if (duration_us <= 0) throw std::invalid_argument("duration must be positive, got " + std::to_string(duration_us) + " µs");
    return next([&](EventBuffer& slice) { return slicer_.next_by_time(duration_us, slice); });
  }
  std::int64_t last_window_start() const { return slicer_.last_window_start(); }
  py::array read_all() {
    EventBuffer all, slice;
    with_files([&] {
      py::gil_scoped_release release;
      while (slicer_.next_by_count(std::size_t{1} << 20, slice)) all.insert(all.end(), slice.begin(), slice.end());
    });
    return owning_array(std::move(all), event_dtype());
  }

 private:
  template <typename Next>
  std::optional<py::array> next(Next&& next_slice) {
    EventBuffer slice;
    const bool more = with_files([&] {
      py::gil_scoped_release release;
      return next_slice(slice);
    });
    if (!more) return std::nullopt;
    return owning_array(std::move(slice), event_dtype());
  }
  std::unique_ptr<ReorderingStream> stream_;
  StreamSlicer slicer_;
};

template <typename T>
py::array read_array_of(const std::string& path, const py::dtype& dtype) {
  std::vector<T> all;
  with_files([&] {
    py::gil_scoped_release release;
    EventArrayReader<T> reader(path);
    all.resize(reader.count());
    if (reader.read(all) != all.size()) throw FormatError::in_file(path, "ends before its header's count");
  });
  return owning_array(std::move(all), dtype);
}

// The element kind of an imd per-event array, from its header.
std::uint32_t array_kind(const std::string& path) {
  return with_files([&] {
    BinaryInput in(path);
    std::array<std::byte, kArrayHeaderSize> h;
    in.read_exact(h, "the 24-byte array header");
    if (std::memcmp(h.data(), kArrayMagic.data(), 8) != 0) throw FormatError::at_byte(path, 0, "not an imd per-event array (wrong magic)");
    return load_le<std::uint32_t>(h.data() + 12);
  });
}

py::array read_array(const std::string& path) {
  switch (array_kind(path)) {
    case ArrayKind<EventLabel>::code: return read_array_of<EventLabel>(path, py::dtype("u1"));
    case ArrayKind<ImageVelocity>::code: {
      py::list names, formats;
      names.append("vx");
      names.append("vy");
      formats.append("<f4");
      formats.append("<f4");
      py::dict spec;
      spec["names"] = names;
      spec["formats"] = formats;
      return read_array_of<ImageVelocity>(path, py::dtype::from_args(spec));
    }
    case ArrayKind<std::int64_t>::code: return read_array_of<std::int64_t>(path, py::dtype("<i8"));
    case ArrayKind<FlowEvent>::code: return read_array_of<FlowEvent>(path, flow_dtype());
    default: return read_array_of<LabelledEvent>(path, labelled_dtype());  // the reader names any other kind
  }
}

}  // namespace

void bind_io(py::module_& m) {
  m.def("_read", [](const std::string& path, const std::optional<std::string>& format,
                    const std::optional<std::pair<std::uint32_t, std::uint32_t>>& geometry, const py::kwargs& options) {
          const ReadOptions o = read_options(format, geometry, options);
          EventReader reader = with_files([&] { return EventReader(path, o); });
          py::array events = reader.read_all();
          py::dict info = info_dict(reader.info());
          info["reordered_events"] = reader.reordered().events;
          info["max_reorder_us"] = reader.reordered().max_step_us;
          return py::make_tuple(events, info);
        }, py::arg("path"), py::arg("format") = py::none(), py::arg("geometry") = py::none());

  py::class_<EventReader>(m, "_EventReader")
      .def(py::init([](const std::string& path, const std::optional<std::string>& format,
                       const std::optional<std::pair<std::uint32_t, std::uint32_t>>& geometry, const py::kwargs& options) {
             const ReadOptions o = read_options(format, geometry, options);
             return with_files([&] { return std::make_unique<EventReader>(path, o); });
           }), py::arg("path"), py::arg("format") = py::none(), py::arg("geometry") = py::none())
      .def_property_readonly("info", [](const EventReader& r) { return info_dict(r.info()); })
      .def_property_readonly("fraction_done", &EventReader::fraction_done)
      .def_property_readonly("reordered", [](const EventReader& r) {
        return py::make_tuple(r.reordered().events, r.reordered().max_step_us);
      })
      .def_property_readonly("last_window_start", &EventReader::last_window_start)
      .def("next_by_count", &EventReader::next_by_count, py::arg("count"))
      .def("next_by_time", &EventReader::next_by_time, py::arg("duration_us"))
      .def("read_all", &EventReader::read_all);

  m.def("_write", [](const std::string& path, const py::array& events, std::pair<std::uint32_t, std::uint32_t> geometry,
                     const std::optional<std::string>& format) {
          const EventSpan span = event_span(events);
          const SensorGeometry g{geometry.first, geometry.second};
          if (!g.valid()) throw std::invalid_argument("geometry " + g.to_string() + ": each side must be 1 to 65536");
          check_events(span, g, INT64_MIN, "write");
          std::optional<EventFormat> f;
          if (format) f = parse_format_name(*format);
          with_files([&] {
            py::gil_scoped_release release;
            auto writer = open_event_writer(path, g, f);
            // Through a block with the padding zeroed: numpy leaves it as it finds it, the native format requires zeros.
            EventBuffer block;
            for (std::size_t i = 0; i < span.size(); i += 1 << 16) {
              const EventSpan part = span.subspan(i, std::min<std::size_t>(1 << 16, span.size() - i));
              block.clear();
              for (const Event& e : part) block.push_back(make_event(e.t, e.x, e.y, e.p));
              writer->write(block);
            }
            writer->commit();
          });
        }, py::arg("path"), py::arg("events"), py::arg("geometry"), py::arg("format") = py::none());

  m.def("read_array", &read_array, py::arg("path"),
        "An imd per-event array: labels.imdarr (uint8), velocity.imdarr (vx, vy), corner scores (int64), flow events\n"
        "(.imdflow) or labelled flow events (labelled.imdlab, what `imd run` writes), as a numpy array.");

  m.def("read_joints", [](const std::string& path, const std::string& topic) {
          const std::vector<JointSample> joints = with_files([&] {
            return detect_bag_format(path) ? read_bag_joints(path, topic) : read_joint_log(path);
          });
          const std::size_t width = joints.empty() ? 0 : joints.front().q.size();
          py::array_t<std::int64_t> t(static_cast<py::ssize_t>(joints.size()));
          py::array_t<double> q({static_cast<py::ssize_t>(joints.size()), static_cast<py::ssize_t>(width)});
          auto tv = t.mutable_unchecked<1>();
          auto qv = q.mutable_unchecked<2>();
          for (std::size_t i = 0; i < joints.size(); ++i) {
            tv(static_cast<py::ssize_t>(i)) = joints[i].t;
            for (std::size_t j = 0; j < width; ++j) qv(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(j)) = joints[i].q[j];
          }
          return py::make_tuple(t, q);
        }, py::arg("path"), py::arg("topic") = "",
        "A joint encoder log (joints.txt, or a bag's sensor_msgs/JointState topic) as (t int64 µs, q float64 degrees, one\n"
        "column per joint).");

  m.def("read_imu", [](const std::string& path, const std::string& topic) {
          const std::vector<ImuSample> imu = with_files([&] { return detect_bag_format(path) ? read_bag_imu(path, topic) : read_imu_log(path); });
          py::array_t<std::int64_t> t(static_cast<py::ssize_t>(imu.size()));
          py::array_t<float> gyro({static_cast<py::ssize_t>(imu.size()), py::ssize_t{3}});
          py::array_t<float> accel({static_cast<py::ssize_t>(imu.size()), py::ssize_t{3}});
          auto tv = t.mutable_unchecked<1>();
          auto gv = gyro.mutable_unchecked<2>();
          auto av = accel.mutable_unchecked<2>();
          for (std::size_t i = 0; i < imu.size(); ++i) {
            const auto r = static_cast<py::ssize_t>(i);
            tv(r) = imu[i].t;
            for (py::ssize_t a = 0; a < 3; ++a) {
              gv(r, a) = imu[i].gyroscope[static_cast<std::size_t>(a)];
              av(r, a) = imu[i].accelerometer[static_cast<std::size_t>(a)];
            }
          }
          return py::make_tuple(t, gyro, accel);
        }, py::arg("path"), py::arg("topic") = "",
        "An IMU log (imu.txt, or a bag's sensor_msgs/Imu topic) as (t int64 µs, gyroscope float32 °/s (N, 3), accelerometer\n"
        "float32 g (N, 3)).");

  m.def("recording_velocities", [](const std::string& recording, const std::string& source, int window, double noise_bound, int velocity_fit,
                                   std::int64_t time_offset_us) {
          AdaptiveWindowParameters estimator;
          estimator.max_window = window;
          estimator.noise_bound = noise_bound;
          estimator.order = velocity_fit;
          estimator.validate();
          const RecordingVelocities v = with_files([&] {
            py::gil_scoped_release release;
            return imd::recording_velocities(RecordingPaths{recording}, parse_velocity_source(source), estimator, time_offset_us);
          });
          const std::size_t width = v.samples.empty() ? 0 : v.samples.front().v.size();
          py::array_t<std::int64_t> t(static_cast<py::ssize_t>(v.samples.size()));
          py::array_t<double> values({static_cast<py::ssize_t>(v.samples.size()), static_cast<py::ssize_t>(width)});
          auto tv = t.mutable_unchecked<1>();
          auto vv = values.mutable_unchecked<2>();
          for (std::size_t i = 0; i < v.samples.size(); ++i) {
            tv(static_cast<py::ssize_t>(i)) = v.samples[i].t;
            for (std::size_t j = 0; j < width; ++j) vv(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(j)) = v.samples[i].v[j];
          }
          return py::make_tuple(t, values, v.source);
        }, py::arg("recording"), py::arg("source") = "auto", py::arg("window") = 20, py::arg("noise_bound") = 0.02,
        py::arg("velocity_fit") = 2, py::arg("time_offset_us") = 0,
        "The robot's velocity over a recording as `imd train` and `imd run` see it: (t int64 µs, v float64 (N, dims), source),\n"
        "from joints.txt differentiated by the adaptive-window estimator (°/s) or imu.txt's gyroscope. source: auto, encoders, gyro.\n"
        "time_offset_us: the log's clock against the events' (log time + it = event time; `imd align` finds it).");
}

}  // namespace imd::python
