#pragma once
// An ego-motion model as the classifier uses it: from the robot's velocity, the flow field it
// expects. Two kinds exist, each a model folder with a model.json naming its kind:
//   "svr"        the paper's five nu-SVR regressors (EgoMotionModel): one mean and covariance
//                for the whole image; folders written before kinds existed are of this kind;
//   "svr-position" the same regressors with the image position as two more inputs;
//   "flow-field" a position-aware linear model (FlowFieldModel): the mean a quadratic field in
//                the position whose coefficients are linear in the velocity.

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "events/sensor_geometry.hpp"
#include "egomotion/flow_field.hpp"

namespace imd {

// An ego-motion model, whatever its kind: what the classifier asks of it.
class FlowPredictor {
 public:
  virtual ~FlowPredictor() = default;
  // The flow expected everywhere in the image while the robot moves at `velocity` (°/s, one
  // value per input dimension): its mean and covariance at any pixel.
  virtual FlowField field(const std::vector<double>& velocity) const = 0;
  // How many velocity values the model takes (joints, or gyro axes).
  virtual int input_dimensions() const = 0;
  // "flow-field", "svr" or "svr-position", as model.json says.
  virtual std::string kind() const = 0;
  // What training chose and measured (model.json).
  virtual const nlohmann::json& report() const = 0;
  // Writes the folder (under a temporary name, then renamed over any old one).
  virtual void save(const std::string& folder) const = 0;
  // The sensor the model's positions are normalised by, so the only one it predicts for; 0x0
  // for a model without positions (the paper's svr), which fits any sensor.
  virtual SensorGeometry sensor() const { return {}; }
};

// Loads a model folder of either kind; throws std::runtime_error naming the file that is wrong.
std::unique_ptr<FlowPredictor> load_flow_predictor(const std::string& folder);

}  // namespace imd
