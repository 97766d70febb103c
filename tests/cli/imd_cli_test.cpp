// The imd command as a user runs it: exit codes, messages, JSON and files left behind.

#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/event_files.hpp"
#include "io/native_format.hpp"
#include "test_support.hpp"

namespace imd {
namespace {

using test::run_command;

TEST(ImdCli, HelpDescribesEverySubcommandAndOption) {
  const auto top = run_command(test::imd_binary() + " --help");
  EXPECT_EQ(top.exit_code, 0);
  for (const char* sub : {"info", "convert", "devices"}) EXPECT_NE(top.output.find(sub), std::string::npos) << sub;
  const auto convert = run_command(test::imd_binary() + " convert --help");
  EXPECT_EQ(convert.exit_code, 0);
  for (const char* opt : {"--from", "--to", "--start", "--end", "--geometry", "--quiet", "--json"})
    EXPECT_NE(convert.output.find(opt), std::string::npos) << opt;
  EXPECT_NE(run_command(test::imd_binary() + " frobnicate").exit_code, 0);
}

TEST(ImdCli, InfoJsonOnTheEvt2Sample) {
  IMD_REQUIRE_DATA();
  const auto r = run_command(test::imd_binary() + " info --json " + test::data_file("prophesee_raw/expelliarmus_evt2_sample.raw"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["format"], "evt2");
  EXPECT_EQ(j["events"], 539481);
  EXPECT_EQ(j["width"], 640);
  EXPECT_EQ(j["height"], 480);
  EXPECT_GT(j["duration_s"].get<double>(), 0.0);
  EXPECT_NEAR(j["mean_rate_mev_per_s"].get<double>(),
              539481 / 1e6 / j["duration_s"].get<double>(), 1e-9);
}

TEST(ImdCli, ConvertCutsATimeRangeAndRoundTripsThroughEveryWriter) {
  IMD_REQUIRE_DATA();
  test::TempDir dir;
  const std::string in = test::data_file("uzh_event_camera_dataset/shapes_rotation/events.txt");
  const EventBuffer all = test::read_reference_events(in, true);
  // Native → text → EVT 2.0 → native keeps every event.
  ASSERT_EQ(run_command(test::imd_binary() + " convert --quiet " + in + " " + dir.file("a.imdev")).exit_code, 0);
  ASSERT_EQ(run_command(test::imd_binary() + " convert --quiet " + dir.file("a.imdev") + " " + dir.file("b.txt")).exit_code, 0);
  ASSERT_EQ(run_command(test::imd_binary() + " convert --quiet " + dir.file("b.txt") + " " + dir.file("c.raw")).exit_code, 0);
  ASSERT_EQ(run_command(test::imd_binary() + " convert --quiet --to native " + dir.file("c.raw") + " " + dir.file("d.bin")).exit_code, 0);
  NativeReader back(dir.file("d.bin"));
  EXPECT_EQ(back.info().geometry, (SensorGeometry{240, 180}));
  EXPECT_EQ(test::read_all(back), all);
  // [1 ms, 3 ms) relative to the first event.
  const auto r = run_command(test::imd_binary() + " convert --json --start 1ms --end 3000us " + in + " " + dir.file("cut.imdev"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EventBuffer expected;
  for (const Event& e : all)
    if (e.t - all.front().t >= 1000 && e.t - all.front().t < 3000) expected.push_back(e);
  NativeReader cut(dir.file("cut.imdev"));
  EXPECT_EQ(test::read_all(cut), expected);
  EXPECT_EQ(nlohmann::json::parse(r.output)["events_written"], expected.size());
}

TEST(ImdCli, BadInputFailsWithTheFileAndPlaceAndLeavesNoOutput) {
  test::TempDir dir;
  const std::string bad = dir.file("bad.txt");
  test::write_bytes(bad, "# geometry 10x10\n1 2 3 1\n2 2 3 1\n3 2 x 1\n");
  const std::string out = dir.file("out.imdev");
  const auto r = run_command(test::imd_binary() + " convert --quiet " + bad + " " + out);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("imd: error: " + bad + ": line 4: expected `t x y p`"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1) << "a temporary file was left";
  const auto missing = run_command(test::imd_binary() + " info /nonexistent.raw");
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.output.find("/nonexistent.raw"), std::string::npos) << missing.output;
  const auto range = run_command(test::imd_binary() + " convert --start 5ms --end 1ms " + bad + " " + out);
  EXPECT_EQ(range.exit_code, 1);
  EXPECT_NE(range.output.find("--end must be after --start"), std::string::npos) << range.output;
  const auto geometry = run_command(test::imd_binary() + " info --geometry 12by4 " + bad);
  EXPECT_EQ(geometry.exit_code, 1);
  EXPECT_NE(geometry.output.find("geometry \"12by4\" is not WIDTHxHEIGHT"), std::string::npos) << geometry.output;
}

}  // namespace
}  // namespace imd
