// The Vulkan device is required: CI runs on lavapipe, so a missing driver fails here instead of
// letting the GPU tests skip. IMD_ALLOW_NO_VULKAN=1 lets a developer without one run the rest.

#include "vulkan_context.hpp"

#include <cstdlib>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace imd::vk {
namespace {

TEST(VulkanContext, ADeviceExistsAndGetsAComputeQueue) {
  std::vector<DeviceDescription> devices;
  try {
    devices = VulkanContext::list_devices();
  } catch (const std::exception& e) {
    if (test::vulkan_optional()) GTEST_SKIP() << "no Vulkan (" << e.what() << ") and IMD_ALLOW_NO_VULKAN=1";
    FAIL() << e.what();
  }
  if (devices.empty() && test::vulkan_optional()) GTEST_SKIP() << "no Vulkan device and IMD_ALLOW_NO_VULKAN=1";
  ASSERT_FALSE(devices.empty()) << "no Vulkan device: install mesa-vulkan-drivers (lavapipe) or set VK_ICD_FILENAMES";
  VulkanContext context;
  EXPECT_NE(context.device(), VK_NULL_HANDLE);
  EXPECT_NE(context.queue(), VK_NULL_HANDLE);
  EXPECT_FALSE(context.description().name.empty());
  std::printf("Vulkan device: %s (%s)\n", context.description().name.c_str(), context.description().type.c_str());
}

TEST(VulkanContext, RunsCleanUnderTheValidationLayer) {
  IMD_REQUIRE_VULKAN();
  ContextOptions options;
  options.validation = true;
  std::vector<std::string> messages;
  {
    VulkanContext context(options);
    messages = context.validation_messages();
  }
  for (const auto& m : messages) ADD_FAILURE() << "validation: " << m;
}

}  // namespace
}  // namespace imd::vk
