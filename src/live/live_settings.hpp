#pragma once
// What a live labeller runs: the model folder and every stage's parameters, resolved from imd
// run's own options (the same names, defaults and `--preset paper` rules), so that a robot
// middleware's parameters mean what they mean on the command line.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "classify/mahalanobis_classifier.hpp"
#include "corner_backend.hpp"
#include "corners/harris_parameters.hpp"
#include "egomotion/adaptive_window_estimator.hpp"
#include "objects/object_parameters.hpp"
#include "pipeline/recording_velocities.hpp"
#include "tracking/tracker_parameters.hpp"

namespace imd {

// The pipeline a live labeller builds, as imd run would for the same options.
struct LiveSettings {
  std::string model;                                            // a model folder from imd train
  vk::CornerBackendKind backend = vk::CornerBackendKind::automatic;  // --backend
  unsigned threads = 1;                                         // --threads: the CPU corner stage's
  std::size_t batch = 65536;                                    // --batch: events per Vulkan batch
  bool overlap = true;                                          // --overlap
  HarrisParameters harris;                                      // the corner stage, resolved
  TrackerParameters tracker;                                    // the tracking stage, resolved
  ClassifierOptions classifier;                                 // the classification, resolved
  std::optional<ObjectParameters> objects;                      // the object stage; nullopt: off
  // Which of its pixel sizes were given: the others follow the sensor (ObjectParameters::scaled_to).
  ObjectPixelSizesGiven object_pixel_sizes_given;
  // Encoders (sensor joint angles) or gyro; automatic: the kind of the first motion sample that
  // arrives (a stream has no folder to look into, as imd run does).
  VelocitySourceKind velocity = VelocitySourceKind::automatic;
  AdaptiveWindowParameters estimator;                           // the encoders' velocity estimator
  // --time-offset: motion time + this = event time (what `imd align` measures), µs.
  std::int64_t time_offset_us = 0;
  // Longest an event waits for the motion log to reach its time, in event time (s): once the
  // newest event is this far past the newest motion sample, older events run without it.
  double max_wait_s = 0.1;
  // --latency-budget S: a packet that would be labelled later than this after its arrival has
  // part of its work shed (pipeline/load_shedder.hpp); 0 (the default): nothing is shed, the
  // labels are imd run's, and under overload they come later and later.
  double latency_budget_s = 0;
};

// Parses imd run's pipeline options (everything but REC, --out, --oracle, --json and --quiet;
// --model is required) plus --max-wait S and --latency-budget S. `args` are the words after the program's name.
// Throws std::invalid_argument with the option parser's message for unknown options,
// impossible values and missing --model.
LiveSettings parse_live_settings(const std::vector<std::string>& args);

}  // namespace imd
