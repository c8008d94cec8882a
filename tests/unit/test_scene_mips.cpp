// The scene textures' mip chains (mip_chain.hpp) against averages worked out by hand: Vulkan's
// sizes for odd extents, the box footprint of an odd level, sRGB filtered in linear light.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/scene/gltf_loader.hpp"
#include "framegraph/scene/mip_chain.hpp"

namespace fg::scene {
namespace {
namespace scene_mips_test {

std::uint8_t at(const MipLevel& l, std::uint32_t x, std::uint32_t y, int c) {
  return l.rgba8[(std::size_t{y} * l.width + x) * 4 + static_cast<std::size_t>(c)];
}

TEST(SceneMips, LevelCountsFollowVulkansRule) {
  EXPECT_EQ(mip_level_count(1, 1), 1u);
  EXPECT_EQ(mip_level_count(5, 3), 3u);
  EXPECT_EQ(mip_level_count(64, 64), 7u);
  EXPECT_EQ(mip_level_count(1024, 1), 11u);
  EXPECT_EQ(mip_level_count(0, 4), 0u);
  // 7 x 3: 3 x 1, then 1 x 1 (floor halves, never below 1).
  const std::vector<std::uint8_t> img(7 * 3 * 4, 9);
  const auto chain = make_mip_chain(7, 3, img, TextureEncoding::linear);
  ASSERT_EQ(chain.size(), 2u);
  EXPECT_EQ(chain[0].width, 3u);
  EXPECT_EQ(chain[0].height, 1u);
  EXPECT_EQ(chain[1].width, 1u);
  EXPECT_EQ(chain[1].height, 1u);
  EXPECT_TRUE(make_mip_chain(1, 1, std::vector<std::uint8_t>(4, 1), TextureEncoding::linear).empty());
  EXPECT_TRUE(make_mip_chain(2, 2, std::vector<std::uint8_t>(12, 1), TextureEncoding::linear).empty())
      << "bytes that do not match the size give no chain";
}

// 5 x 3 -> 2 x 1 -> 1 x 1. Along x each level-1 texel covers 2.5 texels: columns 0, 1 and half of
// 2 (weights 0.4, 0.4, 0.2), or half of 2 and 3, 4. Along y the one texel covers all three rows.
TEST(SceneMips, OddSizesAverageEachTexelsFootprint) {
  const int col[5] = {10, 20, 30, 40, 50}, row[3] = {0, 30, 60}, green[3] = {0, 90, 255};
  std::vector<std::uint8_t> img(5 * 3 * 4);
  for (std::uint32_t y = 0; y < 3; ++y)
    for (std::uint32_t x = 0; x < 5; ++x) {
      std::uint8_t* p = &img[(y * 5 + x) * 4];
      p[0] = static_cast<std::uint8_t>(col[x] + row[y]);
      p[1] = static_cast<std::uint8_t>(green[y]);
      p[2] = x == 0 && y == 0 ? 255 : 0;  // one bright texel, wholly in texel 0's footprint
      p[3] = x == 2 && y == 1 ? 0 : 255;  // one dark texel, split between both footprints
    }
  const auto chain = make_mip_chain(5, 3, img, TextureEncoding::linear);
  ASSERT_EQ(chain.size(), 2u);
  const MipLevel& l1 = chain[0];
  ASSERT_EQ(l1.width, 2u);
  ASSERT_EQ(l1.height, 1u);
  // R: (10 + 20 + 0.5 * 30) / 2.5 + 30 = 48 and (0.5 * 30 + 40 + 50) / 2.5 + 30 = 72.
  EXPECT_EQ(at(l1, 0, 0, 0), 48);
  EXPECT_EQ(at(l1, 1, 0, 0), 72);
  // G: the rows' mean (0 + 90 + 255) / 3 = 115 in both.
  EXPECT_EQ(at(l1, 0, 0, 1), 115);
  EXPECT_EQ(at(l1, 1, 0, 1), 115);
  // B: 255 * 0.4 / 3 = 34 in texel 0, nothing in texel 1.
  EXPECT_EQ(at(l1, 0, 0, 2), 34);
  EXPECT_EQ(at(l1, 1, 0, 2), 0);
  // A: the centre texel weighs 0.2 / 3 in each: 255 - 17 = 238 in both.
  EXPECT_EQ(at(l1, 0, 0, 3), 238);
  EXPECT_EQ(at(l1, 1, 0, 3), 238);
  // 2 x 1 -> 1 x 1, from level 1 unrounded: the image's mean.
  const MipLevel& l2 = chain[1];
  ASSERT_EQ(l2.width, 1u);
  ASSERT_EQ(l2.height, 1u);
  EXPECT_EQ(at(l2, 0, 0, 0), 60);  // mean of columns 30, plus mean of rows 30
  EXPECT_EQ(at(l2, 0, 0, 1), 115);
  EXPECT_EQ(at(l2, 0, 0, 2), 17);   // 255 / 15
  EXPECT_EQ(at(l2, 0, 0, 3), 238);  // 255 - 255 / 15
}

// sRGB colour is averaged in linear light and re-encoded; alpha stays linear. Black and white
// average to linear 0.5, which is sRGB 188 (not the 128 of averaging the codes); three whites
// and a black to 0.75, sRGB 225 (not 191).
TEST(SceneMips, SrgbIsFilteredInLinearLight) {
  const std::uint8_t img[16] = {0, 0, 77, 0, 255, 255, 77, 255, 0, 255, 77, 255, 255, 255, 77, 255};
  const auto srgb = make_mip_chain(2, 2, img, TextureEncoding::srgb);
  ASSERT_EQ(srgb.size(), 1u);
  EXPECT_EQ(at(srgb[0], 0, 0, 0), 188);
  EXPECT_EQ(at(srgb[0], 0, 0, 1), 225);
  EXPECT_EQ(at(srgb[0], 0, 0, 2), 77);
  EXPECT_EQ(at(srgb[0], 0, 0, 3), 191);  // alpha: (0 + 3 * 255) / 4
  const auto linear = make_mip_chain(2, 2, img, TextureEncoding::linear);
  ASSERT_EQ(linear.size(), 1u);
  EXPECT_EQ(at(linear[0], 0, 0, 0), 128);
  EXPECT_EQ(at(linear[0], 0, 0, 1), 191);
  EXPECT_EQ(at(linear[0], 0, 0, 3), 191);
}

// A flat image keeps its value down the chain for every code, in both encodings: the sRGB round
// trip through linear light loses nothing.
TEST(SceneMips, FlatImagesKeepTheirValueAtEveryLevel) {
  for (const auto enc : {TextureEncoding::srgb, TextureEncoding::linear})
    for (int v = 0; v < 256; ++v) {
      const std::vector<std::uint8_t> img(7 * 5 * 4, static_cast<std::uint8_t>(v));
      for (const MipLevel& l : make_mip_chain(7, 5, img, enc))
        for (std::uint8_t b : l.rgba8) ASSERT_EQ(b, v) << (enc == TextureEncoding::srgb ? "srgb" : "linear");
    }
}

// Loading makes each chain the materials sample, once: the sRGB chain of a base colour texture,
// the linear chain of a metal-roughness one; a texture keeps only the chains it is sampled with.
TEST(SceneMips, ScenesCarryTheChainsTheirMaterialsSample) {
  Diagnostics d;
  const auto room = make_builtin_scene("room", d);
  ASSERT_TRUE(room.has_value()) << d.format();
  bool checker = false;
  for (const auto& m : room->materials) {
    if (m.base_color_texture < 0) continue;
    const Texture& t = room->textures[static_cast<std::size_t>(m.base_color_texture)];
    ASSERT_NE(stored_mip_chain(t, TextureEncoding::srgb), nullptr) << m.name;
    EXPECT_EQ(t.srgb_mips.size(), mip_level_count(t.width, t.height) - 1);
    EXPECT_TRUE(t.linear_mips.empty()) << "no material samples the checker as data";
    // The checker of sRGB 230 and 40 in equal parts ends at their mean in linear light,
    // (0.7913 + 0.0212) / 2 = 0.4063, sRGB 170.8.
    const MipLevel& last = t.srgb_mips.back();
    EXPECT_EQ(last.width, 1u);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(at(last, 0, 0, c), 171) << c;
    checker = true;
  }
  EXPECT_TRUE(checker);

  const auto boxes = load_gltf(std::string(FG_SOURCE_DIR) + "/tests/data/gltf/two_boxes.gltf", d);
  ASSERT_TRUE(boxes.has_value()) << d.format();
  const Material& metal = boxes->materials[1];
  const Texture& base = boxes->textures[static_cast<std::size_t>(metal.base_color_texture)];
  const Texture& mr = boxes->textures[static_cast<std::size_t>(metal.metal_rough_texture)];
  const auto* base_chain = stored_mip_chain(base, TextureEncoding::srgb);
  const auto* mr_chain = stored_mip_chain(mr, TextureEncoding::linear);
  ASSERT_TRUE(base_chain && mr_chain);
  ASSERT_EQ(base_chain->size(), 1u);
  // Red, green / blue, white: each channel is 1 in two of four texels, linear 0.5, sRGB 188.
  EXPECT_EQ(base_chain->front().rgba8, (std::vector<std::uint8_t>{188, 188, 188, 255}));
  ASSERT_EQ(mr_chain->size(), 1u);
  EXPECT_EQ(at(mr_chain->front(), 0, 0, 1), 128);
  EXPECT_EQ(at(mr_chain->front(), 0, 0, 2), 255);
  EXPECT_EQ(stored_mip_chain(base, TextureEncoding::linear), nullptr);
}

}  // namespace scene_mips_test
}  // namespace
}  // namespace fg::scene
