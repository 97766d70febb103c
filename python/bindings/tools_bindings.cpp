// The simulator and the evaluation: a recording folder with ground truth from a preset, and
// labelled flow events scored against a recording's truth as `imd eval` scores them.

#include <pybind11/stl.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "conversions.hpp"
#include "errors.hpp"
#include "eval/label_evaluation.hpp"
#include "events/labelled_event.hpp"
#include "io/event_array_format.hpp"
#include "sim/simulator.hpp"

namespace imd::python {

namespace {

py::dict simulate(const std::string& preset, std::uint64_t seed, std::optional<double> duration, const std::string& out,
                  const std::optional<std::pair<int, int>>& geometry, const std::optional<py::dict>& config) {
  sim::SimulationConfig c = sim::preset_config(preset);
  if (config) c = sim::apply_json(c, nlohmann::json::parse(py::module_::import("json").attr("dumps")(*config).cast<std::string>()));
  c.seed = seed;
  if (duration) {
    if (!(*duration > 0)) throw std::invalid_argument("duration " + std::to_string(*duration) + " s: must be positive");
    c.duration_s = *duration;
  }
  if (geometry) c = sim::resized(c, geometry->first, geometry->second);  // as imd simulate --geometry
  const sim::SimulationSummary s = with_files([&] {
    py::gil_scoped_release release;
    return sim::simulate(c, out);
  });
  py::dict d;
  d["out"] = out;
  d["preset"] = c.preset;
  d["seed"] = c.seed;
  d["events"] = s.events;
  d["object_events"] = s.object_events;
  d["noise_events"] = s.noise_events;
  d["frames"] = s.frames;
  d["duration_s"] = s.duration_s;
  d["seconds"] = s.wall_s;
  return d;
}

py::object evaluate(const py::object& labelled, const std::string& truth, bool roi, std::int64_t window_us, std::int64_t bin_us) {
  LabelEvaluationOptions options;
  options.window_us = window_us;
  options.bin_us = bin_us;
  options.roi = roi;
  LabelEvaluation result = [&] {
    if (py::isinstance<py::str>(labelled)) {
      const std::string path = labelled.cast<std::string>();
      return with_files([&] {
        py::gil_scoped_release release;
        EventArrayReader<LabelledEvent> reader(path);
        LabelEvaluator evaluator(truth, options);
        std::vector<LabelledEvent> block(1 << 16);
        while (const std::size_t n = reader.read(block)) evaluator.add(std::span(block).first(n), path);
        return evaluator.finish();
      });
    }
    const py::array a = labelled.cast<py::array>();
    if (a.ndim() != 1 || !a.dtype().equal(labelled_dtype()) || !(a.flags() & py::array::c_style))
      throw std::invalid_argument("labelled: a contiguous 1-D array of imd.LABELLED_DTYPE (what Pipeline.process returns) or a path expected");
    const std::span<const LabelledEvent> span(static_cast<const LabelledEvent*>(a.data()), static_cast<std::size_t>(a.size()));
    return with_files([&] {
      py::gil_scoped_release release;
      LabelEvaluator evaluator(truth, options);
      evaluator.add(span, "labelled");
      return evaluator.finish();
    });
  }();
  return json_to_python(result.summary());
}

}  // namespace

void bind_tools(py::module_& m) {
  m.def("_simulate", &simulate, py::arg("preset"), py::arg("seed"), py::arg("duration"), py::arg("out"), py::arg("geometry"),
        py::arg("config"));
  m.def("_evaluate", &evaluate, py::arg("labelled"), py::arg("truth"), py::arg("roi"), py::arg("window_us"), py::arg("bin_us"));
  m.def("_simulation_presets", &sim::preset_names);
}

}  // namespace imd::python
