// Engine integration: the graph records into the engine's command buffer (and never submits),
// reading and writing images the engine owns, entering and leaving them in the declared states.
#include <gtest/gtest.h>

#include <cstring>

#include "framegraph/core/builder.hpp"
#include "framegraph/vk/check.hpp"
#include "framegraph/vk/compute.hpp"
#include "framegraph/vk/upload.hpp"
#include "test_passes.hpp"
#include "vk_test_util.hpp"

namespace fg {
namespace {
namespace engine_import_test {

constexpr std::uint32_t kW = 40, kH = 24;

// Copies the r32f image `target` (left in TRANSFER_SRC) into `readback`, in `cmd`.
void copy_to_readback(VkCommandBuffer cmd, VkImage target, const vk::HostBuffer& readback) {
  VkBufferImageCopy copy{};
  copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  copy.imageExtent = {kW, kH, 1};
  vkCmdCopyImageToBuffer(cmd, target, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.get(), 1, &copy);
}

// The read-back texels that are not `want`, and the first texel.
std::pair<int, float> texels_not(const vk::HostBuffer& readback, float want) {
  std::vector<float> v(std::size_t{kW} * kH);
  std::memcpy(v.data(), readback.data(), v.size() * 4);
  int wrong = 0;
  for (float x : v) wrong += x != want;
  return {wrong, v[0]};
}

// An image the "engine" owns.
struct EngineImage {
  vk::Unique<VkImage> image;
  vk::Unique<VkDeviceMemory> memory;
  vk::Unique<VkImageView> view;
};

EngineImage make_engine_image(vk::Context& ctx) {
  VkDevice dev = ctx.device();
  EngineImage e;
  VkImageCreateInfo ci{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  ci.imageType = VK_IMAGE_TYPE_2D;
  ci.format = VK_FORMAT_R32_SFLOAT;
  ci.extent = {kW, kH, 1};
  ci.mipLevels = 1;
  ci.arrayLayers = 1;
  ci.samples = VK_SAMPLE_COUNT_1_BIT;
  ci.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT |
             VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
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
  vi.format = ci.format;
  vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  VkImageView v = VK_NULL_HANDLE;
  vk::check(vkCreateImageView(dev, &vi, nullptr, &v), "vkCreateImageView");
  e.view = vk::Unique<VkImageView>(v, [dev](VkImageView x) { vkDestroyImageView(dev, x, nullptr); });
  return e;
}

TEST(VkEngineImport, RecordsIntoTheCallersCommandBufferWithImportedImages) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  auto src = make_engine_image(ctx);
  auto target = make_engine_image(ctx);

  // The engine clears `src` to 5 and hands it over in TRANSFER_DST after its transfer write; it
  // wants `target` back ready to copy from.
  GraphBuilder b({kW, kH});
  b.texture("src", Format::r32f)
      .extent(kW, kH)
      .imported({Layout::transfer_dst, kStageTransfer, kAccessTransferWrite},
                {Layout::transfer_src, kStageTransfer, kAccessTransferRead}, true);
  b.texture("mid", Format::r32f);
  b.texture("target", Format::r32f)
      .extent(kW, kH)
      .imported({Layout::undefined, kStageNone, kAccessNone},
                {Layout::transfer_src, kStageTransfer, kAccessTransferRead}, false);
  b.pass("scale", "test.mad")
      .param("scale", {2.0, {}})
      .param("offset", {1.0, {}})
      .read("src", Access::sampled, "in")
      .write("mid", Access::storage_write, "out");
  b.pass("copy_out", "test.mad")
      .param("scale", {1.0, {}})
      .param("offset", {0.0, {}})
      .read("mid", Access::sampled, "in")
      .write("target", Access::storage_write, "out");
  const auto lib = test::test_pass_library();
  vk::GpuGraphOptions o;
  o.imports["src"] = {src.image.get(), src.view.get(), {kW, kH}, 1};
  o.imports["target"] = {target.image.get(), target.view.get(), {kW, kH}, 1};
  Diagnostics d;
  vk::GpuGraph g(ctx, std::move(b).build(), lib, o, d);
  ASSERT_TRUE(g.ok()) << d.format();
  EXPECT_FALSE(g.plan().is_culled("copy_out")) << "writing an imported image is a side effect";
  EXPECT_EQ(g.plan().placement("target")->heap, -1) << "imported images take no graph memory";

  vk::HostBuffer readback(ctx, std::size_t{kW} * kH * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  for (std::uint64_t frame = 0; frame < 2; ++frame) {
    ctx.submit_and_wait([&](VkCommandBuffer cmd) {
      vk::image_barrier(cmd, src.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                        VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                        VK_ACCESS_2_MEMORY_READ_BIT, VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
      const VkClearColorValue five{{5.0f + static_cast<float>(frame), 0, 0, 0}};
      const VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
      vkCmdClearColorImage(cmd, src.image.get(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &five, 1, &range);
      g.record(cmd, frame);  // the graph's commands, in the engine's command buffer
      copy_to_readback(cmd, target.image.get(), readback);
    });
    const float want = (5.0f + static_cast<float>(frame)) * 2.0f + 1.0f;
    const auto [wrong, first] = texels_not(readback, want);
    EXPECT_EQ(wrong, 0) << "frame " << frame << ": target[0] = " << first << ", want " << want;
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

TEST(VkEngineImport, MissingOrMismatchedImportsAreErrors) {
  auto& ctx = test::vk_context();
  auto img = make_engine_image(ctx);
  auto graph = [] {
    GraphBuilder b({kW, kH});
    b.texture("target", Format::r32f)
        .scale(0.5f)
        .imported({}, {Layout::general, kStageComputeShader, kAccessNone}, false);
    b.texture("a", Format::r32f);
    b.pass("fill", "test.mad").read("a", Access::sampled, "in").write("target", Access::storage_write, "out");
    b.pass("make_a", "test.mad").write("a", Access::storage_write, "out");
    return std::move(b).build();
  };
  const auto lib = test::test_pass_library();
  {
    Diagnostics d;
    vk::GpuGraph g(ctx, graph(), lib, {}, d);
    EXPECT_FALSE(g.ok());
    EXPECT_NE(d.format().find("was not given an image"), std::string::npos) << d.format();
  }
  {
    Diagnostics d;
    vk::GpuGraphOptions o;
    o.imports["target"] = {img.image.get(), img.view.get(), {kW, kH}, 1};  // the graph wants half size
    vk::GpuGraph g(ctx, graph(), lib, o, d);
    EXPECT_FALSE(g.ok());
    EXPECT_NE(d.format().find("resolves it to 20x12"), std::string::npos) << d.format();
  }
}

}  // namespace engine_import_test
}  // namespace
}  // namespace fg

namespace fg {
namespace {
namespace engine_import_test {

// Per-frame imports (GpuGraphOptions::per_frame_imports): the engine image changes every frame
// (one of a ring given at build) without rebuilding the graph, and is bound directly.
TEST(VkEngineImport, PerFrameImportsTakeAnotherImageEachFrame) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  std::vector<EngineImage> srcs, targets;
  for (int i = 0; i < 3; ++i) srcs.push_back(make_engine_image(ctx)), targets.push_back(make_engine_image(ctx));
  GraphBuilder b({kW, kH});
  b.texture("src", Format::r32f)
      .extent(kW, kH)
      .imported({Layout::transfer_dst, kStageTransfer, kAccessTransferWrite},
                {Layout::transfer_src, kStageTransfer, kAccessTransferRead}, true);
  b.texture("target", Format::r32f)
      .extent(kW, kH)
      .imported({Layout::undefined, kStageNone, kAccessNone},
                {Layout::transfer_src, kStageTransfer, kAccessTransferRead}, false);
  b.pass("scale", "test.mad")
      .param("scale", {2.0, {}})
      .param("offset", {1.0, {}})
      .read("src", Access::sampled, "in")
      .write("target", Access::storage_write, "out");
  const auto lib = test::test_pass_library();
  vk::GpuGraphOptions o;
  for (const auto& s : srcs) o.per_frame_imports["src"].push_back({s.image.get(), s.view.get(), {kW, kH}, 1});
  for (const auto& t : targets) o.per_frame_imports["target"].push_back({t.image.get(), t.view.get(), {kW, kH}, 1});
  Diagnostics d;
  const GraphDesc desc = std::move(b).build();
  vk::GpuGraph g(ctx, desc, lib, o, d);
  ASSERT_TRUE(g.ok()) << d.format();
  vk::HostBuffer readback(ctx, std::size_t{kW} * kH * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  for (std::uint64_t frame = 0; frame < 6; ++frame) {
    const auto& src = srcs[frame % 3];
    const auto& target = targets[(frame + 1) % 3];
    ctx.submit_and_wait([&](VkCommandBuffer cmd) {
      vk::image_barrier(cmd, src.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                        VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                        VK_ACCESS_2_MEMORY_READ_BIT, VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
      const VkClearColorValue value{{3.0f + static_cast<float>(frame), 0, 0, 0}};
      const VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
      vkCmdClearColorImage(cmd, src.image.get(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &value, 1, &range);
      std::map<std::string, vk::ImportedImage> bound;
      bound["src"] = {src.image.get(), src.view.get(), {kW, kH}, 1};
      bound["target"] = {target.image.get(), target.view.get(), {kW, kH}, 1};
      g.record(cmd, frame, bound);
      copy_to_readback(cmd, target.image.get(), readback);
    });
    const float want = (3.0f + static_cast<float>(frame)) * 2.0f + 1.0f;
    const auto [wrong, first] = texels_not(readback, want);
    EXPECT_EQ(wrong, 0) << "frame " << frame << ": " << first << ", want " << want;
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
  // Each frame must bind every per-frame import; the plain record() refuses such a graph.
  ctx.submit_and_wait([&](VkCommandBuffer cmd) {
    EXPECT_THROW(g.record(cmd, 6), vk::Error);
    std::map<std::string, vk::ImportedImage> partial;
    partial["src"] = {srcs[0].image.get(), srcs[0].view.get(), {kW, kH}, 1};
    EXPECT_THROW(g.record(cmd, 6, partial), vk::Error);
    partial["target"] = {targets[0].image.get(), targets[0].view.get(), {kW / 2, kH}, 1};
    EXPECT_THROW(g.record(cmd, 6, partial), vk::Error);
    // An image outside the ring the graph was built with cannot be bound: it has no descriptors.
    partial["target"] = {srcs[0].image.get(), srcs[0].view.get(), {kW, kH}, 1};
    try {
      g.record(cmd, 6, partial);
      ADD_FAILURE() << "an image outside the ring was accepted";
    } catch (const vk::Error& e) {
      EXPECT_NE(std::string(e.what()).find("'target' is not one of its ring"), std::string::npos) << e.what();
    }
  });
  // A ring with no images, or one image twice, is refused when the graph is built.
  for (const bool twice : {false, true}) {
    vk::GpuGraphOptions bad = o;
    bad.per_frame_imports["target"].clear();
    if (twice) bad.per_frame_imports["target"] = {bad.per_frame_imports["src"][0], bad.per_frame_imports["src"][0]};
    Diagnostics dd;
    vk::GpuGraph g3(ctx, desc, lib, bad, dd);
    EXPECT_FALSE(g3.ok());
    EXPECT_NE(dd.format().find(twice ? "lists the same image twice" : "'target' was given no images"),
              std::string::npos)
        << dd.format();
  }
  // Only imported resources can be bound per frame.
  GraphBuilder b2({kW, kH});
  b2.texture("a", Format::r32f);
  b2.pass("make_a", "test.mad").write("a", Access::storage_write, "out");
  b2.output("a");
  vk::GpuGraphOptions o2;
  o2.per_frame_imports["a"] = {{srcs[0].image.get(), srcs[0].view.get(), {kW, kH}, 1}};
  Diagnostics d2;
  vk::GpuGraph g2(ctx, std::move(b2).build(), lib, o2, d2);
  EXPECT_FALSE(g2.ok());
  EXPECT_NE(d2.format().find("per-frame import 'a' is not an imported resource"), std::string::npos) << d2.format();
}

// Every combination of a pass's per-frame images gets a descriptor set; rings too large for that
// are an error naming the pass, not a pool the driver refuses.
TEST(VkEngineImport, RingsThatNeedTooManyDescriptorSetsAreRefused) {
  auto& ctx = test::vk_context();
  std::vector<EngineImage> images;
  for (int i = 0; i < 46; ++i) images.push_back(make_engine_image(ctx));
  GraphBuilder b({kW, kH});
  b.texture("src", Format::r32f).extent(kW, kH).imported({Layout::general, kStageComputeShader, kAccessNone}, {}, true);
  b.texture("target", Format::r32f)
      .extent(kW, kH)
      .imported({}, {Layout::general, kStageComputeShader, kAccessNone}, false);
  b.pass("scale", "test.mad").read("src", Access::sampled, "in").write("target", Access::storage_write, "out");
  vk::GpuGraphOptions o;
  for (int i = 0; i < 23; ++i) {  // 2 parities x 23 x 23 sets
    const auto& s = images[static_cast<std::size_t>(i)];
    const auto& t = images[static_cast<std::size_t>(23 + i)];
    o.per_frame_imports["src"].push_back({s.image.get(), s.view.get(), {kW, kH}, 1});
    o.per_frame_imports["target"].push_back({t.image.get(), t.view.get(), {kW, kH}, 1});
  }
  Diagnostics d;
  vk::GpuGraph g(ctx, std::move(b).build(), test::test_pass_library(), o, d);
  EXPECT_FALSE(g.ok());
  EXPECT_NE(d.format().find("pass 'scale' (test.mad) binds per-frame imports whose rings need more than 1024"),
            std::string::npos)
      << d.format();
}

}  // namespace engine_import_test
}  // namespace
}  // namespace fg
