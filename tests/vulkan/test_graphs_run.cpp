// Every pipeline in graphs/ runs several frames on the device with no validation error. Pass
// types without an implementation run as bypasses, which keep the planned accesses, so the
// barriers, aliasing and history of the real pipelines are exercised either way.
#include <gtest/gtest.h>

#include <filesystem>

#include "framegraph/vk/runner.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"
#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/scene/runtime.hpp"
#include "passes/vk_builtin.hpp"
#include "vk_test_util.hpp"

namespace fg {
namespace {
namespace graphs_run_test {

TEST(VkGraphs, EveryGraphRunsFramesWithoutValidationErrors) {
  auto& ctx = test::vk_context();
  const Registry reg = passes::builtin_registry();
  scene::Runtime rt;
  {
    Diagnostics sd;
    auto sc = scene::make_builtin_scene("room", sd);
    ASSERT_TRUE(sc.has_value()) << sd.format();
    rt.scene = std::move(*sc);
    auto path = scene::camera_path("rotating", rt.scene, sd);
    ASSERT_TRUE(path.has_value()) << sd.format();
    rt.path = *path;
  }
  int ran = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(FG_SOURCE_DIR) + "/graphs")) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    ctx.reset_validation_counts();
    Diagnostics d;
    auto g = yaml::load_graph_file(entry.path().string(), reg, d);
    ASSERT_TRUE(g.has_value()) << d.format();
    vk::GpuGraphOptions o;
    o.compile.output_size = Extent2D{320, 180};
    o.runtime = &rt;
    const auto lib = passes::builtin_pass_library();
    vk::GpuGraph gpu(ctx, *g, lib, o, d);
    bool abstract = false;
    for (const auto& p : g->passes) abstract = abstract || p.type.empty();
    if (abstract) {  // a schedule model: plannable, never runnable
      EXPECT_FALSE(gpu.ok());
      EXPECT_NE(d.format().find("abstract"), std::string::npos) << d.format();
      continue;
    }
    ASSERT_TRUE(gpu.ok()) << d.format();
    EXPECT_TRUE(gpu.bypassed().empty()) << "every shipped graph runs real passes";
    vk::Runner run(ctx);
    for (std::uint64_t f = 0; f < 3; ++f) run.run_frame(gpu, f);
    const auto out = gpu.read(g->outputs.front(), 2);
    ASSERT_TRUE(out.has_value());
    EXPECT_EQ(out->extent, (Extent2D{320, 180}));
    EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
    EXPECT_EQ(ctx.validation_counts().warnings, 0) << test::validation_text(ctx);
    ++ran;
  }
  EXPECT_GE(ran, 6);
}

}  // namespace graphs_run_test
}  // namespace
}  // namespace fg
