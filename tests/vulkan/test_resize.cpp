// Recreating a graph at another size: a new GpuGraph replaces the old one, memory follows the
// size, and every frame of either is correct and clean under validation.
#include <gtest/gtest.h>

#include "framegraph/vk/runner.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"
#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/scene/runtime.hpp"
#include "passes/vk_builtin.hpp"
#include "vk_test_util.hpp"

namespace fg {
namespace {

TEST(VkResize, RecreatingAtAnotherSizeFollowsTheSizeAndStaysClean) {
  auto& ctx = test::vk_context();
  ctx.reset_validation_counts();
  const Registry reg = passes::builtin_registry();
  Diagnostics d;
  auto graph = yaml::load_graph_file(std::string(FG_SOURCE_DIR) + "/graphs/taa_only.yaml", reg, d);
  ASSERT_TRUE(graph.has_value()) << d.format();
  scene::Runtime rt;
  rt.scene = *scene::make_builtin_scene("room", d);
  rt.path = *scene::camera_path("static", rt.scene, d);
  const auto lib = passes::builtin_pass_library();
  std::uint64_t previous_bytes = 0;
  for (const Extent2D size : {Extent2D{320, 180}, Extent2D{160, 90}, Extent2D{320, 180}}) {
    vk::GpuGraphOptions o;
    o.compile.output_size = size;
    o.user = &rt;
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

}  // namespace
}  // namespace fg
