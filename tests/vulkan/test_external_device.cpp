// The backend on a device it does not own: the test creates its own instance (with the validation
// layer and a messenger of its own), physical device choice, device and queue, with no help from
// vk::Context, hands them over as a vk::ExternalDevice, renders a graph of the built-in passes on
// them, and destroys them itself afterwards. Devices created without what the passes need are
// refused with an error naming the missing feature.
#include <gtest/gtest.h>

#include <cstring>
#include <mutex>
#include <string>
#include <vector>

#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/scene/runtime.hpp"
#include "framegraph/vk/check.hpp"
#include "framegraph/vk/runner.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"
#include "passes/vk_builtin.hpp"

namespace fg {
namespace {
namespace external_device_test {

struct Messages {
  std::mutex mutex;
  std::vector<std::string> errors;
};

VKAPI_ATTR VkBool32 VKAPI_CALL count_errors(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                            VkDebugUtilsMessageTypeFlagsEXT, const VkDebugUtilsMessengerCallbackDataEXT* data,
                                            void* user) {
  if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) {
    auto* m = static_cast<Messages*>(user);
    std::lock_guard lock(m->mutex);
    m->errors.emplace_back(data && data->pMessageIdName ? data->pMessageIdName : "?");
    if (data && data->pMessage) m->errors.back() += std::string(": ") + data->pMessage;
  }
  return VK_FALSE;
}

// What an engine makes for itself: an instance with validation, a device with the features it
// chose, one graphics+compute queue.
struct EngineDevice {
  VkInstance instance = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
  VkPhysicalDevice physical = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  VkQueue queue = VK_NULL_HANDLE;
  std::uint32_t family = 0;
  Messages messages;
  VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};

  EngineDevice(bool dynamic_rendering, bool write_without_format) {
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "engine";
    app.apiVersion = VK_API_VERSION_1_3;
    const char* layer = "VK_LAYER_KHRONOS_validation";
    const char* ext = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
    VkInstanceCreateInfo ci{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    ci.pApplicationInfo = &app;
    ci.enabledLayerCount = 1;
    ci.ppEnabledLayerNames = &layer;
    ci.enabledExtensionCount = 1;
    ci.ppEnabledExtensionNames = &ext;
    vk::check(vkCreateInstance(&ci, nullptr, &instance), "vkCreateInstance");
    VkDebugUtilsMessengerCreateInfoEXT mi{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    mi.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    mi.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT;
    mi.pfnUserCallback = &count_errors;
    mi.pUserData = &messages;
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance, "vkCreateDebugUtilsMessengerEXT"));
    vk::check(create(instance, &mi, nullptr, &messenger), "vkCreateDebugUtilsMessengerEXT");
    std::uint32_t n = 1;
    VkResult r = vkEnumeratePhysicalDevices(instance, &n, &physical);
    if (r != VK_SUCCESS && r != VK_INCOMPLETE) vk::check(r, "vkEnumeratePhysicalDevices");
    vkGetPhysicalDeviceQueueFamilyProperties(physical, &n, nullptr);
    std::vector<VkQueueFamilyProperties> families(n);
    vkGetPhysicalDeviceQueueFamilyProperties(physical, &n, families.data());
    for (std::uint32_t i = 0; i < n; ++i)
      if ((families[i].queueFlags & (VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT)) ==
          (VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT)) {
        family = i;
        break;
      }
    f13.synchronization2 = VK_TRUE;
    f13.dynamicRendering = dynamic_rendering;
    f2.pNext = &f13;
    f2.features.shaderStorageImageWriteWithoutFormat = write_without_format;
    f2.features.fragmentStoresAndAtomics = VK_TRUE;
    const float priority = 1.0f;
    VkDeviceQueueCreateInfo qi{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    qi.queueFamilyIndex = family;
    qi.queueCount = 1;
    qi.pQueuePriorities = &priority;
    VkDeviceCreateInfo di{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    di.pNext = &f2;
    di.queueCreateInfoCount = 1;
    di.pQueueCreateInfos = &qi;
    vk::check(vkCreateDevice(physical, &di, nullptr, &device), "vkCreateDevice");
    vkGetDeviceQueue(device, family, 0, &queue);
  }
  ~EngineDevice() {
    if (device) vkDestroyDevice(device, nullptr);  // the layer reports anything the context left
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT"));
    if (messenger) destroy(instance, messenger, nullptr);
    vkDestroyInstance(instance, nullptr);
  }
  vk::ExternalDevice handed_over() const {
    vk::ExternalDevice e;
    e.instance = instance;
    e.physical = physical;
    e.device = device;
    e.queue = queue;
    e.queue_family = family;
    e.enabled_features_chain = &f2;
    return e;
  }
  std::vector<std::string> errors() {
    std::lock_guard lock(messages.mutex);
    return messages.errors;
  }
};

TEST(VkExternalDevice, RendersTheBuiltInPassesOnTheCallersDeviceAndLeavesItToTheCaller) {
  EngineDevice engine(true, true);
  {
    vk::Context ctx(engine.handed_over());
    EXPECT_FALSE(ctx.owns_device());
    EXPECT_EQ(ctx.device(), engine.device);
    EXPECT_EQ(ctx.queue(), engine.queue);
    Diagnostics d;
    const Registry reg = passes::builtin_registry();
    auto graph = yaml::load_graph_file(std::string(FG_SOURCE_DIR) + "/graphs/taa_only.yaml", reg, d);
    ASSERT_TRUE(graph.has_value()) << d.format();
    scene::Runtime rt;
    rt.scene = *scene::make_builtin_scene("room", d);
    rt.path = *scene::camera_path("rotating", rt.scene, d);
    vk::GpuGraphOptions o;
    o.compile.output_size = {48, 32};
    o.runtime = &rt;
    vk::GpuGraph gpu(ctx, *graph, passes::builtin_pass_library(), o, d);
    ASSERT_TRUE(gpu.ok()) << d.format();
    vk::Runner run(ctx);
    for (std::uint64_t f = 0; f < 3; ++f) run.run_frame(gpu, f);
    const auto ldr = gpu.read("ldr", 2);
    ASSERT_TRUE(ldr.has_value());
    std::uint64_t sum = 0;
    for (std::size_t i = 0; i < ldr->bytes.size(); ++i)
      if (i % 4 != 3) sum += ldr->bytes[i];
    EXPECT_GT(sum, ldr->bytes.size() * 20u) << "the displayed image should not be black";
  }
  // The context is gone and the device still works for its owner.
  EXPECT_EQ(vkDeviceWaitIdle(engine.device), VK_SUCCESS);
  vkDestroyDevice(engine.device, nullptr);  // the layer reports objects the context left behind
  engine.device = VK_NULL_HANDLE;
  const auto errors = engine.errors();
  EXPECT_TRUE(errors.empty()) << errors.size() << " validation error(s), the first: " << errors.front();
}

TEST(VkExternalDevice, ADeviceWithoutAFeatureThePassesNeedIsRefusedByName) {
  for (const bool rendering : {false, true}) {
    EngineDevice engine(rendering, !rendering);
    try {
      vk::Context ctx(engine.handed_over());
      ADD_FAILURE() << "the context should refuse the device";
    } catch (const vk::Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(rendering ? "shaderStorageImageWriteWithoutFormat" : "dynamicRendering"), std::string::npos)
          << what;
      EXPECT_EQ(what.find(rendering ? "dynamicRendering" : "shaderStorageImageWriteWithoutFormat"), std::string::npos)
          << what;
    }
    EXPECT_TRUE(engine.errors().empty());
  }
  EngineDevice engine(true, true);
  vk::ExternalDevice bad = engine.handed_over();
  bad.queue = VK_NULL_HANDLE;
  EXPECT_THROW(vk::Context{bad}, vk::Error);
  bad = engine.handed_over();
  bad.enabled_features_chain = nullptr;  // nothing said to be enabled
  try {
    vk::Context ctx(bad);
    ADD_FAILURE() << "the context should refuse a device it is told nothing about";
  } catch (const vk::Error& e) {
    EXPECT_NE(std::string(e.what()).find("synchronization2"), std::string::npos) << e.what();
  }
}

}  // namespace external_device_test
}  // namespace
}  // namespace fg
