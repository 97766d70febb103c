#pragma once
// What the live tests feed the labeller: a training recording and its model, made once per suite
// by the command line, and a 1 s test recording, simulated at its first use (not every test
// needs it).

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace imd::test {

class LiveTestRecordings : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    const std::string imd = imd_binary();
    for (const std::string& c : {imd + " simulate --quiet --preset train --duration 1 --out " + dir_->file("train"),
                                 imd + " train --quiet " + dir_->file("train") + " --out " + dir_->file("model")}) {
      const auto r = run_command(c);
      ASSERT_EQ(r.exit_code, 0) << c << "\n" << r.output;
    }
  }
  static std::string recording() {
    const std::string rec = dir_->file("test");
    if (!std::filesystem::exists(rec + "/joints.txt")) {
      const auto r = run_command(imd_binary() + " simulate --quiet --preset test-hand-130 --duration 1 --out " + rec);
      EXPECT_EQ(r.exit_code, 0) << r.output;
    }
    return rec;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static inline TempDir* dir_ = nullptr;
};

}  // namespace imd::test
