// The position-aware ego-motion model: a known linear flow field recovered exactly, robust to
// outliers, its folder round-tripping; and model folders of the paper's kind, including those
// written before model kinds existed, still loading and predicting as before.

#include "egomotion/flow_field_model.hpp"

#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "egomotion/egomotion_model.hpp"
#include "io/format_error.hpp"
#include "test_support.hpp"

namespace imd {
namespace {

constexpr SensorGeometry kSensor{304, 240};

// A rotating pinhole camera's flow (f = 200 px, principal point the centre) for angular
// velocities (wx, wy, wz) in rad/s: quadratic in the position, linear in the velocity.
ImageVelocity rotation_flow(double x, double y, const std::vector<double>& w) {
  const double f = 200, u = x - 152, v = y - 120;
  return {static_cast<float>(u * v / f * w[0] - (f + u * u / f) * w[1] + v * w[2]),
          static_cast<float>((f + v * v / f) * w[0] - u * v / f * w[1] - u * w[2])};
}

std::vector<TrainingSample> rotation_samples(std::uint64_t seed, double outlier_share) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> w(-0.5, 0.5), px(0, 304), py(0, 240), unit(0, 1), wild(-300, 300);
  std::vector<TrainingSample> samples;
  for (int s = 0; s < 200; ++s) {
    TrainingSample sample;
    sample.t = s * 10000;
    sample.velocity = {w(rng), w(rng), w(rng)};
    for (int c = 0; c < 20; ++c) {
      const double x = px(rng), y = py(rng);
      ImageVelocity v = rotation_flow(x, y, sample.velocity);
      if (unit(rng) < outlier_share) v = {static_cast<float>(wild(rng)), static_cast<float>(wild(rng))};
      sample.clusters.push_back({x, y, v.vx, v.vy, sample.velocity});
    }
    samples.push_back(std::move(sample));
  }
  return samples;
}

TEST(FlowFieldModel, RecoversARotationFlowFieldExactly) {
  const FlowFieldModel m = FlowFieldModel::train(rotation_samples(1, 0), kSensor, {});
  const std::vector<TrainingSample> held_out = rotation_samples(2, 0);
  for (const auto& s : held_out)
    for (const auto& c : s.clusters) {
      const FlowPrediction p = m.field(s.velocity).at(c.x, c.y);
      // The training targets are float32: exact to their rounding.
      EXPECT_NEAR(p.mu_vx, c.vx, 1e-3);
      EXPECT_NEAR(p.mu_vy, c.vy, 1e-3);
      EXPECT_GE(p.s_vx, 1.0);  // the variance floor
    }
}

TEST(FlowFieldModel, AFifthOfWildOutliersMovesTheFieldLittle) {
  const FlowFieldModel m = FlowFieldModel::train(rotation_samples(3, 0.2), kSensor, {});
  double worst = 0;
  for (const auto& s : rotation_samples(4, 0))
    for (const auto& c : s.clusters) {
      const FlowPrediction p = m.field(s.velocity).at(c.x, c.y);
      worst = std::max(worst, std::hypot(p.mu_vx - c.vx, p.mu_vy - c.vy));
    }
  EXPECT_LT(worst, 3.0);  // px/s, against flows of up to ~200 px/s and outliers of ±300
}

TEST(FlowFieldModel, FolderRoundTripsAndLoadsByKind) {
  test::TempDir dir;
  const FlowFieldModel m = FlowFieldModel::train(rotation_samples(5, 0.05), kSensor, {});
  m.save(dir.file("field"));
  const std::unique_ptr<FlowPredictor> loaded = load_flow_predictor(dir.file("field"));
  EXPECT_EQ(loaded->kind(), "flow-field");
  EXPECT_EQ(loaded->input_dimensions(), 3);
  for (const auto& s : rotation_samples(6, 0)) {
    const FlowPrediction a = m.field(s.velocity).at(10, 200), b = loaded->field(s.velocity).at(10, 200);
    EXPECT_DOUBLE_EQ(a.mu_vx, b.mu_vx);
    EXPECT_DOUBLE_EQ(a.mu_vy, b.mu_vy);
    EXPECT_DOUBLE_EQ(a.s_vxvy, b.s_vxvy);
  }
  // A damaged file names itself.
  std::ofstream(dir.file("field") + "/model.json") << R"({"format": "imd ego-motion model", "kind": "flow-field", "version": 1})";
  try {
    load_flow_predictor(dir.file("field"));
    FAIL() << "a model.json without coefficients loaded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("field/model.json"), std::string::npos) << e.what();
  }
  EXPECT_THROW(FlowFieldModel::train({}, kSensor, {}), std::invalid_argument);
}

TEST(EgoMotionModel, PositionInputsLearnARotationFieldAndRoundTrip) {
  TrainingOptions o;
  o.folds = 2;
  o.c_grid = {100};
  o.gamma_grid = {0.3};
  o.nu_grid = {0.5};
  o.max_samples = 400;  // evenly thinned from 4,000 rows: enough for a smooth field, fast to fit
  const EgoMotionModel m = EgoMotionModel::train_with_position(rotation_samples(7, 0), kSensor, o);
  EXPECT_EQ(m.kind(), "svr-position");
  EXPECT_EQ(m.input_dimensions(), 3);
  // Held out: the field through the SVRs' 3 x 3 predictions against the true rotation flow.
  double se = 0, ss = 0;
  for (const auto& s : rotation_samples(8, 0))
    for (const auto& c : s.clusters) {
      const FlowPrediction p = m.field(s.velocity).at(c.x, c.y);
      se += (p.mu_vx - c.vx) * (p.mu_vx - c.vx) + (p.mu_vy - c.vy) * (p.mu_vy - c.vy);
      ss += c.vx * c.vx + c.vy * c.vy;
    }
  EXPECT_LT(std::sqrt(se / ss), 0.1);  // relative RMS error
  test::TempDir dir;
  m.save(dir.file("m"));
  const std::unique_ptr<FlowPredictor> loaded = load_flow_predictor(dir.file("m"));
  EXPECT_EQ(loaded->kind(), "svr-position");
  EXPECT_EQ(loaded->input_dimensions(), 3);
  const std::vector<double> v = {0.2, -0.1, 0.3};
  EXPECT_DOUBLE_EQ(loaded->field(v).at(30, 200).mu_vx, m.field(v).at(30, 200).mu_vx);
  EXPECT_DOUBLE_EQ(loaded->field(v).at(30, 200).s_vy, m.field(v).at(30, 200).s_vy);
}

TEST(FlowPredictor, AnSvrFolderFromBeforeChecksumsIsRefusedWithAdviceToRetrain) {
  // Folders written before model.json recorded its files' checksums (nor, earlier, a kind).
  std::vector<TrainingSample> samples;
  for (int i = 0; i < 40; ++i) {
    const double a = i % 7, b = i % 5;
    samples.push_back({i, {a, b}, {3 * a - b, 2 * b, 16 + a, 2, 9 + b, 10}, {}});
  }
  TrainingOptions o;
  o.folds = 2;
  o.c_grid = {10};
  o.gamma_grid = {0.3};
  o.nu_grid = {0.5};
  const EgoMotionModel trained = EgoMotionModel::train(samples, o);
  test::TempDir dir;
  const std::string folder = dir.file("old-model");
  trained.save(folder);
  nlohmann::json j;
  std::ifstream(folder + "/model.json") >> j;
  ASSERT_EQ(j.at("kind"), "svr");
  ASSERT_TRUE(j.contains("files"));
  j.erase("files");
  std::ofstream(folder + "/model.json") << j.dump(2);
  try {
    load_flow_predictor(folder);
    FAIL() << "a model without checksums loaded";
  } catch (const FormatError& e) {
    EXPECT_EQ(std::string(e.what()), folder + "/model.json: no \"files\" with the sizes and checksums of the model's files (written by an imd "
                                              "before models recorded them): retrain it with imd train");
  }
  j.erase("kind");
  std::ofstream(folder + "/model.json") << j.dump(2);
  try {
    load_flow_predictor(folder);
    FAIL() << "a model without a kind loaded";
  } catch (const FormatError& e) {
    EXPECT_EQ(std::string(e.what()), folder + "/model.json: field kind: missing");
  }
  j["kind"] = "quantum";
  std::ofstream(folder + "/model.json") << j.dump(2);
  EXPECT_THROW(load_flow_predictor(folder), FormatError);
}

}  // namespace
}  // namespace imd
