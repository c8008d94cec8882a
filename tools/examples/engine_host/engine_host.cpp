// An example host engine: a small program written the way an engine is, recording a framegraph
// graph into its own frames. It owns everything Vulkan (instance, device, queue, command pools,
// fences, semaphores, its render targets and a ring of 3 presentable-like images) and keeps 2
// frames in flight. Each frame it
//   1. draws its own scene colour (a clear pattern with a moving bar, dynamic rendering),
//   2. records the graph (TAA over its scene colour, with history the graph keeps across frames,
//      then tone mapping into this frame's ring image) into its own command buffer, both images
//      bound directly (the graph was given every image of each ring when it was built, and
//      copies nothing),
//   3. draws its own overlay on the ring image (a white box),
// and submits, the scene and the rest as two submissions joined by a semaphore. After 100 frames
// it reads the last ring image back and checks it against a CPU expectation. The validation layer
// (synchronization validation on) must report nothing.
//
//   ./build/fg_example_engine_host [--frames N] [--size WxH] [--time] [--checksums]
//                                  [--no-validation]
//
// --time prints the frame time (median and spread); --checksums waits for every frame and prints
// a hash of its ring image, to compare two builds frame by frame. The size is 160x90 unless asked.
//
// Exit 0 when the image matches and the layer reported no error, 1 otherwise.
#include <vulkan/vulkan.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "framegraph/core/builder.hpp"
#include "framegraph/vk/context.hpp"
#include "framegraph/vk/gpu_graph.hpp"
#include "passes/vk_builtin.hpp"

namespace {

// The size the engine renders at (--size); 160x90 unless asked.
std::uint32_t g_width = 160, g_height = 90;
constexpr int kFramesInFlight = 2, kRing = 3;
constexpr VkFormat kSceneFormat = VK_FORMAT_R16G16B16A16_SFLOAT, kPresentFormat = VK_FORMAT_R8G8B8A8_UNORM;

void check(VkResult r, const char* what) {
  if (r != VK_SUCCESS) {
    std::fprintf(stderr, "engine_host: %s failed (VkResult %d)\n", what, static_cast<int>(r));
    std::exit(1);
  }
}

struct Messages {
  std::mutex mutex;
  std::vector<std::string> errors;
};

VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT,
                                          const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
  if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) {
    auto* m = static_cast<Messages*>(user);
    std::lock_guard lock(m->mutex);
    m->errors.emplace_back(data && data->pMessage ? data->pMessage : "?");
  }
  return VK_FALSE;
}

struct Image {
  VkImage image = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;
};

struct Engine {
  VkInstance instance = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
  VkPhysicalDevice physical = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  VkQueue queue = VK_NULL_HANDLE;
  std::uint32_t family = 0;
  VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  Messages messages;

  std::uint32_t memory_type(std::uint32_t bits, VkMemoryPropertyFlags props) const {
    VkPhysicalDeviceMemoryProperties mp;
    vkGetPhysicalDeviceMemoryProperties(physical, &mp);
    for (std::uint32_t i = 0; i < mp.memoryTypeCount; ++i)
      if ((bits & (1u << i)) && (mp.memoryTypes[i].propertyFlags & props) == props) return i;
    std::fprintf(stderr, "engine_host: no suitable memory type\n");
    std::exit(1);
  }

  Image make_image(VkFormat format, VkImageUsageFlags usage) const {
    Image img;
    VkImageCreateInfo ci{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    ci.imageType = VK_IMAGE_TYPE_2D;
    ci.format = format;
    ci.extent = {g_width, g_height, 1};
    ci.mipLevels = 1;
    ci.arrayLayers = 1;
    ci.samples = VK_SAMPLE_COUNT_1_BIT;
    ci.usage = usage;
    check(vkCreateImage(device, &ci, nullptr, &img.image), "vkCreateImage");
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(device, img.image, &req);
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    ai.allocationSize = req.size;
    ai.memoryTypeIndex = memory_type(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    check(vkAllocateMemory(device, &ai, nullptr, &img.memory), "vkAllocateMemory");
    check(vkBindImageMemory(device, img.image, img.memory, 0), "vkBindImageMemory");
    VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vi.image = img.image;
    vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vi.format = format;
    vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    check(vkCreateImageView(device, &vi, nullptr, &img.view), "vkCreateImageView");
    return img;
  }
  void destroy(Image& img) const {
    vkDestroyImageView(device, img.view, nullptr);
    vkDestroyImage(device, img.image, nullptr);
    vkFreeMemory(device, img.memory, nullptr);
  }
};

void create_device(Engine& e, bool validation) {
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "engine_host";
  app.apiVersion = VK_API_VERSION_1_3;
  const char* layer = "VK_LAYER_KHRONOS_validation";
  const char* ext = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
  // Synchronization validation: hazards between commands and between submissions.
  const VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
  VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
  features.enabledValidationFeatureCount = 1;
  features.pEnabledValidationFeatures = enables;
  VkInstanceCreateInfo ci{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ci.pNext = validation ? &features : nullptr;
  ci.pApplicationInfo = &app;
  ci.enabledLayerCount = validation ? 1 : 0;
  ci.ppEnabledLayerNames = &layer;
  ci.enabledExtensionCount = validation ? 1 : 0;
  ci.ppEnabledExtensionNames = &ext;
  check(vkCreateInstance(&ci, nullptr, &e.instance), "vkCreateInstance");
  if (validation) {
    VkDebugUtilsMessengerCreateInfoEXT mi{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    mi.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    mi.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT;
    mi.pfnUserCallback = &on_message;
    mi.pUserData = &e.messages;
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(e.instance, "vkCreateDebugUtilsMessengerEXT"));
    check(create(e.instance, &mi, nullptr, &e.messenger), "vkCreateDebugUtilsMessengerEXT");
  }
  std::uint32_t n = 0;
  vkEnumeratePhysicalDevices(e.instance, &n, nullptr);
  if (n == 0) {
    std::fprintf(stderr, "engine_host: no Vulkan device\n");
    std::exit(1);
  }
  std::vector<VkPhysicalDevice> all(n);
  vkEnumeratePhysicalDevices(e.instance, &n, all.data());
  e.physical = all[0];
  vkGetPhysicalDeviceQueueFamilyProperties(e.physical, &n, nullptr);
  std::vector<VkQueueFamilyProperties> families(n);
  vkGetPhysicalDeviceQueueFamilyProperties(e.physical, &n, families.data());
  for (std::uint32_t i = 0; i < n; ++i)
    if ((families[i].queueFlags & (VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT)) ==
        (VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT)) {
      e.family = i;
      break;
    }
  // The features this engine uses, which include what the graph's passes need.
  e.f13.synchronization2 = VK_TRUE;
  e.f13.dynamicRendering = VK_TRUE;
  e.f2.pNext = &e.f13;
  e.f2.features.shaderStorageImageWriteWithoutFormat = VK_TRUE;
  const float priority = 1.0f;
  VkDeviceQueueCreateInfo qi{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  qi.queueFamilyIndex = e.family;
  qi.queueCount = 1;
  qi.pQueuePriorities = &priority;
  VkDeviceCreateInfo di{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  di.pNext = &e.f2;
  di.queueCreateInfoCount = 1;
  di.pQueueCreateInfos = &qi;
  check(vkCreateDevice(e.physical, &di, nullptr, &e.device), "vkCreateDevice");
  vkGetDeviceQueue(e.device, e.family, 0, &e.queue);
}

VkImageMemoryBarrier2 barrier(VkImage image, VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access,
                              VkImageLayout from, VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access,
                              VkImageLayout to) {
  VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
  b.srcStageMask = src_stage;
  b.srcAccessMask = src_access;
  b.dstStageMask = dst_stage;
  b.dstAccessMask = dst_access;
  b.oldLayout = from;
  b.newLayout = to;
  b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = image;
  b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  return b;
}

void pipeline_barrier(VkCommandBuffer cmd, const VkImageMemoryBarrier2& b) {
  VkDependencyInfo di{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
  di.imageMemoryBarrierCount = 1;
  di.pImageMemoryBarriers = &b;
  vkCmdPipelineBarrier2(cmd, &di);
}

// Draws into `view` (its image in COLOR_ATTACHMENT_OPTIMAL): clears it to `*base` when given
// (else keeps what it holds), then fills each rectangle with its colour.
void clear_rects(VkCommandBuffer cmd, VkImageView view, const VkClearColorValue* base,
                 const std::vector<std::pair<VkRect2D, VkClearColorValue>>& rects) {
  VkRenderingAttachmentInfo att{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  att.imageView = view;
  att.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  att.loadOp = base ? VK_ATTACHMENT_LOAD_OP_CLEAR : VK_ATTACHMENT_LOAD_OP_LOAD;
  att.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  if (base) att.clearValue.color = *base;
  VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
  ri.renderArea = {{0, 0}, {g_width, g_height}};
  ri.layerCount = 1;
  ri.colorAttachmentCount = 1;
  ri.pColorAttachments = &att;
  vkCmdBeginRendering(cmd, &ri);
  for (const auto& [rect, colour] : rects) {
    VkClearAttachment ca{VK_IMAGE_ASPECT_COLOR_BIT, 0, {}};
    ca.clearValue.color = colour;
    VkClearRect cr{rect, 0, 1};
    vkCmdClearAttachments(cmd, 1, &ca, 1, &cr);
  }
  vkCmdEndRendering(cmd);
}

// The engine's scene of frame `f`: a dark blue background with a bright bar moving right.
constexpr VkClearColorValue kBackground{{0.05f, 0.10f, 0.40f, 1.0f}};
constexpr VkClearColorValue kBar{{4.0f, 0.5f, 0.25f, 1.0f}};  // HDR: the red channel clips
constexpr VkClearColorValue kWhite{{1.0f, 1.0f, 1.0f, 1.0f}};
VkRect2D bar_of(int f) { return {{static_cast<std::int32_t>((f * 3) % (g_width - 20)), 10}, {20, 60}}; }
VkRect2D overlay() {
  return {{static_cast<std::int32_t>(g_width) - 30, static_cast<std::int32_t>(g_height) - 20}, {24, 14}};
}

// What the ring image must hold after frame `f` where TAA's history agrees with this frame: the
// scene through the graph's tone map (the `clamp` operator: sRGB of the clamped value), with the
// overlay on top. Next to the moving bar's edges TAA blends in last frames' bar (its history).
std::array<std::uint8_t, 4> expected(int f, std::uint32_t x, std::uint32_t y) {
  auto inside = [&](const VkRect2D& r) {
    return x >= static_cast<std::uint32_t>(r.offset.x) && x < r.offset.x + r.extent.width &&
           y >= static_cast<std::uint32_t>(r.offset.y) && y < r.offset.y + r.extent.height;
  };
  if (inside(overlay())) return {255, 255, 255, 255};
  const VkClearColorValue& c = inside(bar_of(f)) ? kBar : kBackground;
  std::array<std::uint8_t, 4> out{};
  for (int k = 0; k < 3; ++k) {
    const double v = std::clamp(static_cast<double>(c.float32[k]), 0.0, 1.0);
    const double s = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
    out[static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(std::lround(s * 255.0));
  }
  out[3] = 255;
  return out;
}

// What the command line asks for.
struct Options {
  int frames = 100;
  bool validation = true;
  bool time = false;       // --time: frame times, median and spread, on stdout
  bool checksums = false;  // --checksums: each frame's ring image read back and hashed, on stdout
};

// --frames N, --size WxH, --time, --checksums and --no-validation; false on anything else.
bool parse_args(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--frames" && i + 1 < argc) {
      o.frames = std::max(kRing + 1, std::atoi(argv[++i]));
    } else if (a == "--size" && i + 1 < argc) {
      unsigned w = 0, h = 0;
      if (std::sscanf(argv[++i], "%ux%u", &w, &h) != 2 || w < 64 || h < 80 || w > 8192 || h > 8192) return false;
      g_width = w, g_height = h;
    } else if (a == "--no-validation") {
      o.validation = false;
    } else if (a == "--time") {
      o.time = true;
    } else if (a == "--checksums") {
      o.checksums = true;
    } else {
      return false;
    }
  }
  return true;
}

// The engine's own resources: a scene colour per frame in flight, a ring of 3 presentable
// images, command pools and buffers (a scene and a frame one per frame in flight), fences and
// semaphores.
struct FrameResources {
  std::array<Image, kFramesInFlight> scene;
  std::array<Image, kRing> ring;
  VkCommandPool pool = VK_NULL_HANDLE;
  std::array<VkCommandBuffer, 2 * kFramesInFlight> cmds{};
  std::array<VkFence, kFramesInFlight> fences{};
  std::array<VkSemaphore, kFramesInFlight> scene_done{};
};

FrameResources create_frame_resources(const Engine& e) {
  FrameResources fr;
  for (auto& s : fr.scene)
    s = e.make_image(kSceneFormat, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT |
                                       VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
  for (auto& r : fr.ring)
    r = e.make_image(kPresentFormat, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_STORAGE_BIT |
                                         VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
  VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  pci.queueFamilyIndex = e.family;
  check(vkCreateCommandPool(e.device, &pci, nullptr, &fr.pool), "vkCreateCommandPool");
  VkCommandBufferAllocateInfo cai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  cai.commandPool = fr.pool;
  cai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  cai.commandBufferCount = static_cast<std::uint32_t>(fr.cmds.size());
  check(vkAllocateCommandBuffers(e.device, &cai, fr.cmds.data()), "vkAllocateCommandBuffers");
  for (int i = 0; i < kFramesInFlight; ++i) {
    VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    fi.flags = VK_FENCE_CREATE_SIGNALED_BIT;
    check(vkCreateFence(e.device, &fi, nullptr, &fr.fences[static_cast<std::size_t>(i)]), "vkCreateFence");
    VkSemaphoreCreateInfo si{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    check(vkCreateSemaphore(e.device, &si, nullptr, &fr.scene_done[static_cast<std::size_t>(i)]), "vkCreateSemaphore");
  }
  return fr;
}

void destroy_frame_resources(const Engine& e, FrameResources& fr) {
  for (int i = 0; i < kFramesInFlight; ++i) {
    vkDestroyFence(e.device, fr.fences[static_cast<std::size_t>(i)], nullptr);
    vkDestroySemaphore(e.device, fr.scene_done[static_cast<std::size_t>(i)], nullptr);
  }
  vkDestroyCommandPool(e.device, fr.pool, nullptr);
  for (auto& s : fr.scene) e.destroy(s);
  for (auto& r : fr.ring) e.destroy(r);
}

// The graph the engine records: TAA over its scene colour, then the tone map into the ring image.
// scene_color arrives as the engine's colour attachment, just written; present leaves ready
// for the engine's overlay to draw on. Both are bound per frame.
fg::GraphDesc host_graph() {
  fg::GraphBuilder b({g_width, g_height});
  b.texture("scene_color", fg::Format::rgba16f)
      .extent(g_width, g_height)
      .imported({fg::Layout::color_attachment, fg::kStageColorAttachmentOutput, fg::kAccessColorAttachmentWrite},
                {fg::Layout::color_attachment, fg::kStageColorAttachmentOutput, fg::kAccessColorAttachmentWrite}, true);
  b.texture("present", fg::Format::rgba8)
      .extent(g_width, g_height)
      .imported({fg::Layout::undefined, fg::kStageNone, fg::kAccessNone},
                {fg::Layout::color_attachment, fg::kStageColorAttachmentOutput,
                 fg::kAccessColorAttachmentRead | fg::kAccessColorAttachmentWrite},
                false);
  b.texture("taa_out", fg::Format::rgba16f).history();
  b.pass("taa", "taa")
      .read("scene_color", fg::Access::sampled, "color")
      .read_prev("taa_out", fg::Access::sampled, "history")
      .write("taa_out", fg::Access::storage_write, "color");
  b.pass("tonemap", "tonemap")
      .param("operator", {std::string("clamp"), {}})
      .read("taa_out", fg::Access::sampled, "color")
      .write("present", fg::Access::storage_write, "color");
  b.output("present");
  return std::move(b).build();
}

// Frame `f`: the engine's scene pass submitted alone, signalling a semaphore; the graph and the
// overlay submitted after it, waiting on it, signalling the slot's fence.
void submit_frame(const Engine& e, FrameResources& fr, fg::vk::GpuGraph& graph, int f) {
  const std::size_t slot = static_cast<std::size_t>(f % kFramesInFlight);
  const Image& colour = fr.scene[slot];
  const Image& target = fr.ring[static_cast<std::size_t>(f % kRing)];
  check(vkWaitForFences(e.device, 1, &fr.fences[slot], VK_TRUE, UINT64_MAX), "vkWaitForFences");
  check(vkResetFences(e.device, 1, &fr.fences[slot]), "vkResetFences");
  VkCommandBuffer scene_cmd = fr.cmds[2 * slot], frame_cmd = fr.cmds[2 * slot + 1];
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;

  // 1. The engine's own scene pass.
  vkResetCommandBuffer(scene_cmd, 0);
  vkBeginCommandBuffer(scene_cmd, &bi);
  pipeline_barrier(scene_cmd, barrier(colour.image, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT,
                                      VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                                      VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                                      VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL));
  clear_rects(scene_cmd, colour.view, &kBackground, {{bar_of(f), kBar}});
  vkEndCommandBuffer(scene_cmd);
  VkCommandBufferSubmitInfo csi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
  csi.commandBuffer = scene_cmd;
  VkSemaphoreSubmitInfo signal{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
  signal.semaphore = fr.scene_done[slot];
  signal.stageMask = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
  VkSubmitInfo2 s1{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
  s1.commandBufferInfoCount = 1;
  s1.pCommandBufferInfos = &csi;
  s1.signalSemaphoreInfoCount = 1;
  s1.pSignalSemaphoreInfos = &signal;
  check(vkQueueSubmit2(e.queue, 1, &s1, VK_NULL_HANDLE), "vkQueueSubmit2 (scene)");

  // 2. The graph, between the engine's passes, with this frame's images; 3. the overlay.
  vkResetCommandBuffer(frame_cmd, 0);
  vkBeginCommandBuffer(frame_cmd, &bi);
  std::map<std::string, fg::vk::ImportedImage> bound;
  bound["scene_color"] = {colour.image, colour.view, {g_width, g_height}};
  bound["present"] = {target.image, target.view, {g_width, g_height}};
  graph.record(frame_cmd, static_cast<std::uint64_t>(f), bound);
  clear_rects(frame_cmd, target.view, nullptr, {{overlay(), kWhite}});
  vkEndCommandBuffer(frame_cmd);
  csi.commandBuffer = frame_cmd;
  VkSemaphoreSubmitInfo wait = signal;
  wait.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
  VkSubmitInfo2 s2{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
  s2.waitSemaphoreInfoCount = 1;
  s2.pWaitSemaphoreInfos = &wait;
  s2.commandBufferInfoCount = 1;
  s2.pCommandBufferInfos = &csi;
  check(vkQueueSubmit2(e.queue, 1, &s2, fr.fences[slot]), "vkQueueSubmit2 (frame)");
}

// The pixels of `shown` (a ring image the last frame left in COLOR_ATTACHMENT_OPTIMAL, where it
// is left again), copied to the host with `cmd`; waits for the queue.
std::vector<std::uint8_t> read_back(const Engine& e, const Image& shown, VkCommandBuffer cmd) {
  VkBuffer buf = VK_NULL_HANDLE;
  VkBufferCreateInfo bci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  bci.size = VkDeviceSize{g_width} * g_height * 4;
  bci.usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  check(vkCreateBuffer(e.device, &bci, nullptr, &buf), "vkCreateBuffer");
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(e.device, buf, &req);
  VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  ai.allocationSize = req.size;
  ai.memoryTypeIndex =
      e.memory_type(req.memoryTypeBits, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
  VkDeviceMemory mem = VK_NULL_HANDLE;
  check(vkAllocateMemory(e.device, &ai, nullptr, &mem), "vkAllocateMemory");
  check(vkBindBufferMemory(e.device, buf, mem, 0), "vkBindBufferMemory");
  vkResetCommandBuffer(cmd, 0);
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  vkBeginCommandBuffer(cmd, &bi);
  pipeline_barrier(cmd, barrier(shown.image, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                                VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                                VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
                                VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL));
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {g_width, g_height, 1};
  vkCmdCopyImageToBuffer(cmd, shown.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, buf, 1, &region);
  // Back as the frame left it, so that reading it again (--checksums, then the last frame) holds.
  pipeline_barrier(cmd, barrier(shown.image, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_NONE,
                                VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                                VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL));
  vkEndCommandBuffer(cmd);
  VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  si.commandBufferCount = 1;
  si.pCommandBuffers = &cmd;
  check(vkQueueSubmit(e.queue, 1, &si, VK_NULL_HANDLE), "vkQueueSubmit (readback)");
  check(vkQueueWaitIdle(e.queue), "vkQueueWaitIdle");
  void* mapped = nullptr;
  check(vkMapMemory(e.device, mem, 0, VK_WHOLE_SIZE, 0, &mapped), "vkMapMemory");
  const auto* px = static_cast<const std::uint8_t*>(mapped);
  std::vector<std::uint8_t> pixels(px, px + std::size_t{g_width} * g_height * 4);
  vkUnmapMemory(e.device, mem);
  vkDestroyBuffer(e.device, buf, nullptr);
  vkFreeMemory(e.device, mem, nullptr);
  return pixels;
}

// How frame `f`'s ring image differs from the expectation: pixels wrong, and pixels of TAA's
// history trail. Exact away from the bar's edges; within 2 pixels of them TAA's history shows (a
// trail of last frames' bar), which it would not if history did not survive from frame to frame.
struct Differences {
  int wrong = 0, trail = 0;
};

Differences compare_with_expected(const std::vector<std::uint8_t>& px, int f) {
  const VkRect2D bar = bar_of(f);
  auto near_edge = [&](std::uint32_t x, std::uint32_t y) {
    const int x0 = bar.offset.x, x1 = bar.offset.x + static_cast<int>(bar.extent.width) - 1;
    const int y0 = bar.offset.y, y1 = bar.offset.y + static_cast<int>(bar.extent.height) - 1;
    const int ix = static_cast<int>(x), iy = static_cast<int>(y);
    const bool in_x = ix >= x0 - 2 && ix <= x1 + 2, in_y = iy >= y0 - 2 && iy <= y1 + 2;
    return in_x && in_y && (std::abs(ix - x0) <= 2 || std::abs(ix - x1) <= 2 || std::abs(iy - y0) <= 2 ||
                            std::abs(iy - y1) <= 2);
  };
  Differences d;
  for (std::uint32_t y = 0; y < g_height; ++y)
    for (std::uint32_t x = 0; x < g_width; ++x) {
      const auto want = expected(f, x, y);
      bool differs = false;
      for (int k = 0; k < 4; ++k)
        differs |= std::abs(int(px[(y * g_width + x) * 4 + static_cast<std::uint32_t>(k)]) -
                            int(want[static_cast<std::size_t>(k)])) > 1;
      if (differs) (near_edge(x, y) ? d.trail : d.wrong) += 1;
    }
  return d;
}

// Reports what the validation layer said (the first 5 errors on stderr); false when it said any.
bool report_validation(Engine& e, bool validation) {
  std::lock_guard lock(e.messages.mutex);
  std::printf("engine_host: validation (synchronization included): %s, %zu error(s)\n", validation ? "on" : "off",
              e.messages.errors.size());
  for (std::size_t i = 0; i < e.messages.errors.size() && i < 5; ++i)
    std::fprintf(stderr, "  %s\n", e.messages.errors[i].c_str());
  return e.messages.errors.empty();
}

// FNV-1a of `bytes`: the same on every run that renders the same pixels.
std::uint64_t fnv1a(const std::vector<std::uint8_t>& bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (std::uint8_t b : bytes) h = (h ^ b) * 1099511628211ull;
  return h;
}

// Every frame, and what --time and --checksums ask for. A frame's time is from the start of its
// recording to the start of the next one's: with 2 frames in flight that is how fast the engine
// turns frames over, its waits on the GPU included. The first 10 frames warm up and are left out.
// --checksums waits for each frame and reads its ring image back, so it is not timed with it.
void run_frames(const Engine& e, FrameResources& fr, fg::vk::GpuGraph& graph, const Options& o) {
  using Clock = std::chrono::steady_clock;
  std::vector<double> ms;
  Clock::time_point last = Clock::now();
  for (int f = 0; f < o.frames; ++f) {
    const Clock::time_point now = Clock::now();
    if (f > 10) ms.push_back(std::chrono::duration<double, std::milli>(now - last).count());
    last = now;
    submit_frame(e, fr, graph, f);
    if (o.checksums) {
      check(vkQueueWaitIdle(e.queue), "vkQueueWaitIdle");
      const auto px = read_back(e, fr.ring[static_cast<std::size_t>(f % kRing)], fr.cmds[0]);
      std::printf("engine_host: frame %d checksum %016llx\n", f, static_cast<unsigned long long>(fnv1a(px)));
    }
  }
  check(vkDeviceWaitIdle(e.device), "vkDeviceWaitIdle");
  if (o.time && !ms.empty()) {
    std::sort(ms.begin(), ms.end());
    auto at = [&](double q) { return ms[static_cast<std::size_t>(q * static_cast<double>(ms.size() - 1))]; };
    std::printf(
        "engine_host: frame time at %ux%u over %zu frames: median %.3f ms, p10 %.3f, p90 %.3f, min %.3f, "
        "max %.3f\n",
        g_width, g_height, ms.size(), at(0.5), at(0.1), at(0.9), ms.front(), ms.back());
  }
}

void destroy_instance(Engine& e) {
  if (e.messenger) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(e.instance, "vkDestroyDebugUtilsMessengerEXT"));
    destroy(e.instance, e.messenger, nullptr);
  }
  vkDestroyInstance(e.instance, nullptr);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse_args(argc, argv, o)) {
    std::fprintf(stderr, "usage: %s [--frames N] [--size WxH] [--time] [--checksums] [--no-validation]\n", argv[0]);
    return 2;
  }
  const int frames = o.frames;
  Engine e;
  create_device(e, o.validation);
  FrameResources fr = create_frame_resources(e);

  int status = 0;
  {
    // The graph on the engine's device: it never submits, waits or owns these images.
    fg::vk::ExternalDevice ext;
    ext.instance = e.instance;
    ext.physical = e.physical;
    ext.device = e.device;
    ext.queue = e.queue;
    ext.queue_family = e.family;
    ext.enabled_features_chain = &e.f2;
    fg::vk::Context ctx(ext);
    const auto lib = fg::passes::builtin_pass_library();
    fg::vk::GpuGraphOptions go;
    // Every image each per-frame import can be, its ring: the graph binds them directly (a
    // descriptor set per ring image in each pass that uses one), so nothing is copied per frame.
    for (const auto& s : fr.scene) go.per_frame_imports["scene_color"].push_back({s.image, s.view, {g_width, g_height}});
    for (const auto& r : fr.ring) go.per_frame_imports["present"].push_back({r.image, r.view, {g_width, g_height}});
    fg::Diagnostics diags;
    fg::vk::GpuGraph graph(ctx, host_graph(), lib, go, diags);
    if (!graph.ok()) {
      std::fprintf(stderr, "%s", diags.format().c_str());
      return 1;
    }
    run_frames(e, fr, graph, o);

    // Read the last frame's ring image back and compare it with what the engine expects.
    const int last = frames - 1;
    const std::vector<std::uint8_t> px = read_back(e, fr.ring[static_cast<std::size_t>(last % kRing)], fr.cmds[0]);
    const Differences diff = compare_with_expected(px, last);
    std::printf("engine_host: %d frames, %d in flight, a ring of %d images, on %s\n", frames, kFramesInFlight, kRing,
                ctx.device_name().c_str());
    std::printf(
        "engine_host: the last ring image against the CPU expectation: %d wrong pixel(s) of %u; %d pixel(s) "
        "of TAA history trail next to the moving bar\n",
        diff.wrong, g_width * g_height, diff.trail);
    if (diff.wrong > 0) status = 1;
    if (diff.trail == 0) {
      std::fprintf(stderr, "engine_host: no history trail: TAA's history did not survive from frame to frame\n");
      status = 1;
    }
  }

  destroy_frame_resources(e, fr);
  vkDestroyDevice(e.device, nullptr);
  if (!report_validation(e, o.validation)) status = 1;
  destroy_instance(e);
  return status;
}
