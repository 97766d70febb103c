// imd track as a user runs it: on a recording (corners found inside, flow scored against the
// simulator's truth) and on a corner-event file; the flow file holds what the summary says.

#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/event_array_format.hpp"
#include "test_support.hpp"

namespace imd {
namespace {

TEST(TrackCli, FlowFromARecordingAndFromItsCornerFile) {
  test::TempDir dir;
  const std::string rec = dir.file("rec"), flow = dir.file("flow.imdflow"), corners = dir.file("corners.imdev");
  ASSERT_EQ(test::run_command(test::imd_binary() + " simulate --quiet --preset test-head-10 --duration 0.6 --out " + rec).exit_code, 0);
  const auto r = test::run_command(test::imd_binary() + " track --json " + rec + " --out " + flow);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_GT(j["flow_events"].get<std::uint64_t>(), 1000u);
  EXPECT_LE(j["flow_events"].get<std::uint64_t>(), j["corner_events"].get<std::uint64_t>());
  EventArrayReader<FlowEvent> reader(flow);
  EXPECT_EQ(reader.count(), j["flow_events"].get<std::uint64_t>());
  // Head at 10°/s: background flow is measured; its median error is reported per preset in the
  // README, here only bounded loosely (the truth is per pixel, the flow per cluster).
  EXPECT_GT(j["truth"]["background_flow_events"].get<std::uint64_t>(), 500u);
  EXPECT_LT(j["truth"]["background_median_relative_error"].get<double>(), 0.5);
  // The same through a corner-event file gives the same flow.
  ASSERT_EQ(test::run_command(test::imd_binary() + " corners --quiet " + rec + "/events.imdev --out " + corners).exit_code, 0);
  const auto f = test::run_command(test::imd_binary() + " track --json " + corners + " --out " + dir.file("flow2.imdflow"));
  ASSERT_EQ(f.exit_code, 0) << f.output;
  EXPECT_EQ(nlohmann::json::parse(f.output)["flow_events"], j["flow_events"]);
}

TEST(TrackCli, RefusesImpossibleParametersAndLeavesNoOutput) {
  test::TempDir dir;
  ASSERT_EQ(test::run_command(test::imd_binary() + " simulate --quiet --preset test-head-10 --duration 0.1 --out " + dir.file("rec")).exit_code, 0);
  const auto r = test::run_command(test::imd_binary() + " track " + dir.file("rec") + " --informative 80 --out " + dir.file("f.imdflow"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("m must be within"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("f.imdflow")));
}

}  // namespace
}  // namespace imd
