#pragma once
// `imd train` as a library call: the ego-motion model of any kind from recording folders of a
// static scene (events plus joints.txt or imu.txt, or ROS bags), with the report the command prints. The
// command line and the Python package both train through it, so the same options give the same
// model whichever is used.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "egomotion/egomotion_model.hpp"
#include "egomotion/flow_field_model.hpp"
#include "pipeline/recording_velocities.hpp"
#include "pipeline/training_samples.hpp"

namespace imd {

// What imd train takes: the model's kind, how samples are taken, and each kind's fit.
struct ModelTrainingOptions {
  std::string kind = "flow-field";  // "flow-field", "svr" (the paper's) or "svr-position"
  TrainingRunOptions run;           // corners, tracking and how samples are taken
  VelocitySourceKind velocity = VelocitySourceKind::automatic;  // encoders, gyro, or what the folder has
  AdaptiveWindowParameters estimator;  // the encoder velocity estimator's
  std::int64_t time_offset_us = 0;     // log time + this = event time, every recording's log (imd align finds it)
  BagTopics topics;                    // where the events and motion are in recordings that are bags
  TrainingOptions svr;      // the nu-SVR kinds' grid search
  FlowFieldOptions field;   // the flow-field kind's fit
  // Throws std::invalid_argument naming the first impossible option.
  void validate() const;
};

// A trained model and what training saw.
struct TrainedModel {
  std::unique_ptr<FlowPredictor> model;  // save() writes its folder
  // The model's report plus velocity_source, recordings (per recording: events, corner_events,
  // velocity_samples, training_samples) and training_seconds: what `imd train --json` prints.
  nlohmann::json report;
  std::size_t samples = 0;  // training samples, all recordings together
  std::string velocity_source;  // "encoders" or "gyro"
};

// progress(index of the recording, events so far in it, fraction of it) after each block.
using TrainingProgress = std::function<void(std::size_t recording, std::uint64_t events, double fraction)>;

// Throws std::runtime_error naming the recording whose files are missing or disagree with the
// others' (sensor size, velocity source, velocity width), FormatError for corrupt files.
TrainedModel train_model(const std::vector<std::string>& recordings, const ModelTrainingOptions& options,
                         const TrainingProgress& progress = {});

}  // namespace imd
