#include "pipeline/training_samples.hpp"

#include <cmath>
#include <stdexcept>

#include "corners/cpu_detector.hpp"
#include "egomotion/velocity_history.hpp"
#include "pipeline/velocity_schedule.hpp"
#include "tracking/corner_tracker.hpp"

namespace imd {

void TrainingRunOptions::validate() const {
  if (!(recent_s >= 0) || !std::isfinite(recent_s))
    throw std::invalid_argument("training: the recent-cluster window must be 0 (every active cluster) or positive seconds");
}

std::vector<TrainingSample> collect_training_samples(EventStream& events, const std::vector<VelocitySample>& velocities,
                                                     const TrainingRunOptions& o, TrainingRunSummary& summary,
                                                     const std::function<void(std::uint64_t, double)>& progress) {
  o.validate();
  const SensorGeometry g = events.info().geometry;
  CpuDetector corners = make_cpu_detector(g, o.harris, o.corner_threads);
  CornerTracker tracker(g, o.tracker);
  VelocitySchedule schedule(velocities);
  std::vector<TrainingSample> samples;
  EventBuffer block(1 << 16);
  std::vector<CornerEvent> corner_events;
  std::vector<FlowEvent> flow;
  const auto feed = [&](std::span<const CornerEvent> run) { tracker.process(run, flow); };
  VelocityHistory history;
  const auto recent_us = static_cast<std::int64_t>(std::llround(o.recent_s * 1e6));
  std::vector<CornerTracker::Cluster> used;
  const auto on_sample = [&](const VelocitySample& v) {
    ++summary.velocity_samples;
    tracker.advance_to(v.t);
    history.push(v);
    used.clear();
    for (const CornerTracker::Cluster& c : tracker.active_clusters())
      if (recent_us == 0 || v.t - c.last_t <= recent_us) used.push_back(c);
    const auto s = scene_statistics(used, o.min_clusters);
    if (!s) return;
    TrainingSample sample{v.t, o.time_aligned ? std::vector<double>(v.v.size(), 0.0) : v.v, *s, {}};
    for (const CornerTracker::Cluster& c : used) {
      if (!c.velocity) continue;
      ClusterObservation obs{c.x, c.y, c.velocity->vx, c.velocity->vy, o.time_aligned ? history.average(c.fit_start_t, c.last_t) : v.v};
      if (o.time_aligned)
        for (std::size_t i = 0; i < obs.velocity.size(); ++i) sample.velocity[i] += obs.velocity[i] / s->clusters;
      sample.clusters.push_back(std::move(obs));
    }
    samples.push_back(std::move(sample));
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
