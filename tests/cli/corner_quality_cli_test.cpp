// imd corner-quality on a fresh simulated recording: the corner stage beats chance by far, and
// a folder that is not a simulated recording is refused by name.

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace imd {
namespace {

TEST(CornerQualityCli, CornerEventsSitOnTrueCornersFarMoreOftenThanEventsDo) {
  test::TempDir dir;
  const std::string rec = dir.file("rec");
  ASSERT_EQ(test::run_command(test::imd_binary() + " simulate --quiet --preset test-hand-130 --duration 0.5 --out " + rec).exit_code, 0);
  const auto r = test::run_command(test::imd_binary() + " corner-quality --json " + rec);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_GT(j["corner_events"].get<int>(), 1000);
  // Measured 0.68 against 0.27 at the defaults, and 0.65 of the tracks.
  EXPECT_GT(j["corner_events_near"].get<double>(), 2 * j["events_near"].get<double>());
  EXPECT_GT(j["corner_events_near"].get<double>(), 0.5);
  EXPECT_GT(j["tracks_detected"].get<double>(), 0.5);
  const auto paper = nlohmann::json::parse(test::run_command(test::imd_binary() + " corner-quality --json --preset paper " + rec).output);
  EXPECT_EQ(paper["window_events"], 10);
  EXPECT_LT(paper["corner_events"].get<int>(), j["corner_events"].get<int>());
}

TEST(CornerQualityCli, NamesTheMissingMetaJson) {
  test::TempDir dir;
  std::filesystem::create_directories(dir.file("empty"));
  const auto r = test::run_command(test::imd_binary() + " corner-quality " + dir.file("empty"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("meta.json"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace imd
