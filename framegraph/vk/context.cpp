#include "framegraph/vk/context.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <mutex>

#include "framegraph/vk/check.hpp"
#include "framegraph/vk/program_cache.hpp"

namespace fg::vk {

struct Context::Counts {
  mutable std::mutex mutex;
  ValidationCounts counts;
};

namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

bool has_layer(const char* name) {
  std::uint32_t n = 0;
  vkEnumerateInstanceLayerProperties(&n, nullptr);
  std::vector<VkLayerProperties> layers(n);
  vkEnumerateInstanceLayerProperties(&n, layers.data());
  return std::any_of(layers.begin(), layers.end(), [&](const auto& l) { return std::strcmp(l.layerName, name) == 0; });
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

int device_rank(const VkPhysicalDeviceProperties& p) {
  switch (p.deviceType) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
      return 0;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
      return 1;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
      return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU:
      return 3;
    default:
      return 4;
  }
}

VkInstance create_instance(bool validation, bool& messenger_ok) {
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "framegraph";
  app.pEngineName = "framegraph";
  app.apiVersion = VK_API_VERSION_1_3;
  std::vector<const char*> layers;
  std::vector<const char*> extensions;
  std::uint32_t n = 0;
  vkEnumerateInstanceExtensionProperties(nullptr, &n, nullptr);
  std::vector<VkExtensionProperties> exts(n);
  vkEnumerateInstanceExtensionProperties(nullptr, &n, exts.data());
  messenger_ok = std::any_of(exts.begin(), exts.end(), [](const auto& e) {
    return std::strcmp(e.extensionName, VK_EXT_DEBUG_UTILS_EXTENSION_NAME) == 0;
  });
  if (messenger_ok) extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
  const VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
  VkInstanceCreateInfo ci{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  if (validation) {
    if (!has_layer(kValidationLayer))
      throw Error(
          "validation was asked for but the Khronos validation layer is not installed "
          "(Debian: apt-get install vulkan-validationlayers)");
    layers.push_back(kValidationLayer);
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = enables;
    ci.pNext = &features;
  }
  ci.pApplicationInfo = &app;
  ci.enabledLayerCount = static_cast<std::uint32_t>(layers.size());
  ci.ppEnabledLayerNames = layers.data();
  ci.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
  ci.ppEnabledExtensionNames = extensions.data();
  VkInstance instance = VK_NULL_HANDLE;
  const VkResult r = vkCreateInstance(&ci, nullptr, &instance);
  if (r == VK_ERROR_INCOMPATIBLE_DRIVER)
    throw Error("no Vulkan 1.3 driver found (Debian: apt-get install mesa-vulkan-drivers for lavapipe)");
  check(r, "vkCreateInstance");
  return instance;
}

}  // namespace

std::vector<std::string> Context::list_devices() {
  bool unused = false;
  VkInstance instance = create_instance(false, unused);
  std::uint32_t n = 0;
  vkEnumeratePhysicalDevices(instance, &n, nullptr);
  std::vector<VkPhysicalDevice> devs(n);
  vkEnumeratePhysicalDevices(instance, &n, devs.data());
  std::vector<std::string> names;
  for (auto d : devs) {
    VkPhysicalDeviceProperties p;
    vkGetPhysicalDeviceProperties(d, &p);
    names.emplace_back(p.deviceName);
  }
  vkDestroyInstance(instance, nullptr);
  return names;
}

VKAPI_ATTR VkBool32 VKAPI_CALL Context::on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                   VkDebugUtilsMessageTypeFlagsEXT type,
                                                   const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
  auto* counts = static_cast<Counts*>(user);
  const bool error = severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  const bool warning = severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT;
  const bool validation =
      type & (VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT);
  const char* text = data && data->pMessage ? data->pMessage : "";
  if ((error || warning) && validation) {
    std::lock_guard lock(counts->mutex);
    (error ? counts->counts.errors : counts->counts.warnings)++;
    if (counts->counts.messages.size() < 64) counts->counts.messages.emplace_back(text);
  }
  if (error)
    spdlog::error("vulkan: {}", text);
  else if (warning)
    spdlog::warn("vulkan: {}", text);
  else
    spdlog::debug("vulkan: {}", text);
  return VK_FALSE;
}

Context::Context(const ContextOptions& opts)
    : counts_(std::make_unique<Counts>()), programs_(std::make_unique<ProgramCache>()) {
  validation_ = opts.validation;
  bool messenger_ok = false;
  instance_ = create_instance(opts.validation, messenger_ok);
  try {
    if (messenger_ok) {
      VkDebugUtilsMessengerCreateInfoEXT mi{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
      mi.messageSeverity =
          VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT;
      mi.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                       VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
      mi.pfnUserCallback = &Context::on_message;
      mi.pUserData = counts_.get();
      auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
          vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
      if (create) check(create(instance_, &mi, nullptr, &messenger_), "vkCreateDebugUtilsMessengerEXT");
    }

    std::uint32_t n = 0;
    check(vkEnumeratePhysicalDevices(instance_, &n, nullptr), "vkEnumeratePhysicalDevices");
    std::vector<VkPhysicalDevice> devs(n);
    check(vkEnumeratePhysicalDevices(instance_, &n, devs.data()), "vkEnumeratePhysicalDevices");
    std::string want = opts.device;
    if (want.empty())
      if (const char* env = std::getenv("FG_DEVICE")) want = env;
    std::string names;
    int best_rank = 1 << 30;
    for (auto d : devs) {
      VkPhysicalDeviceProperties p;
      vkGetPhysicalDeviceProperties(d, &p);
      names += std::string(names.empty() ? "" : ", ") + p.deviceName;
      if (p.apiVersion < VK_API_VERSION_1_3) continue;
      // A device without memory is a compiler alone (RADV's null device under RADV_FORCE_FAMILY,
      // which the cost model uses): nothing can run on it.
      VkPhysicalDeviceMemoryProperties mp;
      vkGetPhysicalDeviceMemoryProperties(d, &mp);
      if (mp.memoryHeapCount == 0) continue;
      if (!want.empty() && lower(p.deviceName).find(lower(want)) == std::string::npos) continue;
      const int rank = device_rank(p);
      if (rank < best_rank) {
        best_rank = rank;
        physical_ = d;
      }
    }
    if (!physical_) {
      throw Error(want.empty() ? "no Vulkan 1.3 device found (devices: " + (names.empty() ? "none" : names) + ")"
                               : "no Vulkan 1.3 device matches '" + want + "' (devices: " + names + ")");
    }
    read_device_properties(false);

    vkGetPhysicalDeviceQueueFamilyProperties(physical_, &n, nullptr);
    std::vector<VkQueueFamilyProperties> families(n);
    vkGetPhysicalDeviceQueueFamilyProperties(physical_, &n, families.data());
    bool found = false;
    for (std::uint32_t i = 0; i < n; ++i) {
      if ((families[i].queueFlags & (VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT)) ==
          (VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT)) {
        queue_family_ = i;
        found = true;
        if (opts.enable_gpu_timing && families[i].timestampValidBits > 0)
          timestamp_period_ns_ = static_cast<double>(props_.limits.timestampPeriod);
        break;
      }
    }
    if (!found) throw Error(std::string(props_.deviceName) + " has no queue with graphics and compute");
    // A compute-only family, for the passes a graph puts on the compute queue.
    int compute_family = -1;
    for (std::uint32_t i = 0; i < n && opts.async_compute; ++i)
      if ((families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) && !(families[i].queueFlags & VK_QUEUE_GRAPHICS_BIT)) {
        compute_family = static_cast<int>(i);
        break;
      }

    VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    f12.pNext = &f13;
    VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    f2.pNext = &f12;
    vkGetPhysicalDeviceFeatures2(physical_, &f2);
    if (!f13.synchronization2 || !f13.dynamicRendering)
      throw Error(std::string(props_.deviceName) + " lacks synchronization2 or dynamic rendering");
    VkPhysicalDeviceVulkan13Features e13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    e13.synchronization2 = VK_TRUE;
    e13.dynamicRendering = VK_TRUE;
    e13.maintenance4 = f13.maintenance4;
    VkPhysicalDeviceVulkan12Features e12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    e12.hostQueryReset = f12.hostQueryReset;
    e12.timelineSemaphore = f12.timelineSemaphore;
    timeline_ = f12.timelineSemaphore == VK_TRUE;
    e12.pNext = &e13;
    VkPhysicalDeviceFeatures2 e2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    e2.pNext = &e12;
    e2.features.shaderStorageImageWriteWithoutFormat = f2.features.shaderStorageImageWriteWithoutFormat;
    e2.features.fragmentStoresAndAtomics = f2.features.fragmentStoresAndAtomics;
    e2.features.pipelineStatisticsQuery = f2.features.pipelineStatisticsQuery;
    pipeline_statistics_ = f2.features.pipelineStatisticsQuery == VK_TRUE;
    const float priority = 1.0f;
    VkDeviceQueueCreateInfo qi{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    qi.queueFamilyIndex = queue_family_;
    qi.queueCount = 1;
    qi.pQueuePriorities = &priority;
    VkDeviceQueueCreateInfo queues[2] = {qi, qi};
    if (compute_family >= 0) queues[1].queueFamilyIndex = static_cast<std::uint32_t>(compute_family);
    VkDeviceCreateInfo di{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    di.pNext = &e2;
    di.queueCreateInfoCount = compute_family >= 0 ? 2u : 1u;
    di.pQueueCreateInfos = queues;
    check(vkCreateDevice(physical_, &di, nullptr, &device_), "vkCreateDevice");
    vkGetDeviceQueue(device_, queue_family_, 0, &queue_);
    VkCommandPoolCreateInfo pi{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pi.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pi.queueFamilyIndex = queue_family_;
    check(vkCreateCommandPool(device_, &pi, nullptr, &pool_), "vkCreateCommandPool");
    if (compute_family >= 0) {
      compute_family_ = static_cast<std::uint32_t>(compute_family);
      vkGetDeviceQueue(device_, compute_family_, 0, &compute_queue_);
      pi.queueFamilyIndex = compute_family_;
      check(vkCreateCommandPool(device_, &pi, nullptr, &compute_pool_), "vkCreateCommandPool (compute)");
      spdlog::info("compute queue: family {} of {}", compute_family_, n);
    }
    spdlog::info("vulkan device: {} (validation {})", props_.deviceName, validation_ ? "on" : "off");
  } catch (...) {
    destroy();
    throw;
  }
}

void Context::read_device_properties(bool enable_gpu_timing) {
  VkPhysicalDeviceMaintenance3Properties m3{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_3_PROPERTIES};
  VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
  p2.pNext = &m3;
  vkGetPhysicalDeviceProperties2(physical_, &p2);
  props_ = p2.properties;
  max_allocation_ = m3.maxMemoryAllocationSize;
  vkGetPhysicalDeviceMemoryProperties(physical_, &mem_props_);
  if (enable_gpu_timing) {
    std::uint32_t n = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(physical_, &n, nullptr);
    std::vector<VkQueueFamilyProperties> families(n);
    vkGetPhysicalDeviceQueueFamilyProperties(physical_, &n, families.data());
    if (queue_family_ < n && families[queue_family_].timestampValidBits > 0)
      timestamp_period_ns_ = static_cast<double>(props_.limits.timestampPeriod);
  }
}

Context::Context(const ExternalDevice& ext)
    : counts_(std::make_unique<Counts>()), programs_(std::make_unique<ProgramCache>()) {
  owns_ = false;
  if (!ext.instance || !ext.physical || !ext.device || !ext.queue)
    throw Error("the external device needs its VkInstance, VkPhysicalDevice, VkDevice and VkQueue (one is null)");
  instance_ = ext.instance;
  physical_ = ext.physical;
  device_ = ext.device;
  queue_ = ext.queue;
  queue_family_ = ext.queue_family;
  read_device_properties(ext.enable_gpu_timing);
  const std::string name = props_.deviceName;
  if (props_.apiVersion < VK_API_VERSION_1_3)
    throw Error(name + " is below Vulkan 1.3, which the backend needs");
  std::uint32_t n = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physical_, &n, nullptr);
  std::vector<VkQueueFamilyProperties> families(n);
  vkGetPhysicalDeviceQueueFamilyProperties(physical_, &n, families.data());
  const VkQueueFlags both = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
  if (queue_family_ >= n || (families[queue_family_].queueFlags & both) != both)
    throw Error("queue family " + std::to_string(queue_family_) + " of " + name +
                " does not support both graphics and compute, which the passes record on one queue");
  // What was enabled, from the creation chain and pEnabledFeatures.
  bool sync2 = false, dynamic_rendering = false, write_without_format = false;
  if (ext.enabled_features) write_without_format = ext.enabled_features->shaderStorageImageWriteWithoutFormat;
  for (auto* at = static_cast<const VkBaseInStructure*>(ext.enabled_features_chain); at; at = at->pNext) {
    switch (at->sType) {
      case VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2:
        write_without_format = write_without_format ||
                               reinterpret_cast<const VkPhysicalDeviceFeatures2*>(at)->features.shaderStorageImageWriteWithoutFormat;
        break;
      case VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES: {
        const auto* f = reinterpret_cast<const VkPhysicalDeviceVulkan13Features*>(at);
        sync2 = sync2 || f->synchronization2;
        dynamic_rendering = dynamic_rendering || f->dynamicRendering;
        break;
      }
      case VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SYNCHRONIZATION_2_FEATURES:
        sync2 = sync2 || reinterpret_cast<const VkPhysicalDeviceSynchronization2Features*>(at)->synchronization2;
        break;
      case VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DYNAMIC_RENDERING_FEATURES:
        dynamic_rendering = dynamic_rendering ||
                            reinterpret_cast<const VkPhysicalDeviceDynamicRenderingFeatures*>(at)->dynamicRendering;
        break;
      default:
        break;
    }
  }
  std::string missing;
  if (!sync2) missing += " synchronization2";
  if (!dynamic_rendering) missing += " dynamicRendering";
  if (!write_without_format) missing += " shaderStorageImageWriteWithoutFormat";
  if (!missing.empty())
    throw Error("the external device was created without features the passes need:" + missing +
                " (enable them in vkCreateDevice and list them in ExternalDevice::enabled_features_chain)");
  VkCommandPoolCreateInfo pi{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pi.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  pi.queueFamilyIndex = queue_family_;
  check(vkCreateCommandPool(device_, &pi, nullptr, &pool_), "vkCreateCommandPool");
  spdlog::info("vulkan device: {} (the caller's)", props_.deviceName);
}

Context::~Context() { destroy(); }

void Context::destroy() {
  if (device_) programs_->clear();  // the programs no graph holds go before the device
  if (!owns_) {  // the caller's device: only the pool is ours
    if (device_ && pool_) vkDestroyCommandPool(device_, pool_, nullptr);
    pool_ = VK_NULL_HANDLE;
    device_ = VK_NULL_HANDLE;
    instance_ = VK_NULL_HANDLE;
    return;
  }
  if (device_) {
    vkDeviceWaitIdle(device_);
    if (pool_) vkDestroyCommandPool(device_, pool_, nullptr);
    if (compute_pool_) vkDestroyCommandPool(device_, compute_pool_, nullptr);
    compute_pool_ = VK_NULL_HANDLE;
    compute_queue_ = VK_NULL_HANDLE;
    vkDestroyDevice(device_, nullptr);
    device_ = VK_NULL_HANDLE;
    pool_ = VK_NULL_HANDLE;
  }
  if (messenger_) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(instance_, messenger_, nullptr);
    messenger_ = VK_NULL_HANDLE;
  }
  if (instance_) {
    vkDestroyInstance(instance_, nullptr);
    instance_ = VK_NULL_HANDLE;
  }
}

ValidationCounts Context::validation_counts() const {
  std::lock_guard lock(counts_->mutex);
  return counts_->counts;
}

ValidationCounts Context::close() {
  if (device_) programs_->clear();
  if (device_ && owns_) {
    vkDeviceWaitIdle(device_);
    if (pool_) vkDestroyCommandPool(device_, pool_, nullptr);
    pool_ = VK_NULL_HANDLE;
    vkDestroyDevice(device_, nullptr);  // the layer reports objects left alive here
    device_ = VK_NULL_HANDLE;
  }
  ValidationCounts counts = validation_counts();
  destroy();
  return counts;
}

void Context::reset_validation_counts() {
  std::lock_guard lock(counts_->mutex);
  counts_->counts = {};
}

int Context::find_memory_type(std::uint32_t type_bits, VkMemoryPropertyFlags props) const {
  int fallback = -1;
  for (std::uint32_t i = 0; i < mem_props_.memoryTypeCount; ++i) {
    if (!(type_bits & (1u << i))) continue;
    const auto flags = mem_props_.memoryTypes[i].propertyFlags;
    if (flags == props) return static_cast<int>(i);
    if ((flags & props) == props && fallback < 0) fallback = static_cast<int>(i);
  }
  return fallback;
}

VkCommandBuffer Context::begin_one_time() {
  VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  ai.commandPool = pool_;
  ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  ai.commandBufferCount = 1;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  check(vkAllocateCommandBuffers(device_, &ai, &cmd), "vkAllocateCommandBuffers");
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  check(vkBeginCommandBuffer(cmd, &bi), "vkBeginCommandBuffer");
  return cmd;
}

void Context::end_and_wait(VkCommandBuffer cmd) {
  check(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");
  VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VkFence fence = VK_NULL_HANDLE;
  check(vkCreateFence(device_, &fi, nullptr, &fence), "vkCreateFence");
  Unique<VkFence> owner(fence, [d = device_](VkFence f) { vkDestroyFence(d, f, nullptr); });
  VkCommandBufferSubmitInfo cbi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
  cbi.commandBuffer = cmd;
  VkSubmitInfo2 si{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
  si.commandBufferInfoCount = 1;
  si.pCommandBufferInfos = &cbi;
  check(vkQueueSubmit2(queue_, 1, &si, fence), "vkQueueSubmit2");
  check(vkWaitForFences(device_, 1, &fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
  vkFreeCommandBuffers(device_, pool_, 1, &cmd);
}

}  // namespace fg::vk
