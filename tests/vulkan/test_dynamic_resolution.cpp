// Dynamic resolution on lavapipe, with validation and synchronization validation on: a graph
// allocated for its largest render scale renders any lower one into the part of its render-size
// images that scale covers, exactly as a graph compiled for that scale does, and changing the
// scale between frames allocates nothing and keeps the display-size history.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "framegraph/metrics/metrics.hpp"
#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/truth/reference.hpp"
#include "framegraph/vk/runner.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"
#include "passes/vk_builtin.hpp"
#include "vk_test_util.hpp"

namespace fg {
namespace {

constexpr Extent2D kDisplay{320, 180};

GraphDesc upscale_graph(float scale, float largest) {
  Diagnostics d;
  const Registry reg = passes::builtin_registry();
  auto g = yaml::load_graph_file(std::string(FG_SOURCE_DIR) + "/graphs/taa_upscale.yaml", reg, d);
  EXPECT_TRUE(g.has_value()) << d.format();
  if (!g) return {};
  g->render_scale = scale;
  g->max_render_scale = largest;
  g->outputs = {"ldr", "taa_out"};
  return *g;
}

struct Scene {
  scene::Runtime rt;
  explicit Scene(const std::string& camera) {
    Diagnostics d;
    rt.scene = *scene::make_builtin_scene("room", d);
    rt.path = *scene::camera_path(camera, rt.scene, d);
  }
};

std::unique_ptr<vk::GpuGraph> build(const GraphDesc& g, Scene& s, Diagnostics& d) {
  vk::GpuGraphOptions o;
  o.compile.output_size = kDisplay;
  o.runtime = &s.rt;
  return std::make_unique<vk::GpuGraph>(test::vk_context(), g, passes::builtin_pass_library(), o, d);
}

std::vector<std::uint8_t> bytes_of(vk::GpuGraph& g, const std::string& name, std::uint64_t frame) {
  const auto r = g.read(name, frame);
  EXPECT_TRUE(r.has_value()) << name;
  return r ? r->bytes : std::vector<std::uint8_t>{};
}

TEST(VkDynamicResolution, ALowerScaleRendersAsAGraphCompiledForIt) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  for (const float scale : {0.5f, 0.6f, 0.83f}) {
    Scene a("translating"), b("translating");
    Diagnostics d;
    auto dynamic = build(upscale_graph(1.0f, 1.0f), a, d);
    auto fixed = build(upscale_graph(scale, 0.0f), b, d);
    ASSERT_TRUE(dynamic->ok() && fixed->ok()) << d.format();
    std::string why;
    ASSERT_TRUE(dynamic->set_render_scale(scale, &why)) << why;
    vk::Runner run(ctx);
    // Frames at the same scale from the first on: each pass sees the same sizes, so every byte
    // matches, though the dynamic graph's render-size images are larger than the fixed one's.
    for (std::uint64_t f = 0; f < 4; ++f) {
      run.run_frame(*dynamic, f);
      run.run_frame(*fixed, f);
      EXPECT_EQ(bytes_of(*dynamic, "ldr", f), bytes_of(*fixed, "ldr", f)) << "scale " << scale << ", frame " << f;
      EXPECT_EQ(bytes_of(*dynamic, "taa_out", f), bytes_of(*fixed, "taa_out", f)) << "scale " << scale << ", frame " << f;
    }
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

TEST(VkDynamicResolution, ASineOfScalesAllocatesNothingAndKeepsDisplayHistory) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  Scene s("static"), t("static");
  Diagnostics d;
  auto g = build(upscale_graph(1.0f, 1.0f), s, d);
  ASSERT_TRUE(g->ok()) << d.format();
  vk::Runner run(ctx);
  run.run_frame(*g, 0);
  const std::uint64_t allocations = ctx.memory_allocations();
  double slowest_ms = 0;
  constexpr std::uint64_t kFrames = 300;
  for (std::uint64_t f = 1; f < kFrames; ++f) {
    // A sine between 0.5 and 1.0, a period of 60 frames; the last 24 frames at 0.667.
    const float scale = f + 24 >= kFrames ? 0.667f : 0.75f + 0.25f * std::sin(static_cast<float>(f) * 0.10472f);
    const auto t0 = std::chrono::steady_clock::now();
    ASSERT_TRUE(g->set_render_scale(scale));
    slowest_ms = std::max(slowest_ms, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    EXPECT_FLOAT_EQ(g->render_scale(), scale);
    run.run_frame(*g, f);
  }
  EXPECT_EQ(ctx.memory_allocations(), allocations) << "a frame after the first allocated device memory";
  std::printf("slowest set_render_scale: %.4f ms\n", slowest_ms);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);

  // The display-size history came through every change: 24 frames after the last one the image
  // is the one a graph at 0.667 converges to (run from frame 200 on, the same jitter phases).
  auto fixed = build(upscale_graph(0.667f, 0.0f), t, d);
  ASSERT_TRUE(fixed->ok()) << d.format();
  for (std::uint64_t f = kFrames - 100; f < kFrames; ++f) run.run_frame(*fixed, f);
  const auto a = truth::display_image(*g->read("ldr", kFrames - 1));
  const auto b = truth::display_image(*fixed->read("ldr", kFrames - 1));
  const double psnr = metrics::psnr(a, b);
  std::printf("after the sine, against 300 frames at 0.667: %.2f dB\n", psnr);
  EXPECT_GT(psnr, 40.0);
}

TEST(VkDynamicResolution, ScalesOutsideTheAllocationAndPassesThatCannotAreRefused) {
  Scene s("static");
  Diagnostics d;
  auto g = build(upscale_graph(0.5f, 0.8f), s, d);
  ASSERT_TRUE(g->ok()) << d.format();
  std::string why;
  EXPECT_FALSE(g->set_render_scale(0.9f, &why));
  EXPECT_NE(why.find("outside (0, 0.8"), std::string::npos) << why;
  EXPECT_FALSE(g->set_render_scale(0.0f, &why));
  EXPECT_FLOAT_EQ(g->render_scale(), 0.5f);
  EXPECT_TRUE(g->set_render_scale(0.8f, &why)) << why;

  // The default graph's Hi-Z, SSR, reprojection and composite render only at the largest scale:
  // at render_scale 1 it builds, and refuses any other scale, naming them.
  const Registry reg = passes::builtin_registry();
  auto def = yaml::load_graph_file(std::string(FG_SOURCE_DIR) + "/graphs/upscale.yaml", reg, d);
  ASSERT_TRUE(def.has_value()) << d.format();
  def->max_render_scale = 0;
  Scene s2("static");
  auto full = build(*def, s2, d);
  ASSERT_TRUE(full->ok()) << d.format();
  EXPECT_FALSE(full->set_render_scale(0.5f, &why));
  EXPECT_NE(why.find("ssr (ssr.hiz)"), std::string::npos) << why;
  // Asked to start below its largest, it does not build.
  def->max_render_scale = 1.0f;
  Diagnostics d2;
  auto below = build(*def, s2, d2);
  EXPECT_FALSE(below->ok());
  EXPECT_NE(d2.format().find("render only at the largest"), std::string::npos) << d2.format();
}

}  // namespace
}  // namespace fg
