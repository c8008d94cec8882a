// The scene textures' mips and LOD bias on the device: a far, minified checker renders as its
// average grey (it aliases when its mips are bypassed), a negative bias sharpens a minified
// texture, the runtime's override drives the bias as the param does, and references ignore it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <vector>

#include "framegraph/core/builder.hpp"
#include "framegraph/scene/mip_chain.hpp"
#include "framegraph/scene/primitives.hpp"
#include "framegraph/scene/runtime.hpp"
#include "framegraph/truth/reference.hpp"
#include "framegraph/vk/check.hpp"
#include "framegraph/vk/runner.hpp"
#include "framegraph/vk/upload.hpp"
#include "passes/vk_builtin.hpp"
#include "vk_test_util.hpp"

namespace fg {
namespace {
namespace texture_mips_test {

constexpr std::uint32_t kW = 160, kH = 96;
constexpr float kDistance = 10.0f;  // metres from the eye to the wall

GraphDesc albedo_graph(double lod_bias) {
  GraphBuilder b({kW, kH});
  b.texture("depth", Format::d32f);
  b.texture("normal", Format::rgba16f);
  b.texture("albedo", Format::rgba8);
  b.pass("gbuffer", "scene.gbuffer")
      .queue(Queue::graphics)
      .param("jitter", {false, {}})
      .param("lod_bias", {lod_bias, {}})
      .write("depth", Access::depth_write, "depth")
      .write("normal", Access::color, "normal")
      .write("albedo", Access::color, "albedo");
  b.output("albedo");
  return std::move(b).build();
}

// A wall facing the camera square on, filling the view, with `texture` repeated `repeat` times
// across it: a fronto-parallel plane, so every pixel is minified alike. Across the wall's 2.4 D
// metres, the view's 2 tan(30 deg) D spans kH pixels: 64 * repeat * 1.1547 / (2.4 * 96) = 0.3207
// repeat texels of a 64-texel texture a pixel.
scene::Scene wall_scene(scene::Texture texture, float repeat, bool make_mips) {
  scene::Scene s;
  s.name = "wall";
  s.textures.push_back(std::move(texture));
  scene::Material m;
  m.name = "textured";
  m.base_color_texture = 0;
  s.materials.push_back(m);
  const float half = 1.2f * kDistance;
  s.meshes.push_back(scene::make_quad({0, 0, 0}, {half, 0, 0}, {0, half, 0}, glm::vec2(repeat), 0));
  scene::Object o;
  o.name = "wall";
  s.objects.push_back(o);
  s.camera_home = {{0.0f, 0.0f, kDistance}, {0.0f, 0.0f, 0.0f}};
  s.bounds = scene::compute_bounds(s);
  if (make_mips) scene::generate_mips(s);  // as the loaders do; without, the upload makes them
  return s;
}

struct Stats {
  double mean = 0;  // of the albedo's red channel, 0..255 (linear: the target is UNORM)
  double stddev = 0;
  double contrast = 0;  // mean absolute difference of horizontal neighbours
};

Stats stats_of(const std::vector<std::uint8_t>& rgba) {
  Stats st;
  double sum = 0, sq = 0, diff = 0;
  for (std::uint32_t y = 0; y < kH; ++y)
    for (std::uint32_t x = 0; x < kW; ++x) {
      const double v = rgba[(y * kW + x) * 4];
      sum += v;
      sq += v * v;
      if (x > 0) diff += std::abs(v - rgba[(y * kW + x - 1) * 4]);
    }
  const double n = double{kW} * kH;
  st.mean = sum / n;
  st.stddev = std::sqrt(std::max(0.0, sq / n - st.mean * st.mean));
  st.contrast = diff / (double{kH} * (kW - 1));
  return st;
}

// Frame 0's albedo of `scene` through scene.gbuffer with `lod_bias`, and, when set, the runtime's
// override of it.
std::vector<std::uint8_t> render_albedo(const scene::Scene& scene, double lod_bias,
                                        std::optional<float> override_bias = std::nullopt) {
  auto& ctx = test::vk_context();
  scene::Runtime rt;
  rt.scene = scene;
  rt.path.name = "static";
  rt.path.kind = scene::CameraPath::Kind::fixed;
  rt.path.home = rt.scene.camera_home;
  rt.lod_bias_override = override_bias;
  vk::GpuGraphOptions o;
  o.runtime = &rt;
  Diagnostics d;
  const auto lib = passes::builtin_pass_library();
  vk::GpuGraph graph(ctx, albedo_graph(lod_bias), lib, o, d);
  EXPECT_TRUE(graph.ok()) << d.format();
  if (!graph.ok()) return {};
  vk::Runner runner(ctx);
  runner.run_frame(graph, 0);
  const auto r = graph.read("albedo", 0);
  EXPECT_TRUE(r.has_value());
  return r ? r->bytes : std::vector<std::uint8_t>{};
}

// A one-texel checker of sRGB black and white, 20 texels a pixel (LOD 4.3): the mips' levels from
// 1 down are flat linear 0.5, which the UNORM albedo stores as 127.5. Level 0 alone (a bias of -4
// takes the LOD to 0.3) aliases into a pattern of near black and white. A chain averaged in sRGB
// codes would give linear 0.22 (56).
TEST(VkTextureMips, AFarCheckerRendersAsItsAverageGrey) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  for (const bool made_at_load : {true, false}) {
    SCOPED_TRACE(made_at_load ? "chain made at load" : "chain made at upload");
    const auto wall =
        wall_scene(scene::make_checker_texture(64, 64, {255, 255, 255, 255}, {0, 0, 0, 255}), 62.0f, made_at_load);
    const auto mipped = stats_of(render_albedo(wall, 0.0));
    EXPECT_NEAR(mipped.mean, 127.5, 1.5);
    EXPECT_LT(mipped.stddev, 1.0) << "a minified checker should be flat grey";
    const auto level0 = stats_of(render_albedo(wall, -4.0));
    EXPECT_GT(level0.stddev, 20.0) << "the control: sampled near level 0 the checker aliases";
    std::printf("far checker: mean %.2f stddev %.2f with mips; stddev %.2f near level 0\n", mipped.mean, mipped.stddev,
                level0.stddev);
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// White noise, 5.8 texels a pixel (LOD 2.5): each level down averages four texels, halving the
// noise, so a bias of -1 (LOD 1.5) leaves about twice the local contrast of 0, around the same mean.
TEST(VkTextureMips, ANegativeLodBiasSharpensAMinifiedTexture) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  scene::Texture noise;
  noise.name = "noise";
  noise.width = noise.height = 64;
  std::uint32_t state = 12345u;
  for (std::uint32_t i = 0; i < 64 * 64; ++i) {
    state = state * 1664525u + 1013904223u;
    const auto v = static_cast<std::uint8_t>(state >> 24);
    noise.rgba8.insert(noise.rgba8.end(), {v, v, v, 255});
  }
  const auto wall = wall_scene(noise, 18.0f, true);
  const auto at0 = stats_of(render_albedo(wall, 0.0));
  const auto sharper = render_albedo(wall, -1.0);
  const auto at_minus1 = stats_of(sharper);
  const auto blurrier = stats_of(render_albedo(wall, 1.0));
  std::printf("noise: local contrast %.2f at bias +1, %.2f at 0, %.2f at -1 (means %.1f %.1f %.1f)\n",
              blurrier.contrast, at0.contrast, at_minus1.contrast, blurrier.mean, at0.mean, at_minus1.mean);
  EXPECT_GT(at_minus1.contrast, 1.5 * at0.contrast);
  EXPECT_GT(at0.contrast, 1.5 * blurrier.contrast);
  EXPECT_NEAR(at_minus1.mean, at0.mean, 3.0) << "a bias changes detail, not the average";
  // The runtime's override replaces the param: the same bias either way gives the same image.
  EXPECT_EQ(render_albedo(wall, 0.0, -1.0f), sharper);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// A reference takes the textures at a bias of 0 whatever the graph's lod_bias, so a bias tuned
// against it cannot move it; the graph's own frame does move with the bias.
TEST(VkTextureMips, ReferencesIgnoreTheGraphsLodBias) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  const auto lib = passes::builtin_pass_library();
  const auto wall =
      wall_scene(scene::make_checker_texture(64, 16, {230, 230, 230, 255}, {40, 40, 40, 255}), 40.0f, true);
  EXPECT_NE(render_albedo(wall, -2.0), render_albedo(wall, 0.0)) << "the bias should show in the frame itself";
  std::vector<std::vector<float>> refs;
  for (const double bias : {0.0, -2.0}) {
    scene::Runtime rt;
    rt.scene = wall;
    rt.path.kind = scene::CameraPath::Kind::fixed;
    rt.path.home = wall.camera_home;
    rt.lod_bias_override = 1.5f;  // a host's: the reference sets its own and puts this one back
    Diagnostics d;
    const auto ref = truth::render_reference(ctx, lib, albedo_graph(bias), "albedo", rt, 0, 4, {kW, kH}, d);
    ASSERT_TRUE(ref.has_value()) << d.format();
    EXPECT_EQ(rt.lod_bias_override, 1.5f);
    refs.push_back(ref->pixels);
  }
  EXPECT_EQ(refs[0], refs[1]);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// A texture's levels must follow Vulkan's sizes from level 0, or the upload refuses them.
TEST(VkTextureMips, TextureLevelsOfTheWrongSizeAreRefused) {
  auto& ctx = test::vk_context();
  const std::vector<std::uint8_t> l0(5 * 3 * 4, 1), l1(2 * 1 * 4, 1), l1_wrong(3 * 2 * 4, 1), l2(4, 1);
  const vk::TextureLevel good[3] = {{5, 3, l0}, {2, 1, l1}, {1, 1, l2}};
  const vk::Texture2D t(ctx, VK_FORMAT_R8G8B8A8_UNORM, good);
  EXPECT_EQ(t.levels(), 3u);
  EXPECT_GE(t.device_bytes(), (15u + 2u + 1u) * 4u);
  const vk::TextureLevel bad[2] = {{5, 3, l0}, {3, 2, l1_wrong}};
  EXPECT_THROW(vk::Texture2D(ctx, VK_FORMAT_R8G8B8A8_UNORM, bad), vk::Error);
}

}  // namespace texture_mips_test
}  // namespace
}  // namespace fg
