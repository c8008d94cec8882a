// The engine host's shape in a test: 2 frames in flight, a scene colour per frame in flight and a
// ring of 3 output images, 300 frames, TAA (with history) and a tone map between the engine's own
// commands. The per-frame images are bound directly: the graph records no image copy or blit
// for them (counted at the Vulkan entry points, below), the validation layer with
// synchronization validation reports nothing, and every frame's output is bit for bit the output
// of the same graph run on fixed imported images. A plugin's pass (the C ABI) reads and writes
// per-frame imports as well: it is handed this frame's views.
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>

#include "framegraph/core/builder.hpp"
#include "framegraph/vk/check.hpp"
#include "framegraph/vk/plugin_host.hpp"
#include "framegraph/vk/upload.hpp"
#include "passes/vk_builtin.hpp"
#include "vk_test_util.hpp"

// Every image copy and blit this program records, whoever records it: these definitions take the
// place of the loader's for the whole binary (the libraries under test are linked in statically)
// and pass each call on to the loader's. No layer is involved, so nothing the graph does can
// route around them except fetching the entry points itself, which it does not.
namespace {
std::atomic<std::uint64_t> g_image_copies{0};

template <typename Fn>
Fn next_entry(const char* name) {
  return reinterpret_cast<Fn>(dlsym(RTLD_NEXT, name));
}
}  // namespace

extern "C" {
VKAPI_ATTR void VKAPI_CALL vkCmdCopyImage(VkCommandBuffer cmd, VkImage src, VkImageLayout src_layout, VkImage dst,
                                          VkImageLayout dst_layout, uint32_t count, const VkImageCopy* regions) {
  static const auto next = next_entry<PFN_vkCmdCopyImage>("vkCmdCopyImage");
  ++g_image_copies;
  next(cmd, src, src_layout, dst, dst_layout, count, regions);
}
VKAPI_ATTR void VKAPI_CALL vkCmdCopyImage2(VkCommandBuffer cmd, const VkCopyImageInfo2* info) {
  static const auto next = next_entry<PFN_vkCmdCopyImage2>("vkCmdCopyImage2");
  ++g_image_copies;
  next(cmd, info);
}
VKAPI_ATTR void VKAPI_CALL vkCmdBlitImage(VkCommandBuffer cmd, VkImage src, VkImageLayout src_layout, VkImage dst,
                                          VkImageLayout dst_layout, uint32_t count, const VkImageBlit* regions,
                                          VkFilter filter) {
  static const auto next = next_entry<PFN_vkCmdBlitImage>("vkCmdBlitImage");
  ++g_image_copies;
  next(cmd, src, src_layout, dst, dst_layout, count, regions, filter);
}
VKAPI_ATTR void VKAPI_CALL vkCmdBlitImage2(VkCommandBuffer cmd, const VkBlitImageInfo2* info) {
  static const auto next = next_entry<PFN_vkCmdBlitImage2>("vkCmdBlitImage2");
  ++g_image_copies;
  next(cmd, info);
}
}

namespace fg {
namespace {
namespace engine_ring_test {

constexpr std::uint32_t kW = 64, kH = 48;
constexpr int kInFlight = 2, kRing = 3, kFrames = 300;
constexpr std::size_t kFrameBytes = std::size_t{kW} * kH * 4;

struct EngineImage {
  vk::Unique<VkImage> image;
  vk::Unique<VkDeviceMemory> memory;
  vk::Unique<VkImageView> view;
  vk::ImportedImage imported() const { return {image.get(), view.get(), {kW, kH}, 1}; }
};

EngineImage make_image(vk::Context& ctx, VkFormat format, VkImageUsageFlags usage) {
  VkDevice dev = ctx.device();
  EngineImage e;
  VkImageCreateInfo ci{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  ci.imageType = VK_IMAGE_TYPE_2D;
  ci.format = format;
  ci.extent = {kW, kH, 1};
  ci.mipLevels = 1;
  ci.arrayLayers = 1;
  ci.samples = VK_SAMPLE_COUNT_1_BIT;
  ci.usage = usage;
  VkImage img = VK_NULL_HANDLE;
  vk::check(vkCreateImage(dev, &ci, nullptr, &img), "vkCreateImage");
  e.image = vk::Unique<VkImage>(img, [dev](VkImage x) { vkDestroyImage(dev, x, nullptr); });
  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(dev, img, &req);
  e.memory = vk::allocate_memory(ctx, req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, "an engine image");
  vk::check(vkBindImageMemory(dev, img, e.memory.get(), 0), "vkBindImageMemory");
  VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  vi.image = img;
  vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
  vi.format = format;
  vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  VkImageView v = VK_NULL_HANDLE;
  vk::check(vkCreateImageView(dev, &vi, nullptr, &v), "vkCreateImageView");
  e.view = vk::Unique<VkImageView>(v, [dev](VkImageView x) { vkDestroyImageView(dev, x, nullptr); });
  return e;
}

EngineImage make_scene(vk::Context& ctx) {
  return make_image(ctx, VK_FORMAT_R16G16B16A16_SFLOAT,
                    VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT |
                        VK_IMAGE_USAGE_TRANSFER_DST_BIT);
}

EngineImage make_output(vk::Context& ctx) {
  return make_image(ctx, VK_FORMAT_R8G8B8A8_UNORM,
                    VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT |
                        VK_IMAGE_USAGE_TRANSFER_DST_BIT);
}

// The engine host's graph: TAA over the engine's scene colour (just drawn, a colour attachment),
// then the tone map into the output, which the engine wants back ready to copy from.
GraphDesc ring_graph() {
  GraphBuilder b({kW, kH});
  b.texture("scene_color", Format::rgba16f)
      .extent(kW, kH)
      .imported({Layout::color_attachment, kStageColorAttachmentOutput, kAccessColorAttachmentWrite},
                {Layout::color_attachment, kStageColorAttachmentOutput, kAccessColorAttachmentWrite}, true);
  b.texture("present", Format::rgba8)
      .extent(kW, kH)
      .imported({Layout::undefined, kStageTransfer, kAccessNone},  // after the engine's copy of it
                {Layout::transfer_src, kStageTransfer, kAccessTransferRead}, false);
  b.texture("taa_out", Format::rgba16f).history();
  b.pass("taa", "taa")
      .read("scene_color", Access::sampled, "color")
      .read_prev("taa_out", Access::sampled, "history")
      .write("taa_out", Access::storage_write, "color");
  b.pass("tonemap", "tonemap")
      .param("operator", {std::string("clamp"), {}})
      .read("taa_out", Access::sampled, "color")
      .write("present", Access::storage_write, "color");
  b.output("present");
  return std::move(b).build();
}

// Frame `f`'s scene: a dark background with a bright bar that moves 3 texels a frame, drawn
// into `view` (its image in COLOR_ATTACHMENT_OPTIMAL after the barrier the caller records).
void draw_scene(VkCommandBuffer cmd, VkImageView view, int f) {
  VkRenderingAttachmentInfo att{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  att.imageView = view;
  att.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  att.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  att.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  att.clearValue.color = {{0.05f, 0.10f, 0.40f, 1.0f}};
  VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
  ri.renderArea = {{0, 0}, {kW, kH}};
  ri.layerCount = 1;
  ri.colorAttachmentCount = 1;
  ri.pColorAttachments = &att;
  vkCmdBeginRendering(cmd, &ri);
  VkClearAttachment ca{VK_IMAGE_ASPECT_COLOR_BIT, 0, {}};
  ca.clearValue.color = {{4.0f, 0.5f, 0.25f, 1.0f}};
  const VkClearRect bar{{{static_cast<std::int32_t>((f * 3) % (kW - 8)), 6}, {8, 30}}, 0, 1};
  vkCmdClearAttachments(cmd, 1, &ca, 1, &bar);
  vkCmdEndRendering(cmd);
}

// What the engine gives the graph on frame `f`: its scene colour and its output image.
struct FrameImages {
  const EngineImage& scene;
  const EngineImage& output;
};

// Runs `frames` frames the way the engine host does, 2 in flight on the context's queue, each
// in one command buffer: the scene into `images(f).scene`, the graph, and the output copied into
// frame f's part of the returned bytes. `record` records the graph; the image copies it made
// are added to `copies`.
template <typename Images, typename Record>
std::vector<std::uint8_t> run_frames(vk::Context& ctx, int frames, Images images, Record record,
                                     std::uint64_t& copies) {
  VkDevice dev = ctx.device();
  vk::HostBuffer readback(ctx, kFrameBytes * static_cast<std::size_t>(frames), VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  std::array<VkCommandBuffer, kInFlight> cmds{};
  VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  ai.commandPool = ctx.command_pool();
  ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  ai.commandBufferCount = kInFlight;
  vk::check(vkAllocateCommandBuffers(dev, &ai, cmds.data()), "vkAllocateCommandBuffers");
  std::array<VkFence, kInFlight> fences{};
  for (auto& fence : fences) {
    VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    fi.flags = VK_FENCE_CREATE_SIGNALED_BIT;
    vk::check(vkCreateFence(dev, &fi, nullptr, &fence), "vkCreateFence");
  }
  for (int f = 0; f < frames; ++f) {
    const auto slot = static_cast<std::size_t>(f % kInFlight);
    vk::check(vkWaitForFences(dev, 1, &fences[slot], VK_TRUE, UINT64_MAX), "vkWaitForFences");
    vk::check(vkResetFences(dev, 1, &fences[slot]), "vkResetFences");
    VkCommandBuffer cmd = cmds[slot];
    vk::check(vkResetCommandBuffer(cmd, 0), "vkResetCommandBuffer");
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    vk::check(vkBeginCommandBuffer(cmd, &bi), "vkBeginCommandBuffer");
    const FrameImages im = images(f);
    vk::image_barrier(cmd, im.scene.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                      VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                      VK_ACCESS_2_MEMORY_READ_BIT, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                      VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
    draw_scene(cmd, im.scene.view.get(), f);
    const std::uint64_t before = g_image_copies;
    record(cmd, f, im);
    copies += g_image_copies - before;
    VkBufferImageCopy region{};
    region.bufferOffset = kFrameBytes * static_cast<std::size_t>(f);
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {kW, kH, 1};
    vkCmdCopyImageToBuffer(cmd, im.output.image.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.get(), 1,
                           &region);
    vk::check(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cmd;
    vk::check(vkQueueSubmit(ctx.queue(), 1, &si, fences[slot]), "vkQueueSubmit");
  }
  vk::check(vkQueueWaitIdle(ctx.queue()), "vkQueueWaitIdle");
  for (auto fence : fences) vkDestroyFence(dev, fence, nullptr);
  vkFreeCommandBuffers(dev, ctx.command_pool(), kInFlight, cmds.data());
  const auto* px = static_cast<const std::uint8_t*>(readback.data());
  return {px, px + kFrameBytes * static_cast<std::size_t>(frames)};
}

TEST(VkEngineRing, PerFrameImportsAreBoundWithoutCopiesAndRenderAsFixedImportsDo) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  const auto lib = passes::builtin_pass_library();
  std::vector<EngineImage> scenes, ring;
  for (int i = 0; i < kInFlight; ++i) scenes.push_back(make_scene(ctx));
  for (int i = 0; i < kRing; ++i) ring.push_back(make_output(ctx));

  // The engine's images, bound per frame.
  std::uint64_t copies = 0;
  std::vector<std::uint8_t> bound;
  {
    vk::GpuGraphOptions o;
    for (const auto& s : scenes) o.per_frame_imports["scene_color"].push_back(s.imported());
    for (const auto& r : ring) o.per_frame_imports["present"].push_back(r.imported());
    Diagnostics d;
    vk::GpuGraph g(ctx, ring_graph(), lib, o, d);
    ASSERT_TRUE(g.ok()) << d.format();
    bound = run_frames(
        ctx, kFrames,
        [&](int f) {
          return FrameImages{scenes[static_cast<std::size_t>(f % kInFlight)],
                             ring[static_cast<std::size_t>(f % kRing)]};
        },
        [&](VkCommandBuffer cmd, int f, const FrameImages& im) {
          g.record(cmd, static_cast<std::uint64_t>(f),
                   {{"scene_color", im.scene.imported()}, {"present", im.output.imported()}});
        },
        copies);
  }
  EXPECT_EQ(copies, 0u) << "the graph copied or blitted images for its per-frame imports";
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);

  // The same frames through fixed imports, one scene colour and one output given at build.
  std::vector<std::uint8_t> fixed;
  {
    auto scene = make_scene(ctx), output = make_output(ctx);
    vk::GpuGraphOptions o;
    o.imports = {{"scene_color", scene.imported()}, {"present", output.imported()}};
    Diagnostics d;
    vk::GpuGraph g(ctx, ring_graph(), lib, o, d);
    ASSERT_TRUE(g.ok()) << d.format();
    std::uint64_t fixed_copies = 0;
    fixed = run_frames(
        ctx, kFrames,
        [&](int) {
          return FrameImages{scene, output};
        },
        [&](VkCommandBuffer cmd, int f, const FrameImages&) { g.record(cmd, static_cast<std::uint64_t>(f)); },
        fixed_copies);
  }
  ASSERT_EQ(bound.size(), fixed.size());
  int differing_frames = 0, first = -1;
  for (int f = 0; f < kFrames; ++f)
    if (std::memcmp(bound.data() + kFrameBytes * static_cast<std::size_t>(f),
                    fixed.data() + kFrameBytes * static_cast<std::size_t>(f), kFrameBytes) != 0)
      differing_frames += 1, first = first < 0 ? f : first;
  EXPECT_EQ(differing_frames, 0) << "frames differ from the fixed imports' output, the first is frame " << first;
  // Not black, not garbage: a texel far from the bar is the background through the clamp tone
  // map (sRGB of 0.05, 0.10, 0.40: 63, 89, 170), on the last frame.
  const std::uint8_t* last = bound.data() + kFrameBytes * (kFrames - 1);
  const std::size_t texel = (std::size_t{kH - 4} * kW + 2) * 4;
  EXPECT_NEAR(last[texel + 0], 63, 1);
  EXPECT_NEAR(last[texel + 1], 89, 1);
  EXPECT_NEAR(last[texel + 2], 170, 1);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// The example plugin's curve (tools/examples/plugins), per channel, exposure 0, then sRGB.
std::uint8_t reinhard_srgb(float c, float white) {
  const double v = std::clamp(c * (1.0 + c / (white * white)) / (1.0 + c), 0.0, 1.0);
  const double e = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
  return static_cast<std::uint8_t>(std::lround(e * 255.0));
}

TEST(VkEngineRing, APluginsPassSeesThisFramesImageOfEachRing) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  Registry reg;
  vk::PluginHost host;
  Diagnostics d;
  ASSERT_TRUE(host.load(std::string(FG_BINARY_DIR) + "/plugins/fg_example_tonemap_reinhard.so", reg, d)) << d.format();
  vk::PassLibrary lib(reg);
  host.add_to(lib);
  std::vector<EngineImage> hdr, ldr;
  for (int i = 0; i < kInFlight; ++i) hdr.push_back(make_scene(ctx));
  for (int i = 0; i < kRing; ++i) ldr.push_back(make_output(ctx));
  GraphBuilder b({kW, kH});
  b.texture("hdr", Format::rgba16f)
      .extent(kW, kH)
      .imported({Layout::transfer_dst, kStageTransfer, kAccessTransferWrite},
                {Layout::shader_read_only, kStageComputeShader, kAccessNone}, true);
  b.texture("ldr", Format::rgba8)
      .extent(kW, kH)
      .imported({Layout::undefined, kStageTransfer, kAccessNone},
                {Layout::transfer_src, kStageTransfer, kAccessTransferRead}, false);
  b.pass("tonemap", "example.tonemap_reinhard")
      .param("white", {3.0, {}})
      .read("hdr", Access::sampled, "color")
      .write("ldr", Access::storage_write, "color");
  b.output("ldr");
  vk::GpuGraphOptions o;
  for (const auto& h : hdr) o.per_frame_imports["hdr"].push_back(h.imported());
  for (const auto& l : ldr) o.per_frame_imports["ldr"].push_back(l.imported());
  vk::GpuGraph g(ctx, std::move(b).build(), lib, o, d);
  ASSERT_TRUE(g.ok()) << d.format();
  vk::HostBuffer readback(ctx, kFrameBytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  for (int f = 0; f < 12; ++f) {
    const EngineImage& in = hdr[static_cast<std::size_t>(f % kInFlight)];
    const EngineImage& out = ldr[static_cast<std::size_t>(f % kRing)];
    const float v = 0.1f + 0.125f * static_cast<float>(f);  // a value of its own each frame
    const std::uint64_t before = g_image_copies;
    ctx.submit_and_wait([&](VkCommandBuffer cmd) {
      vk::image_barrier(cmd, in.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                        VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                        VK_ACCESS_2_MEMORY_READ_BIT, VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
      const VkClearColorValue value{{v, 2.0f * v, 0.5f * v, 1.0f}};
      const VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
      vkCmdClearColorImage(cmd, in.image.get(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &value, 1, &range);
      g.record(cmd, static_cast<std::uint64_t>(f), {{"hdr", in.imported()}, {"ldr", out.imported()}});
      VkBufferImageCopy region{};
      region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
      region.imageExtent = {kW, kH, 1};
      vkCmdCopyImageToBuffer(cmd, out.image.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.get(), 1, &region);
    });
    EXPECT_EQ(g_image_copies - before, 0u) << "frame " << f;
    const auto* px = static_cast<const std::uint8_t*>(readback.data());
    const std::uint8_t want[3] = {reinhard_srgb(v, 3.0f), reinhard_srgb(2.0f * v, 3.0f), reinhard_srgb(0.5f * v, 3.0f)};
    int wrong = 0;
    for (std::size_t t = 0; t < std::size_t{kW} * kH; ++t)
      for (int k = 0; k < 3; ++k) wrong += std::abs(int(px[t * 4 + static_cast<std::size_t>(k)]) - int(want[k])) > 1;
    EXPECT_EQ(wrong, 0) << "frame " << f << ": the first texel is " << int(px[0]) << ", want " << int(want[0]);
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

}  // namespace engine_ring_test
}  // namespace
}  // namespace fg
