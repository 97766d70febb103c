// --backend auto: Vulkan on a GPU, the CPU path where the only Vulkan devices are CPU
// implementations (lavapipe) or there is none; the rule on fake device lists, and its choice on
// this machine's devices.

#include "corner_backend.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace imd::vk {
namespace {

DeviceDescription device(const std::string& name, const std::string& type) { return {name, type, 0, "fake"}; }

TEST(CornerBackend, AutoChoosesVulkanOnlyWhereADeviceIsNotACpu) {
  EXPECT_EQ(choose_corner_backend({}).kind, CornerBackendKind::cpu);
  EXPECT_EQ(choose_corner_backend({}).reason, "auto: no Vulkan device");
  const BackendChoice lavapipe = choose_corner_backend({device("llvmpipe (LLVM 15.0.6, 256 bits)", "cpu")});
  EXPECT_EQ(lavapipe.kind, CornerBackendKind::cpu);
  EXPECT_NE(lavapipe.reason.find("llvmpipe"), std::string::npos) << lavapipe.reason;
  for (const char* type : {"discrete", "integrated", "virtual", "other"}) {
    const BackendChoice gpu = choose_corner_backend({device("llvmpipe", "cpu"), device("NVIDIA H100", type)});
    EXPECT_EQ(gpu.kind, CornerBackendKind::vulkan) << type;
    EXPECT_NE(gpu.reason.find("NVIDIA H100"), std::string::npos) << gpu.reason;
  }
  EXPECT_EQ(parse_corner_backend("auto"), CornerBackendKind::automatic);
  EXPECT_THROW(parse_corner_backend("gpu"), std::invalid_argument);
}

TEST(CornerBackend, AutoOnThisMachineFollowsItsDevicesAndNamingABackendForcesIt) {
  IMD_REQUIRE_VULKAN();
  const std::vector<DeviceDescription> devices = VulkanContext::list_devices();
  ASSERT_FALSE(devices.empty());
  bool gpu = false;
  for (const DeviceDescription& d : devices) gpu |= d.type != "cpu";
  const SensorGeometry g{64, 48};
  const CornerBackend automatic = open_corner_backend(CornerBackendKind::automatic, g, {}, 4096, 2);
  EXPECT_EQ(automatic.name == "vulkan", gpu) << automatic.reason;
  if (!gpu) {  // lavapipe, as in CI: the CPU path on the threads asked for
    EXPECT_EQ(automatic.device, "cpu");
    EXPECT_EQ(automatic.threads, 2u);
    EXPECT_NE(automatic.reason.find("no GPU"), std::string::npos) << automatic.reason;
  }
  const CornerBackend forced = open_corner_backend(CornerBackendKind::vulkan, g, {}, 4096, 2);
  EXPECT_EQ(forced.name, "vulkan");
  EXPECT_EQ(forced.reason, "asked for");
  const CornerBackend cpu = open_corner_backend(CornerBackendKind::cpu, g, {}, 4096, 3);
  EXPECT_NE(cpu.name, "vulkan");
  EXPECT_EQ(cpu.threads, 3u);
  // All three give the same scores.
  const EventBuffer events = test::synthetic_events(20000, g, 4);
  std::vector<CornerEvent> a, f, c;
  automatic.detector->process(events, a);
  forced.detector->process(events, f);
  cpu.detector->process(events, c);
  EXPECT_EQ(a, c);
  EXPECT_EQ(f, c);
}

}  // namespace
}  // namespace imd::vk
