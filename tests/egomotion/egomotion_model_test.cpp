// The ego-motion model on flow statistics that are known functions of the velocity: held-out
// predictions, libsvm's own tools as an oracle, positive definite covariances, the folder.

#include "egomotion/egomotion_model.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace imd {
namespace {

FlowStatistics truth(const std::vector<double>& v) {
  FlowStatistics s;
  s.mu_vx = 3 * v[0] - 2 * v[1];
  s.mu_vy = 0.5 * v[0] + 4 * v[1] + 0.1 * v[0] * v[1];
  s.s_vx = 25 + 1.5 * v[0] + 0.1 * v[0] * v[0];
  s.s_vy = 16 + 0.1 * v[1] * v[1] - 0.5 * v[0];
  s.s_vxvy = 0.3 * std::sqrt(s.s_vx * s.s_vy);
  s.clusters = 10;
  return s;
}

// Velocities uniform in [−range, range]²; held-out ones stay inside the training range.
std::vector<TrainingSample> samples(int n, std::uint64_t seed, double range = 10) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-range, range);
  std::vector<TrainingSample> out;
  for (int i = 0; i < n; ++i) {
    std::vector<double> v = {u(rng), u(rng)};
    out.push_back({i * 10000, v, truth(v), {}});
  }
  return out;
}

TrainingOptions small_grid() {
  TrainingOptions o;
  o.folds = 3;
  o.c_grid = {10, 100};
  o.gamma_grid = {1, 3};
  o.nu_grid = {0.5};
  return o;
}

// Each test runs in a process of its own: the accuracy test trains over a grid, the others on
// one grid point, which is all they need.
const EgoMotionModel& accurate() {
  static const EgoMotionModel model = EgoMotionModel::train(samples(300, 1), small_grid());
  return model;
}

const EgoMotionModel& trained() {
  static const EgoMotionModel model = [] {
    TrainingOptions o;
    o.folds = 2;
    o.c_grid = {10};
    o.gamma_grid = {1};
    o.nu_grid = {0.5};
    return EgoMotionModel::train(samples(300, 1), o);
  }();
  return model;
}

TEST(EgoMotionModel, PredictsHeldOutFlowStatisticsWithinFivePercent) {
  const auto held_out = samples(100, 2, 8);
  double se_x = 0, se_y = 0, ss_x = 0, ss_y = 0;
  for (const auto& s : held_out) {
    const FlowPrediction p = accurate().predict(s.velocity);
    se_x += std::pow(p.mu_vx - s.statistics.mu_vx, 2), ss_x += std::pow(s.statistics.mu_vx, 2);
    se_y += std::pow(p.mu_vy - s.statistics.mu_vy, 2), ss_y += std::pow(s.statistics.mu_vy, 2);
    EXPECT_NEAR(p.s_vx, s.statistics.s_vx, 0.05 * s.statistics.s_vx);
    EXPECT_NEAR(p.s_vy, s.statistics.s_vy, 0.05 * s.statistics.s_vy);
    EXPECT_NEAR(p.s_vxvy, s.statistics.s_vxvy, 0.05 * std::sqrt(s.statistics.s_vx * s.statistics.s_vy));
  }
  // The means' RMS error against the means' RMS size.
  EXPECT_LT(std::sqrt(se_x / ss_x), 0.05);
  EXPECT_LT(std::sqrt(se_y / ss_y), 0.05);
  // The report names what cross-validation chose, from the grid.
  for (const auto& t : accurate().report()["targets"]) {
    EXPECT_TRUE(t["c"] == 10.0 || t["c"] == 100.0);
    EXPECT_GT(t["cv_rmse"].get<double>(), 0);
  }
}

TEST(EgoMotionModel, CovariancesArePositiveDefiniteEverywhere) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> far(-100, 100);
  for (int i = 0; i < 500; ++i) {
    const FlowPrediction p = trained().predict({far(rng), far(rng)});
    EXPECT_GT(p.s_vx, 0);
    EXPECT_GT(p.s_vy, 0);
    EXPECT_GT(p.s_vx * p.s_vy - p.s_vxvy * p.s_vxvy, 0);
  }
}

// libsvm's command-line tools, given the same scaled data and the chosen (C, gamma, nu), must
// predict what the model's regressors predict; and svm-predict must read the model's files.
TEST(EgoMotionModel, LibsvmsOwnToolsAgree) {
  test::TempDir dir;
  const auto train = samples(300, 1), test_set = samples(30, 4);
  trained().save(dir.file("model"));
  const auto write = [&](const std::string& path, const std::vector<TrainingSample>& s, int k) {
    std::FILE* f = std::fopen(path.c_str(), "w");
    for (const auto& x : s) {
      const double y = trained().scale_target(k, EgoMotionModel::targets_of(x.statistics, 1.0)[static_cast<std::size_t>(k)]);
      std::fprintf(f, "%.17g", y);
      const auto scaled = trained().scale_input(x.velocity);
      for (std::size_t d = 0; d < scaled.size(); ++d) std::fprintf(f, " %zu:%.17g", d + 1, scaled[d]);
      std::fprintf(f, "\n");
    }
    std::fclose(f);
  };
  for (int k = 0; k < 5; ++k) {
    const auto& t = trained().report()["targets"][static_cast<std::size_t>(k)];
    write(dir.file("train.txt"), train, k);
    write(dir.file("test.txt"), test_set, k);
    char options[160];
    std::snprintf(options, sizeof options, "-s 4 -t 2 -c %.17g -g %.17g -n %.17g -q", t["c"].get<double>(), t["gamma"].get<double>(),
                  t["nu"].get<double>());
    ASSERT_EQ(test::run_command("svm-train " + std::string(options) + " " + dir.file("train.txt") + " " + dir.file("oracle.svm")).exit_code, 0);
    ASSERT_EQ(test::run_command("svm-predict -q " + dir.file("test.txt") + " " + dir.file("oracle.svm") + " " + dir.file("oracle.out")).exit_code, 0);
    const std::string ours = dir.file("model") + "/" + EgoMotionModel::kTargets[static_cast<std::size_t>(k)] + ".svm";
    ASSERT_EQ(test::run_command("svm-predict -q " + dir.file("test.txt") + " " + ours + " " + dir.file("ours.out")).exit_code, 0);
    std::ifstream oracle(dir.file("oracle.out")), from_file(dir.file("ours.out"));
    for (const auto& x : test_set) {
      double a = 0, b = 0;
      ASSERT_TRUE(oracle >> a);
      ASSERT_TRUE(from_file >> b);
      const double mine = trained().regressor(k).predict(trained().scale_input(x.velocity));
      EXPECT_NEAR(mine, a, 1e-6 * (1 + std::abs(a))) << EgoMotionModel::kTargets[static_cast<std::size_t>(k)];
      EXPECT_NEAR(mine, b, 1e-9 * (1 + std::abs(b)));
    }
  }
}

TEST(EgoMotionModel, TheFolderRoundTripsAndNamesWhatIsWrong) {
  test::TempDir dir;
  const std::string folder = dir.file("model");
  trained().save(folder);
  const EgoMotionModel loaded = EgoMotionModel::load(folder);
  for (const auto& s : samples(20, 5)) {
    const FlowPrediction a = trained().predict(s.velocity), b = loaded.predict(s.velocity);
    EXPECT_DOUBLE_EQ(a.mu_vx, b.mu_vx);
    EXPECT_DOUBLE_EQ(a.s_vxvy, b.s_vxvy);
  }
  EXPECT_THROW(loaded.predict({1, 2, 3}), std::invalid_argument);
  const auto fails_naming = [&](const std::string& what) {
    try {
      EgoMotionModel::load(folder);
      ADD_FAILURE() << "loaded a broken model; expected an error naming " << what;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  std::filesystem::remove(folder + "/chol_b.svm");
  fails_naming("chol_b.svm");
  trained().save(folder);  // over the broken one
  std::ofstream(folder + "/inputs.range") << "x\n-1 1\n1 0 1\n";
  fails_naming("inputs.range");
  trained().save(folder);
  std::ofstream(folder + "/model.json") << "{\"format\": \"something else\"}";
  fails_naming("model.json");
  std::ofstream(folder + "/mu_vx.svm") << "not a model";
  EXPECT_THROW(EgoMotionModel::load(dir.file("nothing")), std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(folder + ".partial"));
}

TEST(EgoMotionModel, RefusesTooFewSamplesAndImpossibleGrids) {
  EXPECT_THROW(EgoMotionModel::train(samples(5, 1), small_grid()), std::invalid_argument);
  TrainingOptions bad = small_grid();
  bad.nu_grid = {1.5};
  EXPECT_THROW(EgoMotionModel::train(samples(100, 1), bad), std::invalid_argument);
}

TEST(FlowStatistics, TheCholeskyParametersGiveBackTheCovariance) {
  const auto l = covariance_to_cholesky(16, -6, 9, 1e-6);
  const auto s = cholesky_to_covariance(l);
  EXPECT_NEAR(s[0], 16, 1e-9);
  EXPECT_NEAR(s[1], -6, 1e-9);
  EXPECT_NEAR(s[2], 9, 1e-9);
  const auto floored = cholesky_to_covariance(covariance_to_cholesky(0, 0, 0, 1.0));  // identical velocities
  EXPECT_DOUBLE_EQ(floored[0], 1.0);
  EXPECT_DOUBLE_EQ(floored[2], 1.0);
}

TEST(FlowStatistics, NeedEnoughInformativeClustersAndHalfOfTheActive) {
  std::vector<CornerTracker::Cluster> active(10);
  for (int i = 0; i < 5; ++i) active[static_cast<std::size_t>(i)].velocity = ImageVelocity{static_cast<float>(i), 2};
  const auto s = scene_statistics(active, 5);  // 5 of 10: exactly half
  ASSERT_TRUE(s);
  EXPECT_DOUBLE_EQ(s->mu_vx, 2);
  EXPECT_DOUBLE_EQ(s->s_vx, 2);  // population variance of 0..4
  EXPECT_DOUBLE_EQ(s->s_vy, 0);
  EXPECT_FALSE(scene_statistics(active, 6));
  active.resize(11);
  EXPECT_FALSE(scene_statistics(active, 5));  // 5 of 11: less than half
}

}  // namespace
}  // namespace imd
