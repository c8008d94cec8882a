// Recreating a graph at another size: a new GpuGraph replaces the old one, memory follows the
// size, its pipelines come from the context's cache, and every frame of either is correct and
// clean under validation.
#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/scene/runtime.hpp"
#include "framegraph/vk/program_cache.hpp"
#include "framegraph/vk/runner.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"
#include "passes/vk_builtin.hpp"
#include "vk_test_util.hpp"

namespace fg {
namespace {
namespace resize_test {

// graphs/taa_only.yaml over the room scene, seen along `camera`: what these tests build.
struct TaaOnly {
  const Registry reg = passes::builtin_registry();
  const vk::PassLibrary lib = passes::builtin_pass_library();
  Diagnostics d;
  std::optional<GraphDesc> graph;
  scene::Runtime rt;
  explicit TaaOnly(const std::string& camera) {
    graph = yaml::load_graph_file(std::string(FG_SOURCE_DIR) + "/graphs/taa_only.yaml", reg, d);
    if (auto s = scene::make_builtin_scene("room", d)) rt.scene = *s;
    if (auto p = scene::camera_path(camera, rt.scene, d)) rt.path = *p;
  }
  bool ok() const { return graph.has_value() && !d.has_errors(); }
};

TEST(VkResize, RecreatingAtAnotherSizeFollowsTheSizeAndStaysClean) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  TaaOnly t("static");
  ASSERT_TRUE(t.ok()) << t.d.format();
  auto& d = t.d;
  const auto& graph = t.graph;
  const auto& lib = t.lib;
  auto& rt = t.rt;
  std::uint64_t previous_bytes = 0;
  for (const Extent2D size : {Extent2D{320, 180}, Extent2D{160, 90}, Extent2D{320, 180}}) {
    vk::GpuGraphOptions o;
    o.compile.output_size = size;
    o.runtime = &rt;
    auto g = std::make_unique<vk::GpuGraph>(ctx, *graph, lib, o, d);
    ASSERT_TRUE(g->ok()) << d.format();
    if (previous_bytes > 0) {
      const double ratio = static_cast<double>(g->allocated_bytes()) / static_cast<double>(previous_bytes);
      EXPECT_NEAR(ratio, size.width == 160 ? 0.25 : 4.0, size.width == 160 ? 0.1 : 1.6);
    }
    previous_bytes = g->allocated_bytes();
    vk::Runner run(ctx);
    // History starts over with a new graph: its first frame is frame 0 again.
    for (std::uint64_t f = 0; f < 3; ++f) run.run_frame(*g, f);
    const auto out = g->read("ldr", 2);
    ASSERT_TRUE(out.has_value());
    EXPECT_EQ(out->extent, size);
    g.reset();  // everything the graph created goes with it before the next one is built
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

// A graph built again at another size takes every pipeline from the context's program cache,
// and renders what a graph on a device of its own, which compiled everything, renders.
TEST(VkResize, ABuildAtAnotherSizeCompilesNoPipelineAndRendersTheSame) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  TaaOnly t("rotating");
  ASSERT_TRUE(t.ok()) << t.d.format();
  const auto frame = [&t](vk::Context& on, Extent2D size) {
    vk::GpuGraphOptions o;
    o.compile.output_size = size;
    o.runtime = &t.rt;
    vk::GpuGraph g(on, *t.graph, t.lib, o, t.d);
    EXPECT_TRUE(g.ok()) << t.d.format();
    vk::Runner run(on);
    for (std::uint64_t f = 0; f < 3; ++f) run.run_frame(g, f);
    const auto out = g.read("ldr", 2);
    EXPECT_TRUE(out.has_value());
    return out ? out->bytes : std::vector<std::uint8_t>{};
  };
  frame(ctx, {96, 54});
  const auto before = ctx.programs().stats();
  const auto rebuilt = frame(ctx, {128, 72});
  const auto after = ctx.programs().stats();
  EXPECT_EQ(after.made, before.made) << "a resize compiled a pipeline again";
  EXPECT_GT(after.reused, before.reused);
  {
    vk::Context fresh({.validation = true});
    EXPECT_EQ(frame(fresh, {128, 72}), rebuilt);
    EXPECT_GT(fresh.programs().stats().made, 0u);
    EXPECT_EQ(fresh.close().errors, 0);
  }
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
}

}  // namespace resize_test
}  // namespace
}  // namespace fg
