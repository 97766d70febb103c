// Labels a recording's corner events ego-motion or independent motion with the C++ library: what
// `imd run` does, in its simplest form (the README's library example is this file's core, and a
// test checks that it counts what `imd run` counts).
//
//   label_recording REC MODEL     (REC: a recording folder; MODEL: a folder from imd train)
#include <cstdint>
#include <cstdio>
#include <exception>
#include <span>
#include <vector>

#include "corner_backend.hpp"
#include "io/event_files.hpp"
#include "pipeline/independent_motion_pipeline.hpp"
#include "pipeline/recording_velocities.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: label_recording REC MODEL\n");
    return 2;
  }
  try {
    const imd::RecordingPaths recording{argv[1]};
    auto events = imd::open_event_reader(recording.events());  // any format imd reads, streamed
    const imd::SensorGeometry sensor = events->info().geometry;
    imd::IndependentMotionPipeline pipeline(imd::vk::open_corner_backend(imd::vk::CornerBackendKind::automatic, sensor, {}).detector,
                                            sensor, imd::TrackerParameters{}, imd::load_flow_predictor(argv[2]),
                                            imd::ClassifierOptions{});  // T = 4
    for (const imd::VelocitySample& v : imd::recording_velocities(recording, imd::VelocitySourceKind::automatic, {}).samples)
      pipeline.push_velocity(v);  // a robot pushes each as it arrives; each applies from its time on
    std::vector<imd::Event> packet(65536);
    std::vector<imd::LabelledEvent> labelled;
    std::uint64_t independent = 0;
    while (const std::size_t n = events->read(packet)) {
      labelled.clear();
      pipeline.process(std::span<const imd::Event>(packet).first(n), labelled);  // this packet's labels
      for (const imd::LabelledEvent& l : labelled) independent += l.independent;
    }
    pipeline.finish();
    std::printf("%llu flow events, %llu labelled independent motion\n",
                static_cast<unsigned long long>(pipeline.statistics().flow_events), static_cast<unsigned long long>(independent));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "label_recording: %s\n", e.what());
    return 1;
  }
}
