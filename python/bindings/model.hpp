#pragma once
// A trained or loaded ego-motion model as Python holds it: shared, so that a pipeline built on
// it keeps it alive, and immutable, so that several pipelines may use it at once.

#include <memory>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "egomotion/flow_predictor.hpp"

namespace imd::python {

class Model {
 public:
  Model(std::unique_ptr<FlowPredictor> predictor, nlohmann::json report)
      : predictor_(std::move(predictor)), report_(std::move(report)) {}
  const FlowPredictor& predictor() const { return *predictor_; }
  // The model's report, with what training adds (velocity source, recordings, time) when it
  // was trained in this session.
  const nlohmann::json& report() const { return report_; }

 private:
  std::unique_ptr<FlowPredictor> predictor_;
  nlohmann::json report_;
};

// The predictor of a shared model, for a pipeline that takes ownership of its predictor.
class SharedPredictor final : public FlowPredictor {
 public:
  explicit SharedPredictor(std::shared_ptr<const Model> model) : model_(std::move(model)) {}
  FlowField field(const std::vector<double>& velocity) const override { return model_->predictor().field(velocity); }
  int input_dimensions() const override { return model_->predictor().input_dimensions(); }
  std::string kind() const override { return model_->predictor().kind(); }
  const nlohmann::json& report() const override { return model_->predictor().report(); }
  void save(const std::string& folder) const override { model_->predictor().save(folder); }
  SensorGeometry sensor() const override { return model_->predictor().sensor(); }

 private:
  std::shared_ptr<const Model> model_;
};

}  // namespace imd::python
