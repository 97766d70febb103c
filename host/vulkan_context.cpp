#include "vulkan_context.hpp"

#include <algorithm>
#include <cstring>
#if defined(__SANITIZE_ADDRESS__)
#include <dlfcn.h>
#include <link.h>
#endif
#include <stdexcept>

namespace imd::vk {

namespace {

void check(VkResult r, const char* what) {
  if (r != VK_SUCCESS) throw std::runtime_error(std::string("Vulkan: ") + what + " failed (VkResult " + std::to_string(r) + ")");
}

const char* type_name(VkPhysicalDeviceType t) {
  switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "cpu";
    default: return "other";
  }
}

int preference(VkPhysicalDeviceType t) {
  switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 4;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 3;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 1;
    default: return 0;
  }
}

VkInstance create_instance(bool validation) {
  VkApplicationInfo app{};
  app.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
  app.pApplicationName = "imd";
  app.apiVersion = VK_API_VERSION_1_2;
  VkInstanceCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
  info.pApplicationInfo = &app;
  const char* layer = "VK_LAYER_KHRONOS_validation";
  const char* extension = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
  if (validation) {
    info.enabledLayerCount = 1;
    info.ppEnabledLayerNames = &layer;
    info.enabledExtensionCount = 1;
    info.ppEnabledExtensionNames = &extension;
  }
  VkInstance instance = VK_NULL_HANDLE;
  const VkResult r = vkCreateInstance(&info, nullptr, &instance);
  if (r == VK_ERROR_LAYER_NOT_PRESENT)
    throw std::runtime_error("Vulkan: the validation layer is not installed (Debian package vulkan-validationlayers)");
  if (r == VK_ERROR_INCOMPATIBLE_DRIVER)
    throw std::runtime_error("Vulkan: no driver found (install mesa-vulkan-drivers for lavapipe, or a GPU driver)");
  check(r, "vkCreateInstance");
  return instance;
}

#if defined(__SANITIZE_ADDRESS__)
// Under AddressSanitizer only: the loader unloads the drivers at vkDestroyInstance, and what a
// driver allocated once and keeps in its globals (lavapipe's LLVM) then reads as leaked to
// LeakSanitizer at exit. Drivers and layers stay loaded instead (RTLD_NODELETE on the copies
// already loaded), so their globals are still scanned.
void keep_drivers_loaded() {
  dl_iterate_phdr(
      [](dl_phdr_info* info, std::size_t, void*) {
        const char* name = info->dlpi_name;
        if (name && (std::strstr(name, "libvulkan_") || std::strstr(name, "libVkLayer_"))) dlopen(name, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
        return 0;
      },
      nullptr);
}
#else
void keep_drivers_loaded() {}
#endif

std::vector<VkPhysicalDevice> physical_devices(VkInstance instance) {
  std::uint32_t n = 0;
  check(vkEnumeratePhysicalDevices(instance, &n, nullptr), "vkEnumeratePhysicalDevices");
  std::vector<VkPhysicalDevice> devices(n);
  check(vkEnumeratePhysicalDevices(instance, &n, devices.data()), "vkEnumeratePhysicalDevices");
  keep_drivers_loaded();
  return devices;
}

DeviceDescription describe(VkPhysicalDevice d) {
  VkPhysicalDeviceDriverProperties driver{};
  driver.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES;
  VkPhysicalDeviceProperties2 props{};
  props.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2;
  props.pNext = &driver;
  vkGetPhysicalDeviceProperties2(d, &props);
  return {props.properties.deviceName, type_name(props.properties.deviceType), props.properties.apiVersion,
          driver.driverName};
}

VKAPI_ATTR VkBool32 VKAPI_CALL collect_message(VkDebugUtilsMessageSeverityFlagBitsEXT,
                                               VkDebugUtilsMessageTypeFlagsEXT,
                                               const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
  static_cast<std::vector<std::string>*>(user)->emplace_back(data->pMessage ? data->pMessage : "");
  return VK_FALSE;
}

}  // namespace

std::vector<DeviceDescription> VulkanContext::list_devices() {
  VkInstance instance = create_instance(false);
  std::vector<DeviceDescription> out;
  try {
    for (VkPhysicalDevice d : physical_devices(instance)) out.push_back(describe(d));
  } catch (...) {
    vkDestroyInstance(instance, nullptr);
    throw;
  }
  vkDestroyInstance(instance, nullptr);
  return out;
}

VulkanContext::VulkanContext(const ContextOptions& options) {
  instance_ = create_instance(options.validation);
  try {
    if (options.validation) {
      VkDebugUtilsMessengerCreateInfoEXT info{};
      info.sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT;
      info.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
      info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                         VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
      info.pfnUserCallback = collect_message;
      info.pUserData = &messages_;
      const auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
          vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
      if (!create) throw std::runtime_error("Vulkan: VK_EXT_debug_utils is unavailable");
      check(create(instance_, &info, nullptr, &messenger_), "vkCreateDebugUtilsMessengerEXT");
    }
    const auto devices = physical_devices(instance_);
    if (devices.empty())
      throw std::runtime_error("Vulkan: the loader found no device (for lavapipe: install mesa-vulkan-drivers; "
                               "check VK_ICD_FILENAMES)");
    if (options.device_index) {
      if (*options.device_index >= devices.size())
        throw std::runtime_error("Vulkan: device " + std::to_string(*options.device_index) + " requested, " +
                                 std::to_string(devices.size()) + " present");
      physical_ = devices[*options.device_index];
    } else {
      physical_ = *std::max_element(devices.begin(), devices.end(), [](VkPhysicalDevice a, VkPhysicalDevice b) {
        VkPhysicalDeviceProperties pa, pb;
        vkGetPhysicalDeviceProperties(a, &pa);
        vkGetPhysicalDeviceProperties(b, &pb);
        return preference(pa.deviceType) < preference(pb.deviceType);
      });
    }
    description_ = describe(physical_);

    std::uint32_t n = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(physical_, &n, nullptr);
    std::vector<VkQueueFamilyProperties> families(n);
    vkGetPhysicalDeviceQueueFamilyProperties(physical_, &n, families.data());
    const auto it = std::find_if(families.begin(), families.end(),
                                 [](const VkQueueFamilyProperties& f) { return (f.queueFlags & VK_QUEUE_COMPUTE_BIT) != 0; });
    if (it == families.end()) throw std::runtime_error("Vulkan: device " + description_.name + " has no compute queue");
    queue_family_ = static_cast<std::uint32_t>(it - families.begin());

    const float priority = 1.0f;
    VkDeviceQueueCreateInfo queue_info{};
    queue_info.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
    queue_info.queueFamilyIndex = queue_family_;
    queue_info.queueCount = 1;
    queue_info.pQueuePriorities = &priority;
    VkPhysicalDeviceFeatures supported{};
    vkGetPhysicalDeviceFeatures(physical_, &supported);
    if (!supported.shaderInt64)
      throw std::runtime_error("Vulkan: device " + description_.name + " lacks shaderInt64, which the exact corner scores need");
    VkPhysicalDeviceFeatures features{};
    features.shaderInt64 = VK_TRUE;
    VkDeviceCreateInfo device_info{};
    device_info.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
    device_info.queueCreateInfoCount = 1;
    device_info.pQueueCreateInfos = &queue_info;
    device_info.pEnabledFeatures = &features;
    check(vkCreateDevice(physical_, &device_info, nullptr, &device_), "vkCreateDevice");
    vkGetDeviceQueue(device_, queue_family_, 0, &queue_);
  } catch (...) {
    release();
    throw;
  }
}

VulkanContext::VulkanContext(const BorrowedDevice& d)
    : instance_(d.instance), physical_(d.physical_device), device_(d.device), queue_(d.queue), queue_family_(d.queue_family),
      borrowed_(true) {
  if (!instance_ || !physical_ || !device_ || !queue_) throw std::invalid_argument("Vulkan: a borrowed device with a null handle");
  description_ = describe(physical_);
  VkPhysicalDeviceFeatures supported{};
  vkGetPhysicalDeviceFeatures(physical_, &supported);
  if (!supported.shaderInt64)
    throw std::invalid_argument("Vulkan: device " + description_.name + " lacks shaderInt64, which the exact corner scores need");
  std::uint32_t n = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physical_, &n, nullptr);
  std::vector<VkQueueFamilyProperties> families(n);
  vkGetPhysicalDeviceQueueFamilyProperties(physical_, &n, families.data());
  if (queue_family_ >= n || (families[queue_family_].queueFlags & VK_QUEUE_COMPUTE_BIT) == 0)
    throw std::invalid_argument("Vulkan: queue family " + std::to_string(queue_family_) + " of " + description_.name + " has no compute");
}

VulkanContext::~VulkanContext() { release(); }

void VulkanContext::release() {
  if (borrowed_) return;
  if (device_) vkDestroyDevice(device_, nullptr);
  device_ = VK_NULL_HANDLE;
  if (messenger_) {
    const auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(instance_, messenger_, nullptr);
    messenger_ = VK_NULL_HANDLE;
  }
  if (instance_) vkDestroyInstance(instance_, nullptr);
  instance_ = VK_NULL_HANDLE;
}

}  // namespace imd::vk
