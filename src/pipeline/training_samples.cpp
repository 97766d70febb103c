#include "pipeline/training_samples.hpp"

#include "corners/cpu_detector.hpp"
#include "pipeline/velocity_schedule.hpp"
#include "tracking/corner_tracker.hpp"

namespace imd {

std::vector<TrainingSample> collect_training_samples(EventStream& events, const std::vector<VelocitySample>& velocities,
                                                     const TrainingRunOptions& o, TrainingRunSummary& summary,
                                                     const std::function<void(std::uint64_t, double)>& progress) {
  const SensorGeometry g = events.info().geometry;
  CpuDetector corners = make_cpu_detector(g, o.harris);
  CornerTracker tracker(g, o.tracker);
  VelocitySchedule schedule(velocities);
  std::vector<TrainingSample> samples;
  EventBuffer block(1 << 16);
  std::vector<CornerEvent> corner_events;
  std::vector<FlowEvent> flow;
  const auto feed = [&](std::span<const CornerEvent> run) { tracker.process(run, flow); };
  const auto on_sample = [&](const VelocitySample& v) {
    ++summary.velocity_samples;
    tracker.advance_to(v.t);
    const std::vector<CornerTracker::Cluster> active = tracker.active_clusters();
    if (const auto s = scene_statistics(active, o.min_clusters)) samples.push_back({v.t, v.v, *s});
  };
  while (const std::size_t n = events.read(block)) {
    corner_events.clear();
    corners.detector->process(EventSpan(block.data(), n), corner_events);
    flow.clear();
    schedule.run(corner_events, feed, on_sample);
    summary.events += n;
    summary.flow_events += flow.size();
    if (progress) progress(summary.events, events.fraction_done());
  }
  summary.corner_events = tracker.statistics().corner_events;
  summary.training_samples = samples.size();
  return samples;
}

}  // namespace imd
