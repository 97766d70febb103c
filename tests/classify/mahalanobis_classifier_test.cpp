// Classification: the distance against a direct computation, labels flipping exactly at T.

#include "classify/mahalanobis_classifier.hpp"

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
  for (int i = 0; i < 40; ++i) samples.push_back({i, {static_cast<double>(i % 7), static_cast<double>(i % 5)}, {20, -5, 16, 6, 9, 10}});
  TrainingOptions o;
  o.folds = 2;
  o.c_grid = {1};
  o.gamma_grid = {1};
  o.nu_grid = {0.5};
  return EgoMotionModel::train(samples, o);
}

TEST(MahalanobisClassifier, PlantedOutliersAreIndependentExactlyBeyondT) {
  const EgoMotionModel model = constant_model();
  MahalanobisClassifier classifier(model, 4.0);
  std::vector<LabelledEvent> out;
  classifier.process(std::vector<FlowEvent>{{make_event(0, 1, 1, 1), 20, -5, 0, 20}}, out);
  EXPECT_TRUE(std::isinf(out[0].distance));  // no velocity yet: nothing is labelled
  EXPECT_EQ(out[0].independent, 0u);
  classifier.set_velocity({3, 2});
  const FlowPrediction p = *classifier.prediction();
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
  EXPECT_THROW(MahalanobisClassifier(model, -1), std::invalid_argument);
}

}  // namespace
}  // namespace imd
