// imd align on simulated recordings whose encoder logs are on a clock shifted by a known amount
// (imd simulate --log-offset, or joints.txt rewritten): each shift is recovered, the unshifted
// recording's estimate lies within its stated uncertainty of 0, --time-offset undoes a shift
// exactly, a head that never moves is refused by name; and a known shift of the real
// rotation-ball clip's gyro log.

#include <cmath>
#include <utility>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace imd {
namespace {

// The paper's training protocol sped up: gaze shifts of 0.25-0.35 s with 0.1 s fixations, so that
// 1.5 s hold several starts and stops (the sweeps of the test presets have one constant speed:
// nothing to align with). Made once for the suite: unshifted, and by imd simulate --log-offset
// 37.4 ms early; the other shifts are joints.txt rewritten here beside the same events.
class AlignCli : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir;
    const std::string config = dir_->file("fast.json");
    std::ofstream(config) << R"({"preset": "train", "head": {"movement_durations_s": [0.25, 0.35], "fixation_s": 0.1}})";
    for (const char* shift : {"0", "-37.4ms"}) {
      const auto r = test::run_command(test::imd_binary() + " simulate --quiet --seed 3 --duration 1.5 --config " + config +
                                       " --log-offset=" + shift + " --out " + recording(shift));
      ASSERT_EQ(r.exit_code, 0) << r.output;
    }
    for (const auto& [shift, us] : {std::pair{"-200ms", -200000LL}, {"55.3ms", 55300LL}, {"200ms", 200000LL}}) {
      std::filesystem::create_directories(recording(shift));
      std::filesystem::create_symlink(recording("0") + "/events.imdev", recording(shift) + "/events.imdev");
      std::ifstream in(recording("0") + "/joints.txt");
      std::ofstream out(recording(shift) + "/joints.txt");
      std::string line;
      while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        const std::size_t space = line.find(' ');
        out << std::stoll(line.substr(0, space)) - us << line.substr(space) << '\n';
      }
    }
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string recording(const std::string& shift) { return dir_->file("shift" + shift); }
  static test::TempDir* dir_;
};
test::TempDir* AlignCli::dir_ = nullptr;

nlohmann::json align(const std::string& rec) {
  const auto r = test::run_command(test::imd_binary() + " align --json " + rec);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return nlohmann::json::parse(r.output);
}

// ctest runs each test in its own process, each making the suite's recordings: two tests, not more.
TEST_F(AlignCli, LogOffsetShiftsOnlyTheLogAndAlignRecoversEachShift) {
  // The same events and values; each log time 37.4 ms later; meta.json says so, and only then.
  EXPECT_EQ(test::read_bytes(recording("0") + "/events.imdev"), test::read_bytes(recording("-37.4ms") + "/events.imdev"));
  std::ifstream plain(recording("0") + "/joints.txt"), shifted(recording("-37.4ms") + "/joints.txt");
  std::string a, b;
  int lines = 0;
  while (std::getline(plain, a) && std::getline(shifted, b)) {
    if (a[0] == '#') continue;
    const std::size_t sa = a.find(' '), sb = b.find(' ');
    EXPECT_EQ(std::stoll(b.substr(0, sb)), std::stoll(a.substr(0, sa)) + 37400) << a << " / " << b;
    EXPECT_EQ(a.substr(sa), b.substr(sb));
    ++lines;
  }
  EXPECT_EQ(lines, 151);  // 100 Hz over 1.5 s, both ends
  const auto meta = nlohmann::json::parse(std::ifstream(recording("-37.4ms") + "/meta.json"));
  EXPECT_EQ(meta["config"]["logs"]["offset_us"], -37400);
  EXPECT_FALSE(nlohmann::json::parse(std::ifstream(recording("0") + "/meta.json"))["config"].contains("logs"));
  const nlohmann::json base = align(recording("0"));
  EXPECT_EQ(base["velocity_source"], "encoders");
  // The simulator's own events and log share a clock: the estimate's error is its distance from
  // 0, which its uncertainty (one jackknife standard deviation) must cover at two. Measured
  // -3.1 ± 3.0 ms: the event rate follows the scene's texture passing by as well as the speed.
  EXPECT_LE(std::abs(base["offset_us"].get<double>()), 2 * base["uncertainty_us"].get<double>()) << base.dump();
  EXPECT_GT(base["peak_correlation"].get<double>(), 0.9);
  // A shift moves the estimate by the shift: the same events, the same log on another clock.
  // Shifts that are no whole number of 2 ms bins check the peak's sub-bin refinement.
  for (const auto& [shift, ms] : {std::pair{"-200ms", -200.0}, {"-37.4ms", -37.4}, {"55.3ms", 55.3}, {"200ms", 200.0}}) {
    const nlohmann::json j = align(recording(shift));
    EXPECT_NEAR(j["offset_us"].get<double>() - base["offset_us"].get<double>(), ms * 1000, 1000) << shift;
    EXPECT_LE(std::abs(j["offset_us"].get<double>() - ms * 1000), 2 * j["uncertainty_us"].get<double>()) << shift;
  }
}

TEST_F(AlignCli, TimeOffsetUndoesAShiftedLogExactly) {
  const std::string plain = recording("0"), shifted = recording("-37.4ms"), model = dir_->file("model");
  const auto t = test::run_command(test::imd_binary() + " train --quiet " + plain + " --out " + model);
  ASSERT_EQ(t.exit_code, 0) << t.output;
  const std::string run = test::imd_binary() + " run --quiet --backend cpu --model " + model;
  ASSERT_EQ(test::run_command(run + " " + plain + " --out " + dir_->file("a")).exit_code, 0);
  ASSERT_EQ(test::run_command(run + " " + shifted + " --time-offset=-37.4ms --out " + dir_->file("b")).exit_code, 0);
  ASSERT_EQ(test::run_command(run + " " + shifted + " --out " + dir_->file("c")).exit_code, 0);
  // The log's samples are the same values at times 37.4 ms later: moved back, every velocity
  // sample is the plain recording's, so the labels are too, byte for byte.
  EXPECT_EQ(test::read_bytes(dir_->file("a/labelled.imdlab")), test::read_bytes(dir_->file("b/labelled.imdlab")));
  EXPECT_NE(test::read_bytes(dir_->file("a/labelled.imdlab")), test::read_bytes(dir_->file("c/labelled.imdlab")));
  const auto b = nlohmann::json::parse(std::ifstream(dir_->file("b/run.json")));
  EXPECT_EQ(b["time_offset_us"], -37400);
  const auto bad = test::run_command(run + " " + shifted + " --time-offset=soon --out " + dir_->file("d"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("signed number"), std::string::npos) << bad.output;
}

TEST(AlignCliRefusal, RefusesAHeadThatNeverMoves) {
  test::TempDir dir;
  const std::string config = dir.file("still.json"), rec = dir.file("still");
  std::ofstream(config) << R"({"preset": "train", "head": {"mode": "still"}})";
  ASSERT_EQ(test::run_command(test::imd_binary() + " simulate --quiet --duration 0.5 --config " + config + " --out " + rec).exit_code, 0);
  const auto r = test::run_command(test::imd_binary() + " align " + rec);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("joints.txt: no motion to align with"), std::string::npos) << r.output;
}

// The real rotation-ball clip: gyro.txt's second column is on the events' clock (the data's
// README), and a copy of it 20 ms early must read 20 ms more. Its slowing turn is a trend the
// whole 0.48 s long, which without --highpass makes the peak depend on the stretch: refused.
TEST(AlignCliRealData, RecoversAShiftOfTheRotationBallsGyroLog) {
  IMD_REQUIRE_DATA();
  const std::string clip = test::data_dir() + "/jstr_davis346_rotation_ball";
  const auto plain = test::run_command(test::imd_binary() + " align " + clip);
  EXPECT_EQ(plain.exit_code, 1);
  EXPECT_NE(plain.output.find("unstable"), std::string::npos) << plain.output;
  test::TempDir dir;
  const std::string shifted = dir.file("shifted");
  std::filesystem::create_directories(shifted);
  std::filesystem::create_symlink(clip + "/events.txt", shifted + "/events.txt");
  std::ifstream in(clip + "/gyro.txt");
  std::ofstream out(shifted + "/gyro.txt");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    long long unix_us = 0, event_us = 0;
    double gx = 0, gy = 0, gz = 0;
    fields >> unix_us >> event_us >> gx >> gy >> gz;
    out << unix_us << ' ' << event_us - 20000 << ' ' << gx << ' ' << gy << ' ' << gz << '\n';
  }
  out.close();
  const auto base = nlohmann::json::parse(test::run_command(test::imd_binary() + " align --json --highpass 100ms " + clip).output);
  const auto moved = nlohmann::json::parse(test::run_command(test::imd_binary() + " align --json --highpass 100ms " + shifted).output);
  EXPECT_EQ(base["refusal"], "");
  EXPECT_NEAR(moved["offset_us"].get<double>() - base["offset_us"].get<double>(), 20000, 1000);
  // Measured +6.8 ± 4.4 ms; the README's clock is an inference from the files' pairing, so only
  // a loose bound here.
  EXPECT_LT(std::abs(base["offset_us"].get<double>()), 15000) << base.dump();
}

}  // namespace
}  // namespace imd
