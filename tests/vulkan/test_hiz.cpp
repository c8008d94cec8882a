// hiz.build against a CPU reduction of the same depth, every level, odd sizes included: each
// texel keeps the closest (largest reverse-Z) depth of its footprint, and the farthest in g for
// an rg32f pyramid; a texel whose footprint is three wide covers all three.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>

#include "framegraph/core/builder.hpp"
#include "framegraph/vk/runner.hpp"
#include "framegraph/vk/translate.hpp"
#include "framegraph/vk/upload.hpp"
#include "passes/vk_builtin.hpp"
#include "vk_test_util.hpp"

namespace fg {
namespace {
namespace hiz_test {

struct Level {
  std::uint32_t w, h;
  std::vector<float> closest, farthest;
};

// The CPU pyramid: level l + 1 from level l by Vulkan's mip sizes, odd remainders folded into
// the last texel of each row and column.
std::vector<Level> cpu_pyramid(const std::vector<float>& depth, std::uint32_t w, std::uint32_t h) {
  std::vector<Level> levels{{w, h, depth, depth}};
  while (levels.back().w > 1 || levels.back().h > 1) {
    const Level& s = levels.back();
    Level d{std::max(1u, s.w / 2), std::max(1u, s.h / 2), {}, {}};
    for (std::uint32_t y = 0; y < d.h; ++y)
      for (std::uint32_t x = 0; x < d.w; ++x) {
        const std::uint32_t x0 = std::min(2 * x, s.w - 1), y0 = std::min(2 * y, s.h - 1);
        const std::uint32_t x1 = x == d.w - 1 ? s.w - 1 : 2 * x + 1, y1 = y == d.h - 1 ? s.h - 1 : 2 * y + 1;
        float c = 0, f = 1;
        for (std::uint32_t yy = y0; yy <= y1; ++yy)
          for (std::uint32_t xx = x0; xx <= x1; ++xx) {
            c = std::max(c, s.closest[yy * s.w + xx]);
            f = std::min(f, s.farthest[yy * s.w + xx]);
          }
        d.closest.push_back(c);
        d.farthest.push_back(f);
      }
    levels.push_back(std::move(d));
  }
  return levels;
}

void check_size(std::uint32_t w, std::uint32_t h, Format format) {
  SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h) + " " + std::string(to_string(format)));
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  std::mt19937 rng(w * 131 + h);
  std::uniform_real_distribution<float> z(0.0f, 1.0f);
  std::vector<float> depth(std::size_t{w} * h);
  for (auto& d : depth) d = z(rng);
  std::vector<std::uint8_t> bytes(depth.size() * 4);
  std::memcpy(bytes.data(), depth.data(), bytes.size());
  vk::Texture2D src(ctx, w, h, VK_FORMAT_R32_SFLOAT, bytes);
  const ExternalState ready{Layout::shader_read_only, kStageComputeShader, kAccessNone};
  GraphBuilder b({w, h});
  b.texture("depth", Format::r32f).extent(w, h).imported(ready, ready, true);
  b.texture("hiz", format).extent(w, h).mips(0);
  b.pass("hiz", "hiz.build").read("depth", Access::sampled, "depth").write("hiz", Access::storage_write, "hiz");
  b.output("hiz");
  vk::GpuGraphOptions o;
  o.imports["depth"] = {src.image(), src.view(), {w, h}, 1};
  Diagnostics d;
  vk::GpuGraph g(ctx, std::move(b).build(), passes::builtin_pass_library(), o, d);
  ASSERT_TRUE(g.ok()) << d.format();
  vk::Runner run(ctx);
  run.run_frame(g, 0);
  const auto want = cpu_pyramid(depth, w, h);
  const vk::BoundImage* img = g.image("hiz", 0);
  ASSERT_NE(img, nullptr);
  ASSERT_EQ(img->mips, want.size());
  // Read every level back.
  const std::uint32_t channels = format == Format::rg32f ? 2 : 1;
  const VkImageLayout left_in =
      vk::to_vk(g.plan().barriers.final_layout[static_cast<std::size_t>(g.plan().physical_index("hiz"))]);
  for (std::uint32_t level = 0; level < want.size(); ++level) {
    const auto& l = want[level];
    vk::HostBuffer staging(ctx, std::size_t{l.w} * l.h * 4 * channels, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
    ctx.submit_and_wait([&](VkCommandBuffer cmd) {
      vk::image_barrier(cmd, img->image, VK_IMAGE_ASPECT_COLOR_BIT, left_in, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                        VK_ACCESS_2_MEMORY_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
      VkBufferImageCopy copy{};
      copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, level, 0, 1};
      copy.imageExtent = {l.w, l.h, 1};
      vkCmdCopyImageToBuffer(cmd, img->image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, staging.get(), 1, &copy);
      vk::image_barrier(cmd, img->image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, left_in,
                        VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_NONE,
                        VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_NONE);
    });
    const auto* got = static_cast<const float*>(staging.data());
    int wrong = 0;
    for (std::uint32_t i = 0; i < l.w * l.h; ++i) {
      if (got[i * channels] != l.closest[i] && wrong++ < 3)
        ADD_FAILURE() << "level " << level << " texel " << i << " closest " << got[i * channels] << ", want "
                      << l.closest[i];
      if (channels == 2 && got[i * 2 + 1] != l.farthest[i] && wrong++ < 3)
        ADD_FAILURE() << "level " << level << " texel " << i << " farthest " << got[i * 2 + 1] << ", want "
                      << l.farthest[i];
    }
    EXPECT_EQ(wrong, 0) << "level " << level << " (" << l.w << "x" << l.h << ")";
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

TEST(VkHiz, EveryLevelMatchesTheCpuReductionAtOddAndEvenSizes) {
  for (const auto& [w, h] : std::vector<std::pair<std::uint32_t, std::uint32_t>>{
           {1, 1}, {3, 3}, {5, 1}, {1, 7}, {37, 23}, {64, 48}, {33, 65}})
    check_size(w, h, Format::r32f);
}

TEST(VkHiz, AnRg32fPyramidAlsoKeepsTheFarthestDepth) {
  check_size(37, 23, Format::rg32f);
  check_size(3, 3, Format::rg32f);
}

}  // namespace hiz_test
}  // namespace
}  // namespace fg
