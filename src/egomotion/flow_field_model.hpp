#pragma once
// A position-aware ego-motion model (the paper's stated future work): a rotating camera's flow
// at pixel (x, y) is linear in its angular velocity with coefficients that are quadratic
// polynomials in the position, so the mean flow is learned as
//   mu(x, y, v) = Σ_j v_j · P_j(u, w) + P_0(u, w),   P quadratic in the normalised position,
// by robust least squares (Huber weights, a few reweighting rounds) over every informative
// cluster of every training sample; translation and lens effects are left to the residual.
// The covariance is the residuals' own: a constant plus a part growing with the predicted
// speed squared, fitted to the residuals' outer products with the same weights.
//
// Its folder holds one file, model.json (kind "flow-field"): the coefficients, the inputs'
// scales, the sensor size it normalises positions by, and the fit's summary.

#include <string>
#include <vector>

#include "egomotion/egomotion_model.hpp"
#include "egomotion/flow_predictor.hpp"
#include "events/sensor_geometry.hpp"

namespace imd {

// How the flow-field model is fitted: robust least squares with Huber weights.
struct FlowFieldOptions {
  int reweighting_rounds = 4;   // rounds of reweighting after the first fit
  double huber_k = 1.345;       // in robust standard deviations (MAD)
  double variance_floor = 1.0;  // (px/s)²
};

// imd's default model (kind "flow-field"): the mean flow a quadratic field in the position whose
// coefficients are linear in the robot's velocity, and a covariance that grows with the speed.
class FlowFieldModel final : public FlowPredictor {
 public:
  // From the samples' cluster observations; throws std::invalid_argument if there are too few.
  static FlowFieldModel train(const std::vector<TrainingSample>& samples, SensorGeometry geometry, const FlowFieldOptions& options);
  // Throws FormatError naming model.json and the field when it is missing or wrong.
  static FlowFieldModel load(const std::string& folder);
  void save(const std::string& folder) const override;

  FlowField field(const std::vector<double>& velocity) const override;
  int input_dimensions() const override { return static_cast<int>(input_scale_.size()); }
  std::string kind() const override { return "flow-field"; }
  SensorGeometry sensor() const override { return geometry_; }  // positions are normalised by it
  const nlohmann::json& report() const override { return report_; }

 private:
  FlowFieldModel() = default;
  void build_report(std::size_t rows, std::size_t samples, double rmse_x, double rmse_y);
  SensorGeometry geometry_;
  std::vector<double> input_scale_;         // inputs are divided by these
  std::vector<double> coef_x_, coef_y_;     // 6 per input, then 6 for the constant field
  std::array<double, 3> constant_{}, per_speed2_{};
  nlohmann::json report_;
};

}  // namespace imd
