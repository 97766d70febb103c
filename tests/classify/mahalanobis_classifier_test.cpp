// Classification: the distance against a direct computation, labels flipping exactly at T.

#include "classify/mahalanobis_classifier.hpp"
#include "egomotion/egomotion_model.hpp"

#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace imd {
namespace {

TEST(MahalanobisDistance, MatchesTheDirectFormula) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-50, 50), pos(1, 30), corr(-0.9, 0.9);
  for (int i = 0; i < 200; ++i) {
    const double sx = pos(rng), sy = pos(rng), r = corr(rng);
    const FlowPrediction p{u(rng), u(rng), sx * sx, r * sx * sy, sy * sy};
    const double vx = u(rng), vy = u(rng);
    Eigen::Matrix2d s;
    s << p.s_vx, p.s_vxvy, p.s_vxvy, p.s_vy;
    const Eigen::Vector2d d(vx - p.mu_vx, vy - p.mu_vy);
    EXPECT_NEAR(mahalanobis_distance(vx, vy, p), std::sqrt(d.dot(s.inverse() * d)), 1e-9);
  }
}

// A model of constant flow statistics: mean (20, −5), covariance [[16, 6], [6, 9]].
EgoMotionModel constant_model() {
  std::vector<TrainingSample> samples;
  for (int i = 0; i < 40; ++i) samples.push_back({i, {static_cast<double>(i % 7), static_cast<double>(i % 5)}, {20, -5, 16, 6, 9, 10}, {}});
  TrainingOptions o;
  o.folds = 2;
  o.c_grid = {1};
  o.gamma_grid = {1};
  o.nu_grid = {0.5};
  return EgoMotionModel::train(samples, o);
}

TEST(MahalanobisClassifier, PlantedOutliersAreIndependentExactlyBeyondT) {
  const EgoMotionModel model = constant_model();
  MahalanobisClassifier classifier(model, ClassifierOptions::paper());
  std::vector<LabelledEvent> out;
  classifier.process(std::vector<FlowEvent>{{make_event(0, 1, 1, 1), 20, -5, 0, 20}}, out);
  EXPECT_TRUE(std::isinf(out[0].distance));  // no velocity yet: nothing is labelled
  EXPECT_EQ(out[0].independent, 0u);
  classifier.push_velocity({0, {3, 2}});
  const FlowPrediction p = *classifier.prediction(FlowEvent{make_event(1, 1, 1, 1)});
  // Points at Mahalanobis radius r: mu + L·u with L the Cholesky factor and |u| = r.
  Eigen::Matrix2d s;
  s << p.s_vx, p.s_vxvy, p.s_vxvy, p.s_vy;
  const Eigen::Matrix2d l = s.llt().matrixL();
  std::vector<FlowEvent> flow;
  std::vector<double> radii;
  for (const double r : {0.5, 3.99, 4.01, 10.0, 3.0, 4.2})
    for (const double angle : {0.0, 1.0, 2.5, 4.0}) {
      const Eigen::Vector2d v = Eigen::Vector2d(p.mu_vx, p.mu_vy) + l * Eigen::Vector2d(std::cos(angle), std::sin(angle)) * r;
      flow.push_back({make_event(1, 1, 1, 1), static_cast<float>(v.x()), static_cast<float>(v.y()), 0, 20});
      radii.push_back(r);
    }
  out.clear();
  classifier.process(flow, out);
  ASSERT_EQ(out.size(), flow.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_NEAR(out[i].distance, radii[i], 1e-3 * radii[i]);  // float velocities
    EXPECT_EQ(out[i].independent, radii[i] > 4.0 ? 1u : 0u) << radii[i];
    EXPECT_EQ(out[i].flow, flow[i]);
  }
  EXPECT_THROW(MahalanobisClassifier(model, ClassifierOptions{.threshold = -1}), std::invalid_argument);
}

// A model whose mean is the first velocity value along x, covariance 4·I: predictions in closed form.
class FirstValueModel final : public FlowPredictor {
 public:
  FlowField field(const std::vector<double>& v) const override { return FlowField::uniform({v[0], 0, 4, 0, 4}); }
  int input_dimensions() const override { return 1; }
  std::string kind() const override { return "test"; }
  const nlohmann::json& report() const override { return report_; }
  void save(const std::string&) const override {}

 private:
  nlohmann::json report_ = nlohmann::json::object();
};

TEST(MahalanobisClassifier, TimeAlignedPredictionsAverageTheVelocityOverTheFitSpan) {
  const FirstValueModel model;
  MahalanobisClassifier aligned(model, ClassifierOptions{.threshold = 4, .time_aligned = true, .fit_covariance = true, .step_s = 0.001});
  MahalanobisClassifier latest(model, ClassifierOptions::paper());
  for (auto* c : {&aligned, &latest}) {
    c->push_velocity({0, {0}});
    c->push_velocity({100000, {100}});  // a step at 0.1 s
  }
  // Fitted over [50, 150] ms: half at 0, half at 100.
  FlowEvent f{make_event(150000, 10, 10, 1), 50, 0, 1, 20, 0.1f, 5, 1, 12};
  const FlowPrediction p = *aligned.prediction(f);
  EXPECT_DOUBLE_EQ(p.mu_vx, 50);
  EXPECT_DOUBLE_EQ(p.s_vx, 4 + 5);  // the fit's covariance added
  EXPECT_DOUBLE_EQ(p.s_vxvy, 1);
  EXPECT_DOUBLE_EQ(p.s_vy, 4 + 12);
  // The paper's rule: the latest sample, the predicted covariance alone.
  const FlowPrediction q = *latest.prediction(f);
  EXPECT_DOUBLE_EQ(q.mu_vx, 100);
  EXPECT_DOUBLE_EQ(q.s_vx, 4);
  std::vector<LabelledEvent> out;
  aligned.process(std::vector<FlowEvent>{f}, out);
  latest.process(std::vector<FlowEvent>{f}, out);
  EXPECT_EQ(out[0].distance, 0.0f);
  EXPECT_EQ(out[0].independent, 0u);
  EXPECT_FLOAT_EQ(out[1].distance, 25.0f);  // |50 − 100| / 2
  EXPECT_EQ(out[1].independent, 1u);
  // Span ends fall on the step grid: a span of 75 ms ending at 150.4 ms averages [75, 150] ms.
  f.event.t = 150400;
  f.span_s = 0.0754f;
  EXPECT_NEAR(aligned.prediction(f)->mu_vx, 100.0 * 50 / 75, 1e-9);
}

}  // namespace
}  // namespace imd
