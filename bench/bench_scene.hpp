#pragma once
// The scene several benchmarks share: 5 s of the static room (DIR/train), seconds of
// test-hand-130 (DIR/test), a recording's encoder velocities, and the default model
// (flow-field, DIR/model) trained on the static room.

#include <filesystem>
#include <string>
#include <vector>

#include "egomotion/flow_field_model.hpp"
#include "io/native_format.hpp"
#include "io/recording.hpp"
#include "pipeline/recording_velocities.hpp"
#include "pipeline/training_samples.hpp"
#include "sim/simulator.hpp"

namespace imd::bench {

inline void simulate_scene(const std::string& dir, double test_seconds) {
  std::filesystem::create_directories(dir);
  sim::SimulationConfig train = sim::preset_config("train"), test = sim::preset_config("test-hand-130");
  train.duration_s = 5, test.duration_s = test_seconds;
  sim::simulate(train, dir + "/train");
  sim::simulate(test, dir + "/test");
}

inline std::vector<VelocitySample> encoder_velocities_of(const std::string& recording) {
  return recording_velocities(RecordingPaths{recording}, VelocitySourceKind::encoders, {}).samples;
}

inline void train_default_model(const std::string& dir) {
  NativeReader events(dir + "/train/events.imdev");
  TrainingRunSummary summary;
  const auto samples = collect_training_samples(events, encoder_velocities_of(dir + "/train"), {}, summary);
  FlowFieldModel::train(samples, events.info().geometry, {}).save(dir + "/model");
}

}  // namespace imd::bench
