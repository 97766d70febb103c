// imd align on simulated recordings whose encoder logs imd simulate --log-offset wrote on a
// clock shifted by a known amount: each shift is recovered, the unshifted recording's estimate
// lies within its stated uncertainty of 0, --time-offset undoes a shift exactly, and a head that
// never moves is refused by name.

#include <cmath>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace imd {
namespace {

// The paper's training protocol sped up: gaze shifts of 0.25-0.35 s with 0.1 s fixations, so that
// 1.5 s hold several starts and stops (the sweeps of the test presets have one constant speed:
// nothing to align with).
std::string simulate_head(const test::TempDir& dir, const std::string& name, const std::string& log_offset) {
  const std::string config = dir.file("fast.json"), rec = dir.file(name);
  std::ofstream(config) << R"({"preset": "train", "head": {"movement_durations_s": [0.25, 0.35], "fixation_s": 0.1}})";
  const auto r = test::run_command(test::imd_binary() + " simulate --quiet --seed 3 --duration 1.5 --config " + config +
                                   " --log-offset=" + log_offset + " --out " + rec);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return rec;
}

nlohmann::json align(const std::string& rec) {
  const auto r = test::run_command(test::imd_binary() + " align --json " + rec);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return nlohmann::json::parse(r.output);
}

TEST(AlignCli, RecoversKnownShiftsOfTheEncoderLog) {
  test::TempDir dir;
  const nlohmann::json base = align(simulate_head(dir, "shift0", "0"));
  EXPECT_EQ(base["velocity_source"], "encoders");
  // The simulator's own events and log share a clock: the estimate's error is its distance from
  // 0, which its uncertainty (one jackknife standard deviation) must cover at two. Measured
  // -5.5 ± 3.9 ms: the event rate is not quite the log's speed (the scene's texture passing by).
  EXPECT_LE(std::abs(base["offset_us"].get<double>()), 2 * base["uncertainty_us"].get<double>()) << base.dump();
  EXPECT_GT(base["peak_correlation"].get<double>(), 0.9);
  // A shift moves the estimate by the shift: the same events, the same log on another clock.
  // Shifts that are no whole number of 2 ms bins check the peak's sub-bin refinement.
  for (const double shift_ms : {-200.0, -37.4, 55.3, 200.0}) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1fms", shift_ms);
    const nlohmann::json j = align(simulate_head(dir, "shift" + std::string(text), text));
    EXPECT_NEAR(j["offset_us"].get<double>() - base["offset_us"].get<double>(), shift_ms * 1000, 1000) << text;
    EXPECT_LE(std::abs(j["offset_us"].get<double>() - shift_ms * 1000), 2 * j["uncertainty_us"].get<double>()) << text;
  }
}

TEST(AlignCli, TimeOffsetUndoesAShiftedLogExactly) {
  test::TempDir dir;
  const std::string plain = simulate_head(dir, "plain", "0"), shifted = simulate_head(dir, "shifted", "-37.4ms");
  const std::string model = dir.file("model");
  const auto t = test::run_command(test::imd_binary() + " train --quiet " + plain + " --out " + model);
  ASSERT_EQ(t.exit_code, 0) << t.output;
  const std::string run = test::imd_binary() + " run --quiet --backend cpu --model " + model;
  ASSERT_EQ(test::run_command(run + " " + plain + " --out " + dir.file("a")).exit_code, 0);
  ASSERT_EQ(test::run_command(run + " " + shifted + " --time-offset=-37.4ms --out " + dir.file("b")).exit_code, 0);
  ASSERT_EQ(test::run_command(run + " " + shifted + " --out " + dir.file("c")).exit_code, 0);
  // The log's samples are the same values at times 37.4 ms later: moved back, every velocity
  // sample is the plain recording's, so the labels are too, byte for byte.
  EXPECT_EQ(test::read_bytes(dir.file("a/labelled.imdlab")), test::read_bytes(dir.file("b/labelled.imdlab")));
  EXPECT_NE(test::read_bytes(dir.file("a/labelled.imdlab")), test::read_bytes(dir.file("c/labelled.imdlab")));
  const auto b = nlohmann::json::parse(std::ifstream(dir.file("b/run.json")));
  EXPECT_EQ(b["time_offset_us"], -37400);
  const auto bad = test::run_command(run + " " + shifted + " --time-offset=soon --out " + dir.file("d"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("signed number"), std::string::npos) << bad.output;
}

TEST(AlignCli, RefusesAHeadThatNeverMoves) {
  test::TempDir dir;
  const std::string config = dir.file("still.json"), rec = dir.file("still");
  std::ofstream(config) << R"({"preset": "train", "head": {"mode": "still"}})";
  ASSERT_EQ(test::run_command(test::imd_binary() + " simulate --quiet --duration 0.5 --config " + config + " --out " + rec).exit_code, 0);
  const auto r = test::run_command(test::imd_binary() + " align " + rec);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("joints.txt: no motion to align with"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace imd
