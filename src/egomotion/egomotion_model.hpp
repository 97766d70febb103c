#pragma once
// The ego-motion model (paper, Section III-C): from the robot's velocity, the expected mean and
// covariance of the scene's corner flow, as five nu-SVR regressors with RBF kernels — mean vx,
// mean vy, and the covariance's three Cholesky parameters (so every prediction is symmetric
// positive definite). Inputs are scaled to [−1, 1] per dimension (libsvm's svm-scale range
// file), targets to zero mean and unit variance; each regressor's (C, gamma, nu) is chosen by
// k-fold cross-validation over a grid.
//
// A model is a folder: mu_vx.svm, mu_vy.svm, chol_a.svm, chol_b.svm, chol_c.svm (libsvm model
// files), inputs.range (svm-scale's format) and model.json (targets' scaling, the chosen
// hyper-parameters, cross-validation errors, a summary of the training data, the program
// version, and each other file's size and SHA-256 under "files").

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "egomotion/flow_predictor.hpp"
#include "egomotion/flow_statistics.hpp"
#include "egomotion/svr_regressor.hpp"
#include "events/sensor_geometry.hpp"

namespace imd {

// One informative cluster at a training sample: where it is, its fitted velocity, and the
// robot's velocity paired with it (averaged over its fit's span when time-aligned).
struct ClusterObservation {
  double x = 0;                  // px
  double y = 0;                  // px
  double vx = 0;                 // px/s
  double vy = 0;                 // px/s
  std::vector<double> velocity;  // the robot's, paired with this cluster
};

// One training sample (paper, Algorithm 2): the robot's velocity and the flow statistics of the
// informative clusters at one velocity sample.
struct TrainingSample {
  std::int64_t t = 0;            // µs, the velocity sample's time
  std::vector<double> velocity;  // the input: joint or gyro velocities
  FlowStatistics statistics;     // the targets
  std::vector<ClusterObservation> clusters;  // what the statistics came from
};

// How the SVR model is trained: the hyper-parameter grids cross-validation searches.
struct TrainingOptions {
  int folds = 5;                                             // k of k-fold cross-validation
  std::vector<double> c_grid = {0.1, 1, 10, 100};            // C
  std::vector<double> gamma_grid = {0.03, 0.1, 0.3, 1, 3};  // on inputs scaled to [−1, 1]
  std::vector<double> nu_grid = {0.25, 0.5, 0.75};          // nu
  std::size_t max_samples = 1500;  // evenly thinned beyond this, to bound training time
  double variance_floor = 1.0;     // (px/s)²
  void validate() const;           // throws std::invalid_argument naming the impossible value
};

// The paper's model (kind "svr"): five nu-SVR regressors with RBF kernels from the robot's
// velocity to the flow's mean and the Cholesky factor of its covariance.
class EgoMotionModel final : public FlowPredictor {
 public:
  // The regressors' targets, in order; each is a libsvm model file NAME.svm in the folder.
  static constexpr std::array<const char*, 5> kTargets = {"mu_vx", "mu_vy", "chol_a", "chol_b", "chol_c"};

  // Cross-validates each regressor over the grids and fits it; throws std::invalid_argument if
  // there are too few samples.
  static EgoMotionModel train(const std::vector<TrainingSample>& samples, const TrainingOptions& options);
  // The same regressors with the image position as two more inputs (kind "svr-position"): the
  // means learn each cluster's velocity from (velocity, u, w), the covariance parameters the
  // sample's scene covariance. Positions are normalised to [−1, 1] by the sensor size.
  static EgoMotionModel train_with_position(const std::vector<TrainingSample>& samples, SensorGeometry geometry,
                                            const TrainingOptions& options);
  // Checks every file against model.json's sizes and checksums, then parses each completely;
  // throws FormatError naming the folder's file that is missing, extra or wrong.
  static EgoMotionModel load(const std::string& folder);
  void save(const std::string& folder) const override;

  // The regressors' prediction for their inputs (with position inputs: the velocity, then u, w).
  FlowPrediction predict(const std::vector<double>& inputs) const;
  // Without position inputs, the prediction everywhere; with them, the quadratic field through
  // the predictions at the 3 x 3 positions u, w ∈ {−1, 0, 1} (least squares) and their mean
  // covariance.
  FlowField field(const std::vector<double>& velocity) const override;
  int input_dimensions() const override { return static_cast<int>(input_min_.size()) - (position_inputs() ? 2 : 0); }
  std::string kind() const override { return position_inputs() ? "svr-position" : "svr"; }
  SensorGeometry sensor() const override { return position_sensor_; }  // 0x0 for the paper's svr
  bool position_inputs() const { return position_sensor_.valid(); }  // kind svr-position
  // Chosen hyper-parameters, cross-validation errors and the training summary.
  const nlohmann::json& report() const override { return report_; }
  // The inputs as the regressors see them (libsvm's scaling of inputs.range).
  std::vector<double> scale_input(const std::vector<double>& velocity) const;
  // A target as its regressor sees it, and back.
  double scale_target(int k, double value) const { return (value - target_mean_[static_cast<std::size_t>(k)]) / target_scale_[static_cast<std::size_t>(k)]; }
  // The inverse of scale_target.
  double unscale_target(int k, double value) const { return value * target_scale_[static_cast<std::size_t>(k)] + target_mean_[static_cast<std::size_t>(k)]; }
  // Regressor k, of kTargets' order.
  const SvrRegressor& regressor(int k) const { return regressors_[static_cast<std::size_t>(k)]; }

  // The five targets of a sample, unscaled: mu_vx, mu_vy and the Cholesky parameters.
  static std::array<double, 5> targets_of(const FlowStatistics& s, double variance_floor);

 private:
  EgoMotionModel() = default;
  std::vector<double> input_min_, input_max_;
  std::array<double, 5> target_mean_{}, target_scale_{};
  std::vector<SvrRegressor> regressors_;
  nlohmann::json report_;
  SensorGeometry position_sensor_;  // valid: positions are inputs, normalised by this size
};

}  // namespace imd
