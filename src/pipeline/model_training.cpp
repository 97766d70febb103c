#include "pipeline/model_training.hpp"

#include <chrono>
#include <stdexcept>

#include "io/event_files.hpp"
#include "io/recording.hpp"

namespace imd {

void ModelTrainingOptions::validate() const {
  if (kind != "flow-field" && kind != "svr" && kind != "svr-position")
    throw std::invalid_argument("model kind \"" + kind + "\": expected flow-field, svr or svr-position");
  run.validate();
  svr.validate();
}

TrainedModel train_model(const std::vector<std::string>& recordings, const ModelTrainingOptions& options,
                         const TrainingProgress& progress) {
  options.validate();
  if (recordings.empty()) throw std::invalid_argument("training needs at least one recording");
  SensorGeometry geometry;
  std::vector<TrainingSample> samples;
  nlohmann::json per_recording = nlohmann::json::array();
  std::string source;
  for (std::size_t r = 0; r < recordings.size(); ++r) {
    const std::string& rec = recordings[r];
    const RecordingPaths paths{rec, options.topics};
    const RecordingVelocities v = recording_velocities(paths, options.velocity, options.estimator, options.time_offset_us);
    if (!source.empty() && v.source != source)
      throw std::runtime_error(rec + ": velocities from " + v.source + ", the other recordings' from " + source);
    source = v.source;
    auto events = open_recording_events(paths);
    if (geometry.valid() && !(events->info().geometry == geometry))
      throw std::runtime_error(rec + ": sensor " + events->info().geometry.to_string() + ", the other recordings' " + geometry.to_string());
    geometry = events->info().geometry;
    TrainingRunSummary summary;
    std::vector<TrainingSample> s = collect_training_samples(*events, v.samples, options.run, summary, [&](std::uint64_t n, double f) {
      if (progress) progress(r, n, f);
    });
    if (!s.empty() && !samples.empty() && s.front().velocity.size() != samples.front().velocity.size())
      throw std::runtime_error(rec + ": " + std::to_string(s.front().velocity.size()) + " velocity values per sample, the others " +
                               std::to_string(samples.front().velocity.size()));
    samples.insert(samples.end(), s.begin(), s.end());
    per_recording.push_back({{"recording", rec},
                             {"events", summary.events},
                             {"corner_events", summary.corner_events},
                             {"velocity_samples", summary.velocity_samples},
                             {"training_samples", summary.training_samples}});
  }
  const auto start = std::chrono::steady_clock::now();
  TrainedModel trained;
  if (options.kind == "svr") trained.model = std::make_unique<EgoMotionModel>(EgoMotionModel::train(samples, options.svr));
  else if (options.kind == "svr-position")
    trained.model = std::make_unique<EgoMotionModel>(EgoMotionModel::train_with_position(samples, geometry, options.svr));
  else trained.model = std::make_unique<FlowFieldModel>(FlowFieldModel::train(samples, geometry, options.field));
  trained.report = trained.model->report();
  trained.report["velocity_source"] = source;
  trained.report["recordings"] = per_recording;
  trained.report["training_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  trained.samples = samples.size();
  trained.velocity_source = source;
  return trained;
}

}  // namespace imd
