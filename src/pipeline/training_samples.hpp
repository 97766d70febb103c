#pragma once
// Training samples from a recording of a static scene (paper, Algorithm 2): events through the
// corner and tracking stages, and at every velocity sample the scene's flow statistics, when
// enough clusters are informative, paired with that velocity.

#include <cstdint>
#include <functional>
#include <vector>

#include "corners/harris_parameters.hpp"
#include "egomotion/egomotion_model.hpp"
#include "egomotion/velocity_source.hpp"
#include "events/event_stream.hpp"
#include "tracking/tracker_parameters.hpp"

namespace imd {

struct TrainingRunOptions {
  HarrisParameters harris;
  TrackerParameters tracker;
  int min_clusters = 5;  // n
  // imd's defaults (both off in the paper's rule): a sample takes only the clusters updated
  // within the last recent_s (0: every active cluster), so that stale velocities do not drag
  // the learned flow down; and pairs each cluster with the robot's velocity averaged over its
  // fit's span, the sample's input being their mean, as classification predicts.
  double recent_s = 0.02;
  bool time_aligned = true;
  unsigned corner_threads = 1;  // the CPU corner stage's threads (the same samples on any number)
  static TrainingRunOptions paper(const HarrisParameters& harris, const TrackerParameters& tracker) {
    return {harris, tracker, 5, 0, false};
  }
  // Throws std::invalid_argument if recent_s is impossible (the corner and tracking parameters
  // validate themselves).
  void validate() const;
};

struct TrainingRunSummary {
  std::uint64_t events = 0, corner_events = 0, flow_events = 0, velocity_samples = 0, training_samples = 0;
};

// progress(events so far, fraction of the input) after each block, if given.
std::vector<TrainingSample> collect_training_samples(EventStream& events, const std::vector<VelocitySample>& velocities,
                                                     const TrainingRunOptions& options, TrainingRunSummary& summary,
                                                     const std::function<void(std::uint64_t, double)>& progress = {});

}  // namespace imd
