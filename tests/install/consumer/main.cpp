// A program built against the installed package alone (find_package(imd), imd::pipeline): it labels
// a recording with the pipeline, corners on the CPU, and checks every label against the files
// `imd run` wrote for the same recording and model: each labelled flow event field by field,
// and each event's label and object id.
//
//   imd_consumer REC MODEL RUN     (RUN: the folder `imd run REC --model MODEL --out RUN` wrote)
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "corners/cpu_detector.hpp"
#include "io/event_array_format.hpp"
#include "io/event_files.hpp"
#include "pipeline/independent_motion_pipeline.hpp"
#include "pipeline/recording_velocities.hpp"

namespace {

// The whole array file, in event order.
template <typename T>
std::vector<T> read_array(const std::string& path) {
  imd::EventArrayReader<T> reader(path);
  std::vector<T> all(reader.count());
  if (reader.read(all) != all.size()) throw std::runtime_error(path + ": fewer elements than its header says");
  return all;
}

// Index of the first element where a and b differ.
template <typename T>
std::size_t first_difference(const std::vector<T>& a, const std::vector<T>& b) {
  return static_cast<std::size_t>(std::mismatch(a.begin(), a.end(), b.begin(), b.end()).first - a.begin());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: imd_consumer REC MODEL RUN\n");
    return 2;
  }
  try {
    const imd::RecordingPaths recording{argv[1]};
    const std::string run = argv[3];
    auto events = imd::open_event_reader(recording.events());
    const imd::SensorGeometry sensor = events->info().geometry;
    imd::IndependentMotionPipeline pipeline(imd::make_cpu_detector(sensor, imd::HarrisParameters{}).detector, sensor,
                                            imd::TrackerParameters{}, imd::load_flow_predictor(argv[2]), imd::ClassifierOptions{});
    pipeline.set_objects(imd::ObjectParameters{});
    for (const imd::VelocitySample& v : imd::recording_velocities(recording, imd::VelocitySourceKind::automatic, {}).samples)
      pipeline.push_velocity(v);

    std::vector<imd::LabelledEvent> flow;
    std::vector<imd::SegmentedEvent> segmented;
    const auto keep = [&](const imd::PipelineOutput& out) {
      flow.insert(flow.end(), out.flow.begin(), out.flow.end());
      segmented.insert(segmented.end(), out.events.begin(), out.events.end());
    };
    std::vector<imd::Event> packet(10000);  // not imd run's packet size: the labels do not depend on it
    imd::PipelineOutput out;
    while (const std::size_t n = events->read(packet)) {
      out.clear();
      pipeline.process(std::span<const imd::Event>(packet).first(n), out);
      keep(out);
    }
    out.clear();
    pipeline.finish(out);
    keep(out);

    const auto expected_flow = read_array<imd::LabelledEvent>(run + "/labelled.imdlab");
    const auto expected_labels = read_array<imd::EventLabel>(run + "/event_labels.imdarr");
    const auto expected_objects = read_array<imd::ObjectId>(run + "/event_objects.imdarr");
    if (flow != expected_flow) {
      std::fprintf(stderr, "imd_consumer: %zu flow events, imd run %zu; they differ from flow event %zu on\n", flow.size(),
                   expected_flow.size(), first_difference(flow, expected_flow));
      return 1;
    }
    if (segmented.size() != expected_labels.size() || segmented.size() != expected_objects.size()) {
      std::fprintf(stderr, "imd_consumer: %zu events labelled, imd run %zu labels and %zu object ids\n", segmented.size(),
                   expected_labels.size(), expected_objects.size());
      return 1;
    }
    for (std::size_t i = 0; i < segmented.size(); ++i)
      if (segmented[i].independent != (expected_labels[i] == imd::EventLabel::object) || segmented[i].object != expected_objects[i]) {
        std::fprintf(stderr, "imd_consumer: event %zu's label or object differs from imd run's\n", i);
        return 1;
      }
    std::uint64_t independent = 0, moving = 0;
    for (const imd::LabelledEvent& l : flow) independent += l.independent;
    for (const imd::SegmentedEvent& e : segmented) moving += e.independent;
    std::printf("%zu flow events (%llu independent) and %zu events (%llu moving), labelled as imd run labels them\n", flow.size(),
                static_cast<unsigned long long>(independent), segmented.size(), static_cast<unsigned long long>(moving));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "imd_consumer: %s\n", e.what());
    return 1;
  }
}
