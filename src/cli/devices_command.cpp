// imd devices: the Vulkan devices this machine offers, and the one imd would use.

#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "corner_backend.hpp"
#include "vulkan_context.hpp"

namespace imd::cli {

namespace {

struct DevicesArgs {
  bool json = false;
  bool require = false;
};

void run_devices(const DevicesArgs& a) {
  const auto devices = vk::VulkanContext::list_devices();
  std::string chosen;
  if (!devices.empty()) chosen = vk::VulkanContext().description().name;
  const vk::BackendChoice auto_choice = vk::choose_corner_backend(devices);
  if (a.json) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& d : devices)
      list.push_back({{"name", d.name}, {"type", d.type}, {"driver", d.driver},
                      {"api", std::to_string(VK_API_VERSION_MAJOR(d.api_version)) + "." +
                                  std::to_string(VK_API_VERSION_MINOR(d.api_version))}});
    std::printf("%s\n", nlohmann::json{{"devices", list}, {"chosen", chosen},
                                       {"auto_backend", auto_choice.kind == vk::CornerBackendKind::vulkan ? "vulkan" : "cpu"},
                                       {"auto_reason", auto_choice.reason}}.dump(2).c_str());
  } else {
    for (std::size_t i = 0; i < devices.size(); ++i)
      std::printf("%zu: %s (%s, driver %s)%s\n", i, devices[i].name.c_str(), devices[i].type.c_str(),
                  devices[i].driver.c_str(), devices[i].name == chosen ? "  <- used" : "");
    if (devices.empty()) std::printf("no Vulkan device\n");
    std::printf("--backend auto: %s (%s)\n", auto_choice.kind == vk::CornerBackendKind::vulkan ? "vulkan" : "cpu", auto_choice.reason.c_str());
  }
  if (a.require && devices.empty()) throw std::runtime_error("no Vulkan device found and --require was given");
}

}  // namespace

void add_devices_command(CLI::App& app) {
  auto args = std::make_shared<DevicesArgs>();
  CLI::App* sub = app.add_subcommand("devices", "list the Vulkan devices and the one the GPU stages use");
  sub->add_flag("--json", args->json, "print JSON");
  sub->add_flag("--require", args->require, "fail (exit 1) when there is no Vulkan device");
  sub->callback([args] { run_devices(*args); });
}

}  // namespace imd::cli
