// imd corners as a user runs it: every backend writes the same corner events and scores, the
// Vulkan batch and step included, and the JSON summary says what ran.

#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "corner_backend.hpp"
#include "test_support.hpp"

namespace imd {
namespace {

using test::read_bytes;
using test::run_command;

TEST(CornersCli, EveryBackendBatchAndStepWritesTheSameCorners) {
  IMD_REQUIRE_VULKAN();
  test::TempDir dir;
  const std::string imd = test::imd_binary(), rec = dir.file("rec");
  ASSERT_EQ(run_command(imd + " simulate --quiet --preset test-hand-130 --duration 0.06 --out " + rec).exit_code, 0);
  const std::string in = rec + "/events.imdev";
  struct Run {
    std::string name, options;
  };
  const Run runs[] = {{"reference", "--backend reference"},
                      {"cpu", "--backend cpu --threads 1"},
                      {"cpu-3-threads", "--backend cpu --threads 3"},
                      {"auto", ""},
                      {"vulkan", "--backend vulkan"},
                      {"vulkan-small", "--backend vulkan --batch 5000 --step 333"}};
  for (const Run& r : runs) {
    const auto out = run_command(imd + " corners --json " + r.options + " " + in + " --out " + dir.file(r.name + ".imdev") +
                                 " --scores " + dir.file(r.name + ".scores"));
    ASSERT_EQ(out.exit_code, 0) << r.name << ": " << out.output;
    const auto j = nlohmann::json::parse(out.output);
    EXPECT_GT(j["events"].get<std::uint64_t>(), 10000u) << r.name;
    EXPECT_GT(j["corners"].get<std::uint64_t>(), 0u) << r.name;
    EXPECT_GT(j["mev_per_s"].get<double>(), 0.0) << r.name;
    if (r.name == "cpu-3-threads") {
      EXPECT_EQ(j["threads"], 3);
    }
    if (r.name == "auto") {  // the CPU path on lavapipe, Vulkan on a GPU, and why
      EXPECT_EQ(j["backend"], vk::choose_corner_backend().kind == vk::CornerBackendKind::vulkan ? "vulkan" : "cpu");
      EXPECT_EQ(j["backend_reason"], vk::choose_corner_backend().reason);
    }
    if (r.name == "vulkan-small") {
      EXPECT_EQ(j["batch"], 5000);
      EXPECT_EQ(j["step"], 333);
    }
    if (r.name != "reference") {
      EXPECT_EQ(read_bytes(dir.file(r.name + ".imdev")), read_bytes(dir.file("reference.imdev"))) << r.name;
      EXPECT_EQ(read_bytes(dir.file(r.name + ".scores")), read_bytes(dir.file("reference.scores"))) << r.name;
    }
  }
  // A step so short that a batch would need thousands of dispatches is refused, naming it.
  const auto bad = run_command(imd + " corners --backend vulkan --batch 65536 --step 1 " + in + " --out " + dir.file("bad.imdev"));
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.output.find("step of 1 events"), std::string::npos) << bad.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("bad.imdev")));
}

}  // namespace
}  // namespace imd
