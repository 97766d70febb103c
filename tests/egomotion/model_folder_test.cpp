// A model folder checked as it is loaded: model.json records every other file's size and
// SHA-256 (sha256sum, not imd, is the oracle), a damaged, cut, swapped, emptied, missing or extra
// file is refused by name, and what a checksum would not catch (a file damaged and the record
// rewritten to match) is refused by imd's own parse of libsvm's and svm-scale's files, naming the
// line, before libsvm sees it, so that libsvm prints nothing.

#include "egomotion/model_folder.hpp"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "egomotion/egomotion_model.hpp"
#include "egomotion/flow_predictor.hpp"
#include "test_support.hpp"

namespace imd {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kSvrModelFiles = {"mu_vx.svm", "mu_vy.svm", "chol_a.svm", "chol_b.svm", "chol_c.svm", "inputs.range"};

const EgoMotionModel& svr_model() {
  static const EgoMotionModel model = [] {
    std::vector<TrainingSample> samples;
    for (int i = 0; i < 60; ++i) {
      const double a = i % 7 - 3, b = i % 5 - 2;
      samples.push_back({i, {a, b}, {3 * a - b, 2 * b, 16 + a, 2, 9 + b, 10}, {}});
    }
    TrainingOptions o;
    o.folds = 2;
    o.c_grid = {10};
    o.gamma_grid = {0.3};
    o.nu_grid = {0.5};
    return EgoMotionModel::train(samples, o);
  }();
  return model;
}

nlohmann::json model_json_of(const std::string& folder) { return nlohmann::json::parse(test::read_bytes(folder + "/model.json")); }

// model.json's records rewritten to match the files as they now are: the damage a checksum
// cannot see, left to the parsers.
void reseal_model(const std::string& folder) {
  nlohmann::json j = model_json_of(folder);
  j["files"] = model_file_records(folder, kSvrModelFiles);
  test::write_bytes(folder + "/model.json", j.dump(2));
}

// Replaces the first occurrence of `from` in a file.
void replace_first_in(const std::string& path, const std::string& from, const std::string& to) {
  std::string text = test::read_bytes(path);
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from << " not in " << path;
  test::write_bytes(path, text.replace(at, from.size(), to));
}

// Loading fails with exactly `message`, and libsvm prints nothing.
void expect_load_refused(const std::string& folder, const std::string& message) {
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  std::string error = "(loaded)";
  try {
    load_flow_predictor(folder);
  } catch (const FormatError& e) {
    error = e.what();
  }
  const std::string printed = testing::internal::GetCapturedStderr() + testing::internal::GetCapturedStdout();
  EXPECT_EQ(error, message);
  EXPECT_EQ(printed, "");
}

// What a file changed from `recorded` bytes gets: its size, or where that is the same, its checksum.
std::string damaged(const std::string& path, std::uintmax_t recorded) {
  const std::uintmax_t size = fs::file_size(path);
  if (size == recorded) return path + ": checksum differs from model.json's (damaged or replaced?)";
  return path + ": " + std::to_string(size) + " bytes, model.json says " + std::to_string(recorded) + " (cut, damaged or replaced?)";
}

TEST(ModelFolder, RecordsEveryFilesSizeAndTheChecksumSha256sumPrints) {
  test::TempDir dir;
  const std::string m = dir.file("model");
  svr_model().save(m);
  const nlohmann::json files = model_json_of(m).at("files");
  ASSERT_EQ(files.size(), kSvrModelFiles.size());
  for (const std::string& name : kSvrModelFiles) {
    const auto r = test::run_command("sha256sum " + m + "/" + name);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(files.at(name).at("sha256").get<std::string>(), r.output.substr(0, 64)) << name;
    EXPECT_EQ(files.at(name).at("bytes").get<std::uintmax_t>(), fs::file_size(m + "/" + name)) << name;
  }
  // Undamaged, it loads and predicts what the trained model does, bit for bit.
  const auto loaded = load_flow_predictor(m);
  for (const std::vector<double>& v : {std::vector<double>{1, 2}, {-2.5, 0.5}, {0, 0}}) {
    const FlowPrediction a = svr_model().predict(v), b = loaded->field(v).at(0, 0);
    EXPECT_EQ(a.mu_vx, b.mu_vx);
    EXPECT_EQ(a.mu_vy, b.mu_vy);
    EXPECT_EQ(a.s_vx, b.s_vx);
    EXPECT_EQ(a.s_vxvy, b.s_vxvy);
    EXPECT_EQ(a.s_vy, b.s_vy);
  }
}

TEST(ModelFolder, ADamagedMissingOrExtraFileIsRefusedByName) {
  test::TempDir dir;
  const std::string m = dir.file("model");
  const auto fresh = [&] { svr_model().save(m); };
  const auto bytes = [&](const std::string& name) { return std::to_string(fs::file_size(m + "/" + name)); };
  fresh();
  const std::string vx = test::read_bytes(m + "/mu_vx.svm");
  test::write_bytes(m + "/mu_vx.svm", vx.substr(0, vx.size() / 2));
  expect_load_refused(m, m + "/mu_vx.svm: " + bytes("mu_vx.svm") + " bytes, model.json says " + std::to_string(vx.size()) +
                        " (cut, damaged or replaced?)");
  fresh();
  const std::string sv = test::read_bytes(m + "/mu_vy.svm");
  const std::size_t line = sv.find("\nSV\n") + 4;
  test::write_bytes(m + "/mu_vy.svm", sv.substr(0, line) + "nan" + sv.substr(sv.find(' ', line)));
  expect_load_refused(m, damaged(m + "/mu_vy.svm", sv.size()));
  // The same size, one digit changed: only the checksum sees it.
  fresh();
  std::string digit = test::read_bytes(m + "/chol_a.svm");
  const std::size_t d = digit.find_first_of("123456789", digit.find("\nSV\n"));
  digit[d] = digit[d] == '9' ? '8' : static_cast<char>(digit[d] + 1);
  test::write_bytes(m + "/chol_a.svm", digit);
  expect_load_refused(m, m + "/chol_a.svm: checksum differs from model.json's (damaged or replaced?)");
  fresh();
  fs::rename(m + "/chol_b.svm", m + "/swap");
  fs::rename(m + "/chol_c.svm", m + "/chol_b.svm");
  fs::rename(m + "/swap", m + "/chol_c.svm");
  expect_load_refused(m, damaged(m + "/chol_b.svm", model_json_of(m)["files"]["chol_b.svm"]["bytes"].get<std::uintmax_t>()));
  fresh();
  const std::string range = test::read_bytes(m + "/inputs.range");
  test::write_bytes(m + "/inputs.range", range.substr(0, range.size() - 1));
  expect_load_refused(m, m + "/inputs.range: " + bytes("inputs.range") + " bytes, model.json says " + std::to_string(range.size()) +
                        " (cut, damaged or replaced?)");
  fresh();
  test::write_bytes(m + "/chol_c.svm", "");
  expect_load_refused(m, m + "/chol_c.svm: 0 bytes, model.json says " + std::to_string(model_json_of(m)["files"]["chol_c.svm"]["bytes"].get<std::uintmax_t>()) +
                        " (cut, damaged or replaced?)");
  fresh();
  fs::remove(m + "/mu_vy.svm");
  expect_load_refused(m, m + "/mu_vy.svm: missing (model.json lists it)");
  fresh();
  test::write_bytes(m + "/notes.txt", "trained on Tuesday\n");
  expect_load_refused(m, m + "/notes.txt: not a file of this model (model.json lists mu_vx.svm, mu_vy.svm, chol_a.svm, chol_b.svm, chol_c.svm, inputs.range)");
  fresh();
  replace_first_in(m + "/model.json", "\"kind\": \"svr\"", "\"kind\": null");
  expect_load_refused(m, m + "/model.json: field kind: expected a string, found null");
  fresh();
  replace_first_in(m + "/model.json", "\"support_vectors\": ", "\"support_vectors\": \"many\", \"x\": ");
  expect_load_refused(m, m + "/model.json: field targets[0].support_vectors: expected a whole number >= 0, found string");
}

TEST(ModelFolder, WhatAChecksumCannotSeeImdsOwnParsersRefuseNamingTheLine) {
  test::TempDir dir;
  const std::string m = dir.file("model");
  const auto damage = [&](const std::string& name, const std::string& from, const std::string& to) {
    svr_model().save(m);
    replace_first_in(m + "/" + name, from, to);
    reseal_model(m);
  };
  svr_model().save(m);
  const std::string sv = test::read_bytes(m + "/mu_vx.svm");
  const std::size_t first = sv.find("\nSV\n") + 4;
  const std::string coefficient = sv.substr(first, sv.find(' ', first) - first);  // line 8's
  damage("mu_vx.svm", "\nSV\n" + coefficient, "\nSV\nnan");
  expect_load_refused(m, m + "/mu_vx.svm: line 8: coefficient \"nan\" is not a finite number");
  damage("mu_vx.svm", "\nSV\n" + coefficient, "\nSV\n1e999");
  expect_load_refused(m, m + "/mu_vx.svm: line 8: coefficient \"1e999\" is not a finite number");
  damage("mu_vx.svm", "\nSV\n" + coefficient + " 1:", "\nSV\n" + coefficient + " 9:");
  expect_load_refused(m, m + "/mu_vx.svm: line 8: feature index 9 after 0: expected increasing indices within 1..2 (the model's inputs)");
  damage("mu_vy.svm", "\nrho ", "\nrho inf\nrho_was ");
  expect_load_refused(m, m + "/mu_vy.svm: line 6: rho \"inf\" is not a finite number");
  damage("chol_a.svm", "gamma 0.29999999999999999", "gamma 3");
  expect_load_refused(m, m + "/chol_a.svm: line 3: gamma 3, model.json says 0.300000");
  // Cut after a whole line, so that only the count of support vectors shows it.
  svr_model().save(m);
  std::string cut = test::read_bytes(m + "/chol_b.svm");
  cut.erase(cut.rfind('\n', cut.size() - 2) + 1);
  test::write_bytes(m + "/chol_b.svm", cut);
  reseal_model(m);
  const int total = model_json_of(m)["targets"][3]["support_vectors"].get<int>();
  expect_load_refused(m, m + "/chol_b.svm: line " + std::to_string(total + 7) + ": the file ends after " + std::to_string(total - 1) + " of its " +
                        std::to_string(total) + " support vectors");
  svr_model().save(m);
  test::write_bytes(m + "/chol_c.svm", "");
  reseal_model(m);
  expect_load_refused(m, m + "/chol_c.svm: empty file (0 bytes): expected a libsvm model");
  svr_model().save(m);
  std::string range = test::read_bytes(m + "/inputs.range");
  test::write_bytes(m + "/inputs.range", range.substr(0, range.size() - 1));
  reseal_model(m);
  expect_load_refused(m, m + "/inputs.range: line 4: cut short (no end of line)");
  svr_model().save(m);
  test::write_bytes(m + "/inputs.range", range + "3 0 1\n");
  reseal_model(m);
  expect_load_refused(m, m + "/inputs.range: line 5: more lines than model.json's 2 inputs");
}

}  // namespace
}  // namespace imd
